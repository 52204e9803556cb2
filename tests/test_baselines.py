from service.baselines import NearestNeighbour, edit_distance
from service.scae.engine import SCAE


def test_edit_distance():
    assert edit_distance("kitten", "sitting") == 3
    assert edit_distance([], [1, 2]) == 2


def test_nearest_neighbour_finds_a_copy_and_reports_ties(sample):
    labelled = [d for d in sample if d.segments]
    trajectories = [SCAE().trajectory(d) for d in labelled]
    model = NearestNeighbour().fit(trajectories, [d.intent for d in labelled])
    for trajectory, demo in zip(trajectories, labelled, strict=True):
        assert demo.intent in model.rank(trajectory).ranking.best
    twin = NearestNeighbour().fit(trajectories[:1] * 2, ["a", "b"])
    assert set(twin.rank(trajectories[0]).ranking.best) == {"a", "b"}

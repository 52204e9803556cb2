import numpy as np
import pytest

from service.demonstration import Demonstration, MetricFrame, RelationFrame
from service.domain import DEFAULT_BOUNDARIES, QDCBoundaries
from service.scae.engine import SCAE, LevelUnavailable
from service.scae.qdc import abstract_frames, classify
from service.scae.summary import RelationTracks, segment_spans, summarise


def test_qdc_regions_follow_the_boundaries():
    b = DEFAULT_BOUNDARIES["m"]
    labels = classify(np.array([0.05, 0.10, 0.2, 0.5, 3.0]), b)
    assert labels.tolist() == [0, 0, 1, 2, 3]  # touch, touch (bound inclusive), near, ...


def test_boundaries_must_be_ordered():
    with pytest.raises(ValueError, match="touch < near < medium"):
        QDCBoundaries(0.5, 0.2, 0.8, "m")


def test_metric_frames_become_relations_for_tracked_pairs_only():
    frames = [
        MetricFrame(
            frame=1,
            joints={"right_hand": [0.0, 0.0, 2.0], "head": [0.0, 0.6, 2.0]},
            objects={"o1": [0.05, 0.0, 2.0], "o2": [1.0, 0.0, 2.0]},
        ),
        MetricFrame(
            frame=2,
            joints={"right_hand": [0.9, 0.0, 2.0]},
            objects={"o1": [0.05, 0.0, 2.0], "o2": [1.0, 0.0, 2.0]},
        ),
    ]
    rel = abstract_frames(frames, ["o1", "o2"], DEFAULT_BOUNDARIES["m"])
    assert rel[0].pairs["right_hand|o1"] == "touch"
    assert rel[0].pairs["head|o1"] == "medium"
    assert rel[0].pairs["o1|o2"] == "far"
    assert rel[1].pairs["right_hand|o2"] == "touch"
    assert "head|o1" not in rel[1].pairs  # head not tracked in frame 2


def _tracks(hand_labels, objects=("o1",)):
    rel = [
        RelationFrame(frame=i + 1, pairs={f"left_hand|{objects[0]}": lab})
        for i, lab in enumerate(hand_labels)
    ]
    return RelationTracks.from_relations(rel, list(objects))


def test_segmentation_is_runs_of_unchanged_relations_without_flicker():
    labels = ["far"] * 20 + ["touch"] * 2 + ["far"] * 10 + ["touch"] * 30 + ["near"] * 15
    spans = segment_spans(_tracks(labels), min_duration=5)
    assert spans == [(1, 32), (33, 62), (63, 77)]  # the 2-frame touch is flicker


def test_objects_no_hand_takes_are_left_out_of_the_tracks():
    def frame(i, **hand):
        return RelationFrame(
            frame=i,
            pairs={f"right_hand|{o}": lab for o, lab in hand.items()}
            | {"o1|o2": "touch", "o2|o3": "touch"},
        )

    taken = [frame(i, o1="touch", o2="near", o3="near", o4="far") for i in range(12)]
    passing = [
        frame(12 + i, o1="near", o2="touch" if i % 6 < 5 else "near", o3="far", o4="far")
        for i in range(30)
    ]
    tracks = RelationTracks.from_relations(taken + passing, ["o1", "o2", "o3", "o4"])
    handled = tracks.handled(min_duration=10)
    # o1 is held for 12 frames, o2 only touched 5 frames at a time (flicker) but stands on
    # o1 throughout, o3 and o4 no hand takes and o3 only touches o2
    assert handled.objects == ("o1", "o2") and handled.pairs == (("o1", "o2"),)
    assert handled.hand.shape == (42, 2) and handled.between.shape == (42, 1)
    np.testing.assert_array_equal(handled.hand, tracks.hand[:, :2])
    assert tracks.handled(min_duration=13).objects == tracks.objects  # none taken
    # with no object taken at all, nothing is left out
    untaken = tracks.window(12, 41)
    assert untaken.handled(min_duration=10) is untaken


def test_summary_reports_changes_and_is_hand_invariant():
    labels = ["near"] * 5 + ["touch"] * 5
    left = summarise(_tracks(labels)).objects["o1"]
    rel = [RelationFrame(frame=i + 1, pairs={"right_hand|o1": lab}) for i, lab in enumerate(labels)]
    right = summarise(RelationTracks.from_relations(rel, ["o1"])).objects["o1"]
    assert left == right
    assert left.hand_contact_made and left.approached and not left.retreated
    assert left.hand_nearest == "touch" and left.hand_start == "near"


def test_symbolic_trajectory_comes_from_labels_without_an_advisor(sample):
    demo = next(d for d in sample if d.id == "1204142055")
    traj = SCAE().trajectory(demo)
    assert traj.level == "symbolic"
    assert [s.action for s in traj.steps] == [s.action for s in demo.segments]
    assert all(s.source == "label" for s in traj.steps)
    with pytest.raises(LevelUnavailable, match="needs an Advisor"):
        SCAE().trajectory(demo, "qualitative")


def test_levels_a_demonstration_lacks_are_refused(sample):
    meal = next(d for d in sample if d.intent == "having_meal")
    with pytest.raises(LevelUnavailable, match="no labelled segments"):
        SCAE().trajectory(meal, "symbolic")
    assert SCAE.best_level(meal) == "qualitative"


def test_sample_segmentation_is_on_the_scale_of_sub_activities(sample):
    """SCAE's states from real relations are neither one per frame nor one per video."""
    scae = SCAE()
    for demo in sample:
        if demo.relations and demo.segments:
            n = len(scae.segment(demo, list(demo.relations)))
            assert len(demo.segments) / 3 <= n <= 3 * len(demo.segments), demo.id


def test_metric_demonstration_needs_state_advice():
    demo = Demonstration.model_validate(
        {
            "id": "m",
            "objects": [{"id": "o1", "type": "cup"}],
            "frames": [
                {"frame": 1, "joints": {"right_hand": [0, 0, 2]}, "objects": {"o1": [0, 0, 2]}}
            ],
        }
    )
    with pytest.raises(LevelUnavailable, match="State advice"):
        SCAE().relations(demo, "metric")

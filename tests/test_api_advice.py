"""The Advisor's advice over HTTP (``/advice/action``, ``/advice/state``, ``/advice/reward``):
the action advice from relations, metric frames or a summary, with the frame before the
segment and the previous action, as SCAE gets it for each step; the objects as a list or a
map; the state advice; the reward advice from demonstrations or an episode."""

from __future__ import annotations

import pytest
from api_support import DEMOS, SYMBOLIC, problem
from fastapi.testclient import TestClient

from service.demonstration import Demonstration
from service.episodes import FeatureSpace, build_episodes, fit_layout
from service.vocabulary import JOINTS

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def test_action_advice_from_relations_frames_and_summary(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    segment = demo["segments"][1]
    relations = [f for f in demo["relations"] if segment["start"] <= f["frame"] <= segment["end"]]
    objects = {o["id"]: o["type"] for o in demo["objects"]}
    by_relations = client.post(
        "/advice/action",
        json={"objects": objects, "relations": relations, "previous_action": "null"},
    ).json()
    assert set(by_relations["action_marginals"]) >= {"reaching", "opening", "null"}
    assert abs(sum(by_relations["action_marginals"].values()) - 1) < 1e-6
    assert set(by_relations["affordance_marginals"]) == set(objects)
    by_summary = client.post(
        "/advice/action",
        json={
            "objects": objects,
            "summary": {**by_relations["segment"], "objects": by_relations["summary"]},
            "previous_action": "null",
        },
    ).json()
    assert by_summary["action_marginals"] == by_relations["action_marginals"]
    frames = [
        {
            "frame": i,
            "joints": {"right_hand": [0.5 - 0.05 * i, 0, 1]},
            "objects": {"o1": [0.0, 0, 1]},
        }
        for i in range(12)
    ]
    by_frames = client.post("/advice/action", json={"objects": {"o1": "cup"}, "frames": frames})
    assert by_frames.status_code == 200, by_frames.text
    assert by_frames.json()["summary"]["o1"]["approached"] is True


def test_objects_as_a_demonstration_lists_them_or_as_a_map_give_the_same_answers(
    client: TestClient,
) -> None:
    """A demonstration's objects, sent as they are (a list), are the map's objects."""
    demo = DEMOS[SYMBOLIC]
    as_map = {o["id"]: o["type"] for o in demo["objects"]}
    relations = [f for f in demo["relations"] if 40 <= f["frame"] <= 90]
    answers = [
        client.post("/advice/action", json={"objects": objects, "relations": relations})
        for objects in (demo["objects"], as_map)
    ]
    assert all(r.status_code == 200 for r in answers), answers[0].text
    by_list, by_map = (r.json() for r in answers)
    by_list.pop("cached")
    assert by_map.pop("cached") is True  # the very query the list form asked
    assert by_list.pop("seconds") >= 0 and by_map.pop("seconds") >= 0
    assert by_list == by_map and set(by_list["affordance_marginals"]) == set(as_map)
    frames = [
        {"frame": i, "joints": {"right_hand": [0.9 - 0.03 * i, 0, 1]}, "objects": {"o1": [0, 0, 1]}}
        for i in range(30)
    ]
    states = [
        client.post("/advice/state", json={"objects": objects, "frames": frames})
        for objects in ([{"id": "o1", "type": "cup"}], {"o1": "cup"})
    ]
    assert states[0].status_code == 200, states[0].text
    assert states[0].json() == states[1].json()


OBJECT_FAULTS = [
    ("not a list nor a map", "cup", 422, "body.objects", "a list of {id, type}, or as a map"),
    ("an empty list", [], 422, "body.objects", "at least 1 item"),
    ("an item without a type", [{"id": "o1"}], 422, "body.objects[0].type", "Field required"),
    (
        "an item with an unknown field",
        [{"id": "o1", "type": "cup", "colour": "red"}],
        422,
        "body.objects[0].colour",
        "Extra inputs",
    ),
    (
        "a duplicate id in the list",
        [{"id": "o1", "type": "cup"}, {"id": "o1", "type": "bowl"}],
        422,
        "body.objects[1].id",
        "duplicate id 'o1'",
    ),
    (
        "a joint name as an id in the list",
        [{"id": "head", "type": "cup"}],
        422,
        "body.objects[0].id",
        "'head' is a joint name",
    ),
    ("a joint name as an id in the map", {"head": "cup"}, 422, "body.objects.head", "joint name"),
    ("a type that is not a string", {"o1": 5}, 422, "body.objects.o1", "valid string"),
    (
        "an unknown type in the list",
        [{"id": "o1", "type": "cup"}, {"id": "o2", "type": "spoon"}],
        404,
        "objects[1].type",
        "unknown object type 'spoon'; known: ",
    ),
    ("an unknown type in the map", {"o1": "spoon"}, 404, "objects.o1", "unknown object type"),
]


@pytest.mark.parametrize("path", ["/advice/action", "/advice/state"])
@pytest.mark.parametrize(
    ("name", "objects", "status", "field", "reason"),
    OBJECT_FAULTS,
    ids=[f[0] for f in OBJECT_FAULTS],
)
def test_bad_objects_in_either_form_are_problems_naming_the_field(
    client: TestClient, path, name, objects, status, field, reason
) -> None:
    frame = {"frame": 0, "joints": {"right_hand": [0, 0, 1]}, "objects": {"o1": [0, 0, 1]}}
    body = problem(client.post(path, json={"objects": objects, "frames": [frame]}), status)
    if status == 422:
        assert [(e["field"], reason in e["reason"]) for e in body["errors"]] == [(field, True)]
    else:
        assert body["field"] == field and reason in body["detail"] and "cup" in body["known"]


def step_request(demo: dict, trajectory, k: int) -> dict:
    """The Action advice request for step ``k`` of ``trajectory`` (of ``demo``): the step's
    relations over the trajectory's objects, the frame before it and the previous action."""
    step = trajectory.steps[k]
    objects = [{"id": o, "type": t} for o, t in trajectory.objects.items()]
    entities = set(trajectory.objects) | set(JOINTS)

    def kept(frame: dict) -> dict:
        pairs = {p: r for p, r in frame["pairs"].items() if set(p.split("|")) <= entities}
        return {"frame": frame["frame"], "pairs": pairs}

    relations = [kept(f) for f in demo["relations"] if step.start <= f["frame"] <= step.end]
    before = [kept(f) for f in demo["relations"] if f["frame"] < step.start]
    return {
        "objects": objects,
        "relations": relations,
        **({"previous_relations": before[-1]} if before else {}),
        **({"previous_action": trajectory.steps[k - 1].action} if k else {}),
    }


def test_action_advice_with_its_context_is_the_recognizers_step_for_every_step(
    client: TestClient,
) -> None:
    """A step of SCAE's trajectory, sent with the frame before it and the
    previous step's action, gets the step's action and marginals; without the frame before,
    the answer says it read the segment as a first state."""
    demo = DEMOS[SYMBOLIC]
    scae = client.app.state.backend.scae
    trajectory = scae.trajectory(Demonstration.model_validate(demo), "qualitative")
    assert len(trajectory.steps) >= 5
    for k, step in enumerate(trajectory.steps):
        r = client.post("/advice/action", json=step_request(demo, trajectory, k))
        assert r.status_code == 200, r.text
        advice = r.json()
        assert advice["segment"] == {"start": step.start, "end": step.end}
        assert advice["action"] == step.action, k
        assert advice["action_marginals"] == step.action_marginals, k
        assert advice["affordance_marginals"] == step.affordance_marginals, k
        assert advice["affordances"] == step.affordances, k
        assert advice["summary"] == {o: vars(v) for o, v in step.summary.objects.items()}
        previous = trajectory.steps[k - 1] if k else None
        assert advice["context"] == {
            "previous_frame": previous.end if previous else None,
            "previous_action": previous.action if previous else None,
        }
    # Without the frame before, a step's entry is read from its own first frame, and the
    # answer says so: on this video, some steps then get another action, hence the frame before.
    alone = [
        client.post(
            "/advice/action", json={**step_request(demo, trajectory, k), "previous_relations": None}
        ).json()
        for k in range(1, len(trajectory.steps))
    ]
    assert all(a["context"]["previous_frame"] is None for a in alone)
    assert [a["context"]["previous_action"] for a in alone] == [
        s.action for s in trajectory.steps[:-1]
    ]
    assert any(a["action"] != s.action for a, s in zip(alone, trajectory.steps[1:], strict=True))


def test_the_frame_before_a_segment_is_checked_as_its_frames_are(client: TestClient) -> None:
    frames = [{"frame": i, "pairs": {"right_hand|o1": "touch"}} for i in (5, 6)]
    base = {"objects": [{"id": "o1", "type": "cup"}], "relations": frames}
    cases = [
        (
            {"previous_relations": {"frame": 4, "pairs": {"right_hand|o9": "far"}}},
            'body.previous_relations.pairs["right_hand|o9"]',
            "unknown entity 'o9'",
        ),
        (
            {"previous_relations": {"frame": 5, "pairs": {}}},
            None,
            "previous_relations.frame: 5 is not before the segment's first frame (5)",
        ),
        (
            {"previous_frame": {"frame": 4}},
            "body.previous_frame",
            "the frame before the segment goes with frames",
        ),
        (
            {"previous_relations": {"frame": 4, "pairs": {"right_hand|o1": "close"}}},
            "body.previous_relations.pairs",
            "QDC",
        ),
    ]
    for extra, field, reason in cases:
        body = problem(client.post("/advice/action", json={**base, **extra}), 422)
        assert reason in body["detail"], body
        if field is not None:
            assert [e["field"] for e in body["errors"]] == [field], body
    metric = [
        {"frame": i, "joints": {"right_hand": [0.02 * i, 0, 1]}, "objects": {"o1": [0, 0, 1]}}
        for i in (5, 6)
    ]
    before = {"frame": 4, "joints": {"right_hand": [0.9, 0, 1]}, "objects": {"o1": [0, 0, 1]}}
    entered = client.post(
        "/advice/action",
        json={"objects": {"o1": "cup"}, "frames": metric, "previous_frame": before},
    ).json()
    assert entered["context"]["previous_frame"] == 4
    assert entered["summary"]["o1"]["hand_contact_made"] is True
    assert entered["segment"] == {"start": 5, "end": 6}


def test_state_advice(client: TestClient) -> None:
    units = client.get("/advice/state").json()
    assert units["vocabulary"] == ["touch", "near", "medium", "far"]
    assert units["units"]["mm"]["touch"] == 100.0
    frames = [
        {
            "frame": i,
            "joints": {"right_hand": [0.9 - 0.03 * i, 0, 1]},
            "objects": {"o1": [0.0, 0, 1]},
        }
        for i in range(30)
    ]
    r = client.post(
        "/advice/state", json={"objects": {"o1": "cup"}, "frames": frames, "min_duration": 3}
    ).json()
    labels = [f["pairs"]["right_hand|o1"] for f in r["relations"]]
    assert labels[0] == "far" and labels[-1] == "touch"
    assert len(r["segments"]) >= 2 and r["segments"][0]["start"] == 0


def test_reward_advice_demonstrations_and_episode_agree(client: TestClient) -> None:
    r = client.post("/advice/reward", json={"demonstrations": [DEMOS[SYMBOLIC]]})
    assert r.status_code == 200, r.text
    weights = r.json()["weights"]
    assert max(abs(w) for w in weights.values()) == pytest.approx(1.0)
    assert min(weights.values()) == -0.5  # what the trajectory never activates
    # The learner's form of the same trajectory: the episode of the demonstration's symbolic
    # trajectory, each step the features of every action in its state and the action taken.
    demo = Demonstration.model_validate(DEMOS[SYMBOLIC])
    trajectory = client.app.state.backend.scae.trajectory(demo, "symbolic")
    space, keys = fit_layout([trajectory], FeatureSpace())
    episodes = build_episodes([trajectory], space, keys=keys)
    (walk,) = episodes.demos
    episode = {
        "feature_names": list(episodes.mdp.feature_names),
        "steps": [{"action": a, "features": episodes.mdp.features[s].tolist()} for s, a in walk],
    }
    by_episode = client.post("/advice/reward", json={"episode": episode})
    assert by_episode.status_code == 200, by_episode.text
    assert by_episode.json()["weights"] == weights
    assert by_episode.json()["steps"] == r.json()["steps"] == len(walk)

"""The HTTP API's refusals and failures as problem documents (RFC 9457): bad inputs and their
field paths, bodies over the limit, unexpected errors as 500s, fuzzed bodies never answering
500, inference past its time limit and the default model not ready as 503s."""

from __future__ import annotations

import copy
import random
import threading
from pathlib import Path

import pytest
from api_support import DEMOS, LABELS_ONLY, RELATIONS_ONLY, SYMBOLIC, problem, settings
from fastapi.testclient import TestClient

from service.advisor.in_process import InProcessAdvisor
from service.advisor.mln.inference import InferenceTimeout
from service.api.app import create_app
from service.api.backend import Backend
from service.api.problems import PROBLEM_JSON, format_loc, json_pointer

pytestmark = pytest.mark.java  # HermiT reasons the ontology


BAD_INPUTS = [
    # (name, method, path, kwargs, status, substring of the detail)
    ("no such route", "get", "/nope", {}, 404, "no endpoint"),
    ("wrong method", "delete", "/recognize", {}, 405, "not allowed"),
    ("invalid JSON", "post", "/recognize", {"content": b"{"}, 422, "invalid JSON"),
    ("empty object", "post", "/recognize", {"json": {}}, 422, "demonstration"),
    ("not an object", "post", "/recognize", {"json": [1, 2]}, 422, "dictionary"),
    (
        "unknown field",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS[SYMBOLIC], "colour": "red"}},
        422,
        "colour",
    ),
    (
        "unknown method",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS[SYMBOLIC], "method": "vote"}},
        422,
        "method",
    ),
    (
        "unknown model",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS[SYMBOLIC], "model": "nope"}},
        404,
        "known: default",
    ),
    (
        "level the model lacks",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS[SYMBOLIC], "level": "qualitative"}},
        404,
        "no recognizer for the qualitative level",
    ),
    (
        "only relations, symbolic model",
        "post",
        "/recognize",
        {"json": DEMOS[RELATIONS_ONLY]},
        404,
        "no recognizer for the qualitative level",
    ),
    (
        "level the demo lacks",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS[LABELS_ONLY], "level": "metric"}},
        422,
        "metric",
    ),
    ("deep nesting", "post", "/recognize", {"content": b"[" * 100_000}, 422, "nested"),
    ("huge integer", "post", "/recognize", {"content": b"1" * 5000}, 422, "invalid JSON"),
    ("invalid UTF-8", "post", "/recognize", {"content": b'{"a": "\xff"}'}, 422, "invalid JSON"),
    (
        "text body",
        "post",
        "/recognize",
        {"content": b"hello", "headers": {"content-type": "text/plain"}},
        415,
        "JSON",
    ),
    ("unknown object type (ontology)", "get", "/ontology/objects/spoon", {}, 404, "bowl"),
    ("unknown job", "get", "/jobs/0123", {}, 404, "unknown job"),
    ("unknown model detail", "get", "/models/nope", {}, 404, "known: default"),
    ("unknown model plot", "get", "/models/nope/reward.png", {}, 404, "known"),
    ("intent advice, unknown model", "get", "/advice/intent?model=zz", {}, 404, "known"),
    (
        "action advice without a source",
        "post",
        "/advice/action",
        {"json": {"objects": {"o1": "cup"}}},
        422,
        "exactly one of relations, frames or summary",
    ),
    (
        "action advice, unknown type",
        "post",
        "/advice/action",
        {
            "json": {
                "objects": {"o1": "spoon"},
                "relations": [{"frame": 0, "pairs": {"right_hand|o1": "touch"}}],
            }
        },
        404,
        "unknown object type 'spoon'",
    ),
    (
        "action advice, unknown entity",
        "post",
        "/advice/action",
        {
            "json": {
                "objects": {"o1": "cup"},
                "relations": [{"frame": 0, "pairs": {"right_hand|o9": "touch"}}],
            }
        },
        422,
        "unknown entity 'o9'",
    ),
    (
        "action advice, bad QDC",
        "post",
        "/advice/action",
        {
            "json": {
                "objects": {"o1": "cup"},
                "relations": [{"frame": 0, "pairs": {"right_hand|o1": "adjacent"}}],
            }
        },
        422,
        "QDC",
    ),
    (
        "action advice, bad previous action",
        "post",
        "/advice/action",
        {
            "json": {
                "objects": {"o1": "cup"},
                "previous_action": "juggling",
                "relations": [{"frame": 0, "pairs": {"right_hand|o1": "touch"}}],
            }
        },
        422,
        "juggling",
    ),
    (
        "state, NaN coordinate",
        "post",
        "/advice/state",
        {
            "content": b'{"objects": {"o1": "cup"}, "frames": [{"frame": 0, '
            b'"joints": {"right_hand": [NaN, 0, 0]}, "objects": {"o1": [0, 0, 0]}}]}'
        },
        422,
        "finite number",
    ),
    (
        "reward advice, mixed intents",
        "post",
        "/advice/reward",
        {"json": {"demonstrations": [DEMOS[SYMBOLIC], DEMOS[LABELS_ONLY]]}},
        422,
        "one intent",
    ),
    (
        "reward advice, ragged episode",
        "post",
        "/advice/reward",
        {
            "json": {
                "episode": {
                    "feature_names": ["a", "b"],
                    "steps": [{"action": 0, "features": [[1, 0], [0]]}],
                }
            }
        },
        422,
        "one value per feature",
    ),
    (
        "intent advice, wrong lengths",
        "post",
        "/advice/intent",
        {"json": {"criteria": ["a", "b"], "weights": {"x": [1.0]}}},
        422,
        "one value",
    ),
    (
        "too many frames",
        "post",
        "/recognize",
        {
            "json": {
                **DEMOS[SYMBOLIC],
                "segments": None,
                "relations": [{"frame": i, "pairs": {}} for i in range(1001)],
            }
        },
        413,
        "AFFIRL_MAX_FRAMES",
    ),
    (
        "too many objects",
        "post",
        "/recognize",
        {
            "json": {
                **DEMOS[LABELS_ONLY],
                "objects": [{"id": f"o{i}", "type": "box"} for i in range(1, 6)],
            }
        },
        413,
        "AFFIRL_MAX_OBJECTS",
    ),
    (
        "body over the limit",
        "post",
        "/recognize",
        {"content": b" " * (2 * 1024 * 1024 + 1)},
        413,
        "AFFIRL_MAX_BODY",
    ),
]


@pytest.mark.parametrize(
    ("name", "method", "path", "kwargs", "status", "text"),
    BAD_INPUTS,
    ids=[b[0] for b in BAD_INPUTS],
)
def test_bad_inputs(client: TestClient, name, method, path, kwargs, status, text) -> None:
    body = problem(getattr(client, method)(path, **kwargs), status)
    assert text in body["detail"], body


def test_validation_errors_carry_field_paths(client: TestClient) -> None:
    demo = copy.deepcopy(DEMOS[SYMBOLIC])
    demo["objects"].append({"id": "o1", "type": "cup"})
    demo["segments"][0]["action"] = "juggling"
    body = problem(client.post("/recognize", json=demo), 422)
    fields = {e["field"]: e for e in body["errors"]}
    # a bare document's faults are at its own paths
    assert fields["body.objects[2].id"]["pointer"] == "/objects/2/id"
    # a name the model's world lacks is told at the path the user sent too
    demo = copy.deepcopy(DEMOS[SYMBOLIC])
    demo["segments"][0]["action"] = "juggling"
    (error,) = problem(client.post("/recognize", json=demo), 422)["errors"]
    assert error["field"] == "body.segments[0].action"
    assert error["pointer"] == "/segments/0/action" and "unknown action" in error["reason"]
    demo = copy.deepcopy(DEMOS[SYMBOLIC])
    demo["objects"].append({"id": "o1", "type": "cup"})
    wrapped = client.post("/recognize", json={"demonstration": demo})
    fields = {e["field"] for e in problem(wrapped, 422)["errors"]}
    assert "body.demonstration.objects[2].id" in fields  # moved out of the model-level message


def test_chunked_body_over_the_limit(client: TestClient) -> None:
    def chunks():
        for _ in range(40):
            yield b" " * 65536

    body = problem(client.post("/recognize", content=chunks()), 413)
    assert "AFFIRL_MAX_BODY" in body["detail"]


def test_an_object_type_the_models_world_lacks_is_a_422_naming_the_nearest(
    client: TestClient,
) -> None:
    """A fault in the body: 422 at the field the user sent, with the world's types and the
    nearest one, at every level (the bare form and the wrapped one alike)."""
    demo = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    demo["objects"][0]["type"] = "cupp"
    (error,) = problem(client.post("/recognize", json=demo), 422)["errors"]
    assert error["field"] == "body.objects[0].type" and error["input"] == "cupp"
    assert "did you mean 'cup'?" in error["reason"] and "medcinebox" in error["reason"]
    labelled = copy.deepcopy(DEMOS[LABELS_ONLY])
    labelled["objects"][0]["type"] = "Microwave"
    wrapped = client.post("/recognize", json={"demonstration": labelled})
    (error,) = problem(wrapped, 422)["errors"]
    assert error["field"] == "body.demonstration.objects[0].type"
    assert "did you mean 'microwave'?" in error["reason"]


def test_an_unknown_entity_is_one_problem_that_lists_the_joints(client: TestClient) -> None:
    demo = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    demo["relations"][0]["pairs"]["right_hand|o3"] = "near"
    body = problem(client.post("/recognize", json=demo), 422)
    unknown = [e for e in body["errors"] if "unknown entity" in e["reason"]]
    assert len(body["errors"]) == 1 and len(unknown) == 1  # not split at its "; "
    reason = unknown[0]["reason"]
    assert "'o3'" in reason and "right_hand" in reason and "left_foot" in reason
    assert unknown[0]["field"] == 'body.relations[0].pairs["right_hand|o3"]'


def test_unexpected_errors_are_500_problems(tmp_path: Path) -> None:
    app = create_app(settings(tmp_path))

    @app.get("/boom")
    def boom() -> None:
        raise RuntimeError("kaboom")

    # No lifespan (no `with`): nothing is loaded, the route does not need the backend.
    body = problem(TestClient(app, raise_server_exceptions=False).get("/boom"), 500)
    assert "incident" in body and "kaboom" not in body["detail"]


def test_fuzzed_inputs_never_answer_500(client: TestClient) -> None:
    """Random mutations of valid bodies: every answer is a 2xx or a 4xx/503 problem."""
    rng = random.Random(0)
    weird = [
        None,
        -1,
        0,
        1e308,
        -1e308,
        "",
        "x" * 70,
        "touch",
        [],
        {},
        [[]],
        {"a": {}},
        True,
        3.5,
        "o1",
        "head|o1",
        [0, 0, 0],
        {"o1": "far"},
    ]
    seeds = [
        ("/recognize", {"demonstration": DEMOS[SYMBOLIC]}),
        ("/recognize", {"demonstration": DEMOS[LABELS_ONLY], "method": "likelihood"}),
        (
            "/advice/action",
            {
                "objects": {"o1": "cup"},
                "relations": [
                    {"frame": 0, "pairs": {"right_hand|o1": "near"}},
                    {"frame": 1, "pairs": {"right_hand|o1": "touch"}},
                ],
            },
        ),
        (
            "/advice/state",
            {
                "objects": {"o1": "cup"},
                "frames": [
                    {
                        "frame": 0,
                        "joints": {"right_hand": [0, 0, 0]},
                        "objects": {"o1": [0.5, 0, 0]},
                    },
                    {
                        "frame": 1,
                        "joints": {"right_hand": [0.4, 0, 0]},
                        "objects": {"o1": [0.5, 0, 0]},
                    },
                ],
            },
        ),
        ("/advice/intent", {"criteria": ["a", "b"], "weights": {"x": [1, 0], "y": [0, 1]}}),
    ]
    statuses = set()
    for case in range(120):
        path, seed = seeds[case % len(seeds)]
        body = copy.deepcopy(seed)
        for _ in range(rng.randint(1, 3)):
            _mutate(body, rng, weird)
        r = client.post(path, json=body)
        statuses.add(r.status_code)
        assert r.status_code < 500 or r.status_code == 503, (path, body, r.text)
        if r.status_code >= 400:
            assert r.headers["content-type"].startswith(PROBLEM_JSON)
    assert 422 in statuses


def _mutate(node, rng: random.Random, weird: list) -> None:
    """Replace, delete or add one value somewhere in a JSON document (in place)."""
    path = []
    while isinstance(node, dict | list) and node and rng.random() < 0.7:
        key = rng.choice(list(node)) if isinstance(node, dict) else rng.randrange(len(node))
        path.append((node, key))
        node = node[key]
    if not path:
        return
    parent, key = path[-1]
    action = rng.random()
    if action < 0.7:
        parent[key] = copy.deepcopy(rng.choice(weird))
    elif isinstance(parent, dict) and action < 0.85:
        parent.pop(key)
    elif isinstance(parent, dict):
        parent[rng.choice(["extra", "frames", "segments", "units"])] = rng.choice(weird)
    else:
        parent.append(copy.deepcopy(rng.choice(weird)))


def test_loc_formatting() -> None:
    loc = ("body", "demonstration", "relations", 3, "pairs", "head|o1")
    assert format_loc(loc) == 'body.demonstration.relations[3].pairs["head|o1"]'
    assert json_pointer(("body", "a/b", 0)) == "/a~1b/0"


def test_inference_time_limit_is_503_with_retry_after(client: TestClient, monkeypatch) -> None:
    advisor = client.app.state.backend.advisor

    def slow(*args, **kw):
        raise InferenceTimeout(10.0, "enumeration", 4096, waited_for_lock=False)

    monkeypatch.setattr(advisor, "action_advice", slow)
    r = client.post(
        "/advice/action",
        json={
            "objects": {"o1": "cup"},
            "relations": [{"frame": 0, "pairs": {"right_hand|o1": "touch"}}],
        },
    )
    body = problem(r, 503)
    assert r.headers["retry-after"] == "10" and "time limit" in body["detail"]


def test_default_model_not_ready_is_503(client: TestClient, tmp_path: Path) -> None:
    """Until the default model is stored, /recognize with it answers 503 + Retry-After and
    /ready says why, while /health answers."""
    loaded = client.app.state.backend.advisor._reasoner  # reuse the module's Advisor
    backend = Backend(settings(tmp_path), InProcessAdvisor(loader=lambda: loaded))
    gate = threading.Event()

    def slow_default(levels) -> None:
        backend.default.state = "training"
        gate.wait(30)

    backend._ensure_default = slow_default
    try:
        with TestClient(create_app(backend=backend)) as c:
            assert c.get("/health").status_code == 200
            r = c.post("/recognize", json=DEMOS[SYMBOLIC])
            assert "being trained" in problem(r, 503)["detail"] and r.headers["retry-after"]
            ready = problem(c.get("/ready"), 503)
            assert ready["checks"]["default_model"]["state"] == "training"
            gate.set()
    finally:
        gate.set()

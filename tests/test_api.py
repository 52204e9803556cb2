"""Fast in-process checks of the HTTP API (FastAPI TestClient): routing, problem documents,
limits, API keys, the model store and the two Advisor clients.

One app per module with a temporary model store and a symbolic-only default model (trained
in about a second); the real Advisor (HermiT, pracmln) is loaded once. The HTTP-level
behaviour of a real uvicorn server is in ``tests/integration/test_http.py``.
"""

from __future__ import annotations

import copy
import json
import random
import threading
import time
from pathlib import Path

import httpx
import pytest
from fastapi.testclient import TestClient

from mln_rules import RULES_DIR
from service.advisor.in_process import FairLock, InProcessAdvisor
from service.advisor.mln.inference import InferenceTimeout
from service.advisor.remote import RemoteAdvisor
from service.api import schemas
from service.api.app import create_app
from service.api.backend import Backend
from service.api.problems import PROBLEM_JSON, format_loc, json_pointer
from service.api.settings import Settings
from service.cli import build_parser
from service.data import SAMPLE_DEMOS
from service.demonstration import Demonstration
from service.models import data_fingerprint, train_model
from service.scae.summary import RelationTracks, summarise
from service.vocabulary import JOINTS

pytestmark = pytest.mark.java  # HermiT reasons the ontology

KEY = "test-write-key"
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
SYMBOLIC = "0510180218"  # taking_food: segments + relations, microwave and cup
LABELS_ONLY = "0510175431"  # arranging_objects: segments only
RELATIONS_ONLY = "0510182019"  # having_meal: relations only


def wait_ready(client: TestClient, timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        r = client.get("/ready")
        if r.status_code == 200:
            return r.json()
        time.sleep(0.2)
    raise AssertionError(f"not ready: {r.json()}")


def settings(tmp: Path, **kw) -> Settings:
    base = {
        "models": tmp,
        "default_levels": ("symbolic",),
        "api_key": KEY,
        "rules_dir": RULES_DIR,
        "max_body": 2 * 1024 * 1024,
        "max_frames": 1000,
        "max_objects": 4,
    }
    return Settings(**{**base, **kw})


@pytest.fixture(scope="module")
def client(tmp_path_factory) -> TestClient:
    app = create_app(settings(tmp_path_factory.mktemp("store")))
    with TestClient(app) as c:
        wait_ready(c)
        yield c


def test_a_started_service_leaves_what_it_loaded_out_of_garbage_collection(tmp_path) -> None:
    """The loaded ontology, MLNs and models are frozen (service.runtime), so the collector's
    full passes, which scanned them all in each of the slowest warm requests, skip them."""
    import subprocess
    import sys

    script = (
        "import gc, sys\n"
        "from pathlib import Path\n"
        "from service.api.backend import Backend\n"
        "from service.api.settings import Settings\n"
        "before = gc.get_freeze_count()\n"
        "backend = Backend(Settings(models=Path(sys.argv[1]), default_levels=('symbolic',)))\n"
        "backend.start(background=False)\n"
        "backend.advisor.wait(120)\n"
        "loaded = backend.advisor._require()\n"
        "tracked = {id(o) for o in gc.get_objects()}\n"
        "made_later = [object()]\n"
        "print(before, backend.advisor.status()['ready'],\n"
        "      id(loaded.ontology) in tracked, id(loaded.action_engine) in tracked,\n"
        "      any(o is made_later for o in gc.get_objects()))\n"
        "backend.close()\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout.split()
    # the Advisor's ontology and MLN engine are frozen (the collector's passes no longer see
    # them); what is made afterwards is collected as usual
    assert out == ["0", "True", "False", "False", "True"]


def problem(r: httpx.Response, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith(PROBLEM_JSON)
    body = r.json()
    assert body["status"] == status and body["title"] and body["detail"]
    return body


# --------------------------------------------------------------------------------------------
# health and recognition


def test_health_and_ready(client: TestClient) -> None:
    assert client.get("/health").json()["status"] == "ok"
    checks = client.get("/ready").json()["checks"]
    assert checks["advisor"]["ready"] and checks["advisor"]["ontology"]["reasoned"]
    assert checks["default_model"] == {
        **checks["default_model"],
        "state": "ready",
        "present": True,
        "levels": ["symbolic"],
    }
    # it was trained on this start: what training was doing is not told once it is done
    assert "progress" not in checks["default_model"]


def test_recognize_wrapped_bare_and_query_options(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    wrapped = client.post("/recognize", json={"demonstration": demo, "method": "likelihood"})
    assert wrapped.status_code == 200, wrapped.text
    body = wrapped.json()
    assert body["intent"] == "taking_food" and body["best"] == ["taking_food"]
    assert body["method"] == "likelihood" and body["level"] == body["model_level"] == "symbolic"
    assert [r["rank"] for r in body["ranking"]] == sorted(r["rank"] for r in body["ranking"])
    assert {s["source"] for s in body["trajectory"]["steps"]} == {"label"}
    assert body["reward_weights"] and body["drivers"] and body["timing"]["total_ms"] > 0
    assert body["labelled_intent"] == "taking_food"
    # A bare demonstration with the options in the query string gives the same answer, and
    # a body without a content type is read as JSON.
    bare = client.post("/recognize?method=likelihood", content=json.dumps(demo))
    assert "content-type" not in bare.request.headers
    assert _stable(bare.json()) == _stable(body)


def test_the_intent_label_is_never_used(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    relabelled = {**demo, "intent": "making_cereal"}
    unlabelled = {k: v for k, v in demo.items() if k != "intent"}
    answers = [
        _stable(client.post("/recognize", json=d).json()) for d in (demo, relabelled, unlabelled)
    ]
    for a in answers:
        a.pop("labelled_intent")
    assert answers[0] == answers[1] == answers[2]


def test_the_order_of_the_objects_does_not_matter(client: TestClient) -> None:
    demo = DEMOS[SYMBOLIC]
    listed = client.post("/recognize", json=demo).json()
    food_first = client.post("/recognize", json={**demo, "objects": demo["objects"][::-1]}).json()
    microwave = next(o["id"] for o in demo["objects"] if o["type"] == "microwave")
    assert listed["key_object"] == food_first["key_object"] == microwave
    for answer in (listed, food_first):
        answer["trajectory"].pop("objects")
    assert _stable(food_first) == _stable(listed)


def _on_the_previous_end(demo: dict, index: int) -> dict:
    """``demo`` with segment ``index`` starting on the frame the segment before ends on (the
    CAD-120 labelling glitch; the sample's segments start a frame after)."""
    demo = copy.deepcopy(demo)
    demo["segments"][index]["start"] = demo["segments"][index - 1]["end"]
    return demo


def test_a_segment_on_the_previous_end_is_recognised_with_a_warning(
    client: TestClient, tmp_path: Path, monkeypatch, capsys
) -> None:
    demo = DEMOS[SYMBOLIC]
    end = demo["segments"][2]["end"]
    assert demo["segments"][3]["start"] == end + 1
    glitched = _on_the_previous_end(demo, 3)
    r = client.post("/recognize", json={"demonstration": glitched, "method": "likelihood"})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["warnings"] == [
        f"segments[3].start: {end} moved to {end + 1}: the segment started on the frame "
        "segments[2] ends on (a CAD-120 labelling glitch); that frame stays with segments[2]"
    ]
    # Resolved, the segments are the sample's own: the same answer but for the warning.
    plain = client.post("/recognize", json={"demonstration": demo, "method": "likelihood"})
    assert plain.json()["warnings"] == []
    answer["warnings"] = []
    assert _stable(answer) == _stable(plain.json())
    assert answer["trajectory"]["steps"][3]["start"] == end + 1
    # The bare form says so too, and so does `affirl recognize`, on stderr.
    assert (
        client.post("/recognize", json=glitched)
        .json()["warnings"][0]
        .startswith("segments[3].start: ")
    )
    path = tmp_path / "glitch.json"
    path.write_text(json.dumps(glitched))
    monkeypatch.setattr(
        httpx,
        "post",
        lambda url, **kw: client.post(
            "/recognize", **{k: v for k, v in kw.items() if k in ("json", "params", "headers")}
        ),
    )
    args = build_parser().parse_args(["recognize", str(path), "--server", "http://x"])
    assert args.func(args) == 0
    assert f"warning: {path}: segments[3].start: {end} moved to" in capsys.readouterr().err


def test_a_real_overlap_of_segments_is_still_refused(client: TestClient) -> None:
    demo = _on_the_previous_end(DEMOS[SYMBOLIC], 3)
    demo["segments"][3]["start"] -= 1  # two frames shared: not the boundary glitch
    body = problem(client.post("/recognize", json=demo), 422)
    (error,) = body["errors"]
    assert error["field"] == "body.segments[3]"  # where the bare document has it
    assert "overlaps or precedes segments[2]" in error["reason"]


def _stable(answer: dict) -> dict:
    """An answer without its timings (which differ from run to run)."""
    answer = copy.deepcopy(answer)
    answer.pop("timing", None)
    for step in answer.get("trajectory", {}).get("steps", []):
        step.pop("seconds", None)
    return answer


# --------------------------------------------------------------------------------------------
# problems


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
    assert fields["body.segments[0].action"]["pointer"] == "/segments/0/action"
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


def test_unknown_object_type_below_the_symbolic_level(client: TestClient) -> None:
    demo = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    demo["objects"][0]["type"] = "spoon"
    body = problem(client.post("/recognize", json=demo), 404)
    assert body["field"] == "demonstration.objects[0].type" and "cup" in body["known"]
    # At the symbolic level too: the reward features are by the objects' O-PrO classes
    labelled = copy.deepcopy(DEMOS[LABELS_ONLY])
    labelled["objects"][0]["type"] = "spoon"
    body = problem(client.post("/recognize", json=labelled), 404)
    assert body["field"] == "demonstration.objects[0].type" and "cup" in body["known"]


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


def test_fair_lock_bounds_the_wait() -> None:
    lock = FairLock()
    held, release = threading.Event(), threading.Event()

    def holder() -> None:
        with lock.hold(1.0):
            held.set()
            release.wait(5)

    thread = threading.Thread(target=holder)
    thread.start()
    held.wait(5)
    with pytest.raises(InferenceTimeout, match="waiting for another"), lock.hold(0.05):
        pass
    release.set()
    thread.join()
    with lock.hold(0.05):
        pass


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


def test_a_failed_job_stores_nothing(client: TestClient, monkeypatch) -> None:
    store = client.app.state.backend.store

    def full(model):
        raise OSError("No space left on device")

    monkeypatch.setattr(store, "save", full)
    r = client.post(
        "/models",
        json={"id": "doomed", "levels": ["symbolic"], "demonstrations": [DEMOS[SYMBOLIC]]},
        headers={"X-API-Key": KEY},
    )
    job = wait_job(client, r.json())
    assert job["state"] == "failed" and "No space left" in job["error"]["detail"]
    monkeypatch.undo()
    problem(client.get("/models/doomed"), 404)
    assert "doomed" not in [m["id"] for m in client.get("/models").json()["models"]]


# --------------------------------------------------------------------------------------------
# API keys


def test_writes_need_the_key(client: TestClient) -> None:
    body = {"id": "m1", "demonstrations": [DEMOS[SYMBOLIC]]}
    assert "X-API-Key" in problem(client.post("/models", json=body), 401)["detail"]
    problem(client.post("/models", json=body, headers={"X-API-Key": "wrong"}), 401)
    problem(client.delete("/models/m1"), 401)


def test_writes_disabled_without_a_key_and_keyed_reads(tmp_path: Path) -> None:
    # Without the lifespan (no `with`), nothing loads: enough for the key checks.
    closed = TestClient(create_app(settings(tmp_path / "a", api_key=None)))
    body = problem(closed.post("/models", json={"id": "m"}, headers={"X-API-Key": "x"}), 403)
    assert "AFFIRL_API_KEY" in body["detail"]
    keyed = TestClient(create_app(settings(tmp_path / "b", read_key="reader")))
    assert keyed.get("/health").status_code == 200
    problem(keyed.get("/models"), 401)
    problem(keyed.post("/recognize", json=DEMOS[SYMBOLIC]), 401)
    for key in ("reader", KEY):  # the write key also reads; the store is not open: 503
        assert keyed.get("/models", headers={"X-API-Key": key}).status_code == 503


def test_the_document_says_which_key_is_required(tmp_path: Path) -> None:
    """Writes require the key; reads accept one and need it only with AFFIRL_READ_KEY (``{}``
    among the requirements: no key will do), the health checks and the schema take none."""
    document = TestClient(create_app(settings(tmp_path))).get("/openapi.json").json()
    security = {
        (method.upper(), path): operation.get("security")
        for path, operations in document["paths"].items()
        for method, operation in operations.items()
    }
    writes = {("POST", "/models"), ("DELETE", "/models/{model_id}")}
    open_ = {("GET", "/health"), ("GET", "/ready"), ("GET", "/schemas/demonstration-v1.json")}
    assert {op: security[op] for op in writes} == dict.fromkeys(writes, [{"WriteKey": []}])
    assert {op: security[op] for op in open_} == dict.fromkeys(open_, None)
    reads = set(security) - writes - open_
    assert ("POST", "/recognize") in reads and ("GET", "/jobs/{job_id}") in reads
    assert {op: security[op] for op in reads} == dict.fromkeys(reads, [{}, {"ReadKey": []}])
    schemes = document["components"]["securitySchemes"]
    assert {s["name"] for s in schemes.values()} == {"X-API-Key"}
    assert "AFFIRL_READ_KEY" in schemes["ReadKey"]["description"]


# --------------------------------------------------------------------------------------------
# models and jobs


def wait_job(client: TestClient, job: dict, timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    while job["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.1)
        job = client.get(f"/jobs/{job['id']}").json()
    return job


def test_train_use_and_delete_a_model(client: TestClient) -> None:
    demos = [DEMOS[i] for i in ("0510175411", "0510175829", "0510180218", "1204144410")]
    r = client.post(
        "/models",
        json={
            "id": "small",
            "demonstrations": demos,
            "levels": ["symbolic"],
            "method": "likelihood",
            "description": "four",
        },
        headers={"X-API-Key": KEY},
    )
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"/jobs/{r.json()['id']}"
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    assert job["result"]["levels"] == ["symbolic"] and job["progress"]
    detail = client.get("/models/small").json()
    assert detail["intents"] == [
        "arranging_objects",
        "picking_objects",
        "stacking_objects",
        "taking_food",
    ]
    weights = detail["levels"]["symbolic"]["weights"]["taking_food"]
    assert set(weights) == set(detail["levels"]["symbolic"]["feature_names"])
    # the training data's fingerprint, as `affirl train` stores it too
    sent = [Demonstration.model_validate(d) for d in demos]
    assert detail["training"]["data_sha256"] == data_fingerprint(sent)
    listed = {m["id"]: m for m in client.get("/models").json()["models"]}
    assert listed["small"]["available"] and listed["default"]["available"]
    answer = client.post(
        "/recognize", json={"demonstration": DEMOS["0510180342"], "model": "small"}
    ).json()
    assert answer["model"] == "small" and answer["method"] == "likelihood"
    png = client.get("/models/small/reward.png")
    assert png.headers["content-type"] == "image/png" and png.content[:4] == b"\x89PNG"
    advice = client.get("/advice/intent", params={"model": "small"}).json()
    assert advice["levels"]["symbolic"]["intents"] == detail["intents"]
    # An existing id needs "replace"; "default" is reserved and cannot be deleted.
    again = {"id": "small", "demonstrations": demos}
    assert (
        "replace"
        in problem(client.post("/models", json=again, headers={"X-API-Key": KEY}), 409)["detail"]
    )
    problem(
        client.post("/models", json={**again, "id": "default"}, headers={"X-API-Key": KEY}), 409
    )
    problem(client.delete("/models/default", headers={"X-API-Key": KEY}), 409)
    assert client.delete("/models/small", headers={"X-API-Key": KEY}).status_code == 204
    problem(client.get("/models/small"), 404)
    problem(client.delete("/models/small", headers={"X-API-Key": KEY}), 404)


def test_training_refusals_happen_before_a_job(client: TestClient) -> None:
    key = {"X-API-Key": KEY}
    unlabelled = {k: v for k, v in DEMOS[SYMBOLIC].items() if k != "intent"}
    body = problem(
        client.post("/models", json={"id": "x", "demonstrations": [unlabelled]}, headers=key), 422
    )
    assert "nothing to train" in body["detail"]
    spoon = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    spoon["objects"][0]["type"] = "spoon"
    body = problem(
        client.post("/models", json={"id": "x", "demonstrations": [spoon]}, headers=key), 404
    )
    assert body["field"] == "demonstrations[0].objects[0].type"
    problem(
        client.post("/models", json={"id": "../x", "demonstrations": [unlabelled]}, headers=key),
        422,
    )


# --------------------------------------------------------------------------------------------
# advice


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


def test_remote_advisor_gives_the_in_process_answers(client: TestClient) -> None:
    """RemoteAdvisor over this app's own /advice endpoints = InProcessAdvisor."""
    backend: Backend = client.app.state.backend
    local = backend.advisor
    assert isinstance(local, InProcessAdvisor)
    remote = RemoteAdvisor("http://testserver", transport=client._transport)
    try:
        assert remote.status()["ready"]
        assert remote.object_types() == local.object_types()
        assert remote.object_knowledge("bowl") == local.object_knowledge("bowl")
        assert {u: a.boundaries for u, a in remote.state_units().items()} == {
            u: a.boundaries for u, a in local.state_units().items()
        }
        demo = Demonstration.model_validate(DEMOS[SYMBOLIC])
        tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
        summary = summarise(tracks.window(40, 90))
        a, b = (c.action_advice(demo.object_types, summary, "reaching") for c in (local, remote))
        assert a.action_marginals == b.action_marginals
        assert a.affordance_marginals == b.affordance_marginals
        model = train_model([demo], None, model_id="m", levels=["symbolic"])
        rec = model.recognizers["symbolic"]
        from service.episodes import build_episodes

        trajectory = backend.scae.trajectory(demo, "symbolic")
        episodes = build_episodes([trajectory], rec.space_, rec.gamma)
        walk = episodes.demos[0]
        assert (
            local.reward_advice(episodes.mdp, walk) == remote.reward_advice(episodes.mdp, walk)
        ).all()
        remote_intent = remote.intent_advice(rec.weights_, rec.feature_names_)
        assert remote_intent == local.intent_advice(rec.weights_, rec.feature_names_)
        with pytest.raises(KeyError, match="known types"):
            remote.object_knowledge("spoon")
    finally:
        remote.close()


def test_reward_advice_for_an_episode_through_a_remote_advisor(client: TestClient) -> None:
    """The learner's form of the reward advice (an episode) on a service whose Advisor is
    another service's: the same weights as in-process."""
    local: Backend = client.app.state.backend
    remote = RemoteAdvisor("http://testserver", transport=client._transport)
    try:
        chained = Backend(local.settings, remote)
        request = schemas.RewardAdviceRequest.model_validate(
            {
                "episode": {
                    "feature_names": ["a", "b", "c"],
                    "steps": [
                        {"action": 0, "features": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]},
                        {"action": 1, "features": [[0.0, 0.0, 0.0], [1.0, 0.5, 0.0]]},
                    ],
                }
            }
        )
        assert chained.advice.reward_advice(request) == local.advice.reward_advice(request)
    finally:
        remote.close()


def test_remote_advisor_down_is_503() -> None:
    remote = RemoteAdvisor("http://127.0.0.1:9", timeout=2)
    with pytest.raises(Exception) as info:
        remote.object_types()
    assert info.value.status == 503 and "cannot reach" in info.value.detail
    assert remote.status()["ready"] is False


# --------------------------------------------------------------------------------------------
# settings and CLI


def test_settings_from_env() -> None:
    s = Settings.from_env(
        {
            "AFFIRL_PORT": "9000",
            "AFFIRL_DEFAULT_LEVELS": "qualitative, symbolic",
            "AFFIRL_API_KEY": "k",
            "AFFIRL_MODELS": "~/m",
        },
        port=None,
    )
    assert s.port == 9000 and s.default_levels == ("symbolic", "qualitative")
    assert s.writes_enabled and not str(s.models).startswith("~")
    assert Settings.from_env({"AFFIRL_DEFAULT_LEVELS": "none"}).default_levels == ()
    assert Settings.from_env({}, port=1234).port == 1234
    with pytest.raises(ValueError, match="AFFIRL_PORT"):
        Settings.from_env({"AFFIRL_PORT": "eighty"})
    with pytest.raises(ValueError, match="AFFIRL_DEFAULT_LEVELS"):
        Settings.from_env({"AFFIRL_DEFAULT_LEVELS": "symbolic,vibes"})
    assert Settings.from_env(Settings(api_key="k", port=1).to_env()).port == 1


def test_cli_recognize_through_the_app(
    client: TestClient, tmp_path: Path, monkeypatch, capsys
) -> None:
    """``affirl recognize FILE --server URL`` prints the ranking; httpx is pointed at the
    in-process app."""
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(DEMOS[SYMBOLIC]))
    monkeypatch.setattr(
        httpx,
        "post",
        lambda url, **kw: client.post(
            "/recognize", **{k: v for k, v in kw.items() if k in ("json", "params", "headers")}
        ),
    )
    args = build_parser().parse_args(
        ["recognize", str(path), "--server", "http://x", "--method", "likelihood"]
    )
    assert args.func(args) == 0
    printed = capsys.readouterr().out.splitlines()
    assert "taking_food" in printed[0]
    assert "  key object (key:* features): o1 (microwave)" in printed
    args = build_parser().parse_args(
        ["recognize", str(path), "--server", "http://x", "--model", "nope"]
    )
    assert args.func(args) == 1
    assert "unknown model" in capsys.readouterr().err


def test_cli_recognize_in_process(client: TestClient, tmp_path: Path, monkeypatch, capsys) -> None:
    """Without --server the command runs the backend here, on the given model store."""
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(DEMOS[SYMBOLIC]))
    monkeypatch.setenv("AFFIRL_DEFAULT_LEVELS", "symbolic")
    monkeypatch.setenv("AFFIRL_RULES_DIR", str(RULES_DIR))
    store = client.app.state.settings.models
    args = build_parser().parse_args(
        ["recognize", str(path), "--models", str(store), "--method", "likelihood", "--json"]
    )
    assert args.func(args) == 0
    answer = json.loads(capsys.readouterr().out)
    served = client.post(
        "/recognize", json={"demonstration": DEMOS[SYMBOLIC], "method": "likelihood"}
    ).json()
    assert _stable(answer) == _stable(served)


def test_an_unknown_entity_is_one_problem_that_lists_the_joints(client: TestClient) -> None:
    demo = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    demo["relations"][0]["pairs"]["right_hand|o3"] = "near"
    body = problem(client.post("/recognize", json=demo), 422)
    unknown = [e for e in body["errors"] if "unknown entity" in e["reason"]]
    assert len(body["errors"]) == 1 and len(unknown) == 1  # not split at its "; "
    reason = unknown[0]["reason"]
    assert "'o3'" in reason and "right_hand" in reason and "left_foot" in reason
    assert unknown[0]["field"] == 'body.relations[0].pairs["right_hand|o3"]'


def test_training_says_which_intents_a_level_left_out(client: TestClient) -> None:
    labelled = [DEMOS[i] for i in ("0510175411", "0510180218")]  # arranging, taking food
    meal = {**DEMOS[RELATIONS_ONLY], "id": "meal"}  # having_meal, relations only
    r = client.post(
        "/models",
        json={"id": "partial", "demonstrations": [*labelled, meal], "levels": ["symbolic"]},
        headers={"X-API-Key": KEY},
    )
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    why = "none of its 1 demonstrations has the segments the symbolic level learns from"
    trained = job["result"]["trained"]["symbolic"]
    assert trained["left_out"] == {"having_meal": why}
    assert trained["demonstrations_per_intent"] == {"arranging_objects": 1, "taking_food": 1}
    assert any("left out of the symbolic level: having_meal" in p for p in job["progress"])
    detail = client.get("/models/partial").json()
    assert detail["training"]["levels"]["symbolic"]["left_out"] == {"having_meal": why}


def test_post_models_learns_the_mlns_into_the_model_when_asked(client: TestClient) -> None:
    """learn_mln: the MLNs learned from the demonstrations' labelled segments go into the
    model (the CLI's --learn-mln, tests/test_train_cli.py, checks recognition uses them);
    asked of demonstrations without labelled segments it is refused before any job."""
    demos = [DEMOS[i] for i in ("0510180218", "0510181236")]  # segments and relations
    body = {"id": "own-mln", "demonstrations": demos, "levels": ["qualitative"]}
    r = client.post("/models", json={**body, "learn_mln": True}, headers={"X-API-Key": KEY})
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    assert any("learning the MLNs" in p for p in job["progress"])
    mln = client.get("/models/own-mln").json()["training"]["mln"]
    assert mln["learned_from"] == 2 and set(mln["sha256"]) == {"action", "affordance"}
    bare = {**body, "id": "no-mln", "demonstrations": [DEMOS[RELATIONS_ONLY]], "learn_mln": True}
    refused = problem(client.post("/models", json=bare, headers={"X-API-Key": KEY}), 422)
    assert refused["detail"].startswith("learn_mln: ")

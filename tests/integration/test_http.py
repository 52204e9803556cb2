"""HTTP integration tests: the real service (uvicorn subprocesses on free loopback ports,
real HermiT, real pracmln), driven over raw HTTP with httpx.

One server per module on a temporary model store, with a symbolic-only default model (the
full default, qualitative included, takes minutes to train); one test trains a qualitative
model on a few demonstrations and the others reuse it. Further servers are started for
restart persistence, several workers, and a learner that uses a separate Advisor service.
"""

from __future__ import annotations

import copy
import json
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest
from live import Server, stable, wait_job

from service.data import SAMPLE_DEMOS
from service.worlds import load_world

KEY = "integration-key"
HEADERS = {"X-API-Key": KEY}
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
MAX_BODY = 4 * 1024 * 1024
MAX_FRAMES = 2000

# One demonstration per intent of the sample that carries labelled segments.
SYMBOLIC = {
    "arranging_objects": "0510175554",
    "picking_objects": "0510175921",
    "taking_food": "0510180342",
    "cleaning_objects": "0510181310",
    "making_cereal": "1204142227",
    "taking_medicine": "1204143959",
    "stacking_objects": "1204144736",
    "unstacking_objects": "1204145630",
    "microwaving_food": "1204150828",
}
# The qualitative model: one training and one test demonstration (relations) per intent.
QUALITATIVE_TRAIN = ["0510180218", "0510181236", "1204142055", "0510182019"]
QUALITATIVE_TEST = {
    "taking_food": "0510180342",
    "cleaning_objects": "0510181415",
    "making_cereal": "1204142500",
    "having_meal": "0510182137",
}


def qualitative_request() -> dict:
    """The qualitative model's training request: one demonstration per intent, with the
    default features (the observed events and the O-PrO classes among them)."""
    return {
        "id": "qual",
        "levels": ["qualitative"],
        "method": "likelihood",
        "demonstrations": [DEMOS[i] for i in QUALITATIVE_TRAIN],
        "description": "four intents, relations only",
    }


def server_at(store: Path, log: Path, *args: str, **kwargs) -> Server:
    """A server with this module's key and small limits (so the limit tests stay small)."""
    limits = {"AFFIRL_MAX_BODY": str(MAX_BODY), "AFFIRL_MAX_FRAMES": str(MAX_FRAMES)}
    return Server(store, log, *args, key=KEY, env=limits, **kwargs)


@pytest.fixture(scope="module")
def store(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("store")


@pytest.fixture(scope="module")
def server(store: Path, tmp_path_factory):
    """The main server; a holder so the restart test can replace it for later tests."""
    holder = {"server": server_at(store, tmp_path_factory.mktemp("logs") / "main.log")}
    holder["server"].wait_ready()
    yield holder
    holder["server"].stop()


@pytest.fixture(scope="module")
def qualitative_model(server) -> dict:
    """A model trained over HTTP at the qualitative level (SCAE + the MLN), once."""
    http = server["server"].http
    r = http.post("/models", json=qualitative_request(), headers=HEADERS)
    assert r.status_code == 202, r.text
    job = wait_job(http, r.json())
    assert job["state"] == "succeeded", job
    return job


def recognize(http: httpx.Client, demo_id: str, **options) -> dict:
    r = http.post("/recognize", json={"demonstration": DEMOS[demo_id], **options})
    assert r.status_code == 200, r.text
    return r.json()


# --------------------------------------------------------------------------------------------


def test_health_ready_docs_and_openapi(server) -> None:
    http = server["server"].http
    assert http.get("/health").json()["status"] == "ok"
    checks = http.get("/ready").json()["checks"]
    assert checks["advisor"]["ontology"]["reasoned"] and checks["advisor"]["mln"]["loaded"]
    assert checks["default_model"]["present"]
    assert "swagger" in http.get("/docs").text.lower()
    assert "/recognize" in http.get("/openapi.json").json()["paths"]


def test_recognize_every_intent_at_the_symbolic_level(server) -> None:
    http = server["server"].http
    correct = 0
    for intent, demo_id in SYMBOLIC.items():
        answer = recognize(http, demo_id, method="likelihood", explain=True)
        assert answer["level"] == "symbolic" and answer["labelled_intent"] == intent
        assert {s["source"] for s in answer["trajectory"]["steps"]} == {"label"}
        assert len(answer["ranking"]) == 9 and answer["reward_weights"]
        # unasked, the same answer without the demonstration's own fit
        plain = recognize(http, demo_id, method="likelihood")
        assert plain["reward_weights"] is None and plain["ranking"] == answer["ranking"]
        correct += answer["intent"] == intent
    # The default model was trained on these demonstrations: all but one come back right.
    assert correct >= len(SYMBOLIC) - 1
    ahp = recognize(http, SYMBOLIC["making_cereal"])  # the default model's method
    assert ahp["method"] == "ahp" and "consistency_ratios" in ahp["details"]


def test_curl_style_bare_demonstration(server) -> None:
    path = SAMPLE_DEMOS / f"{SYMBOLIC['making_cereal']}.json"
    r = httpx.post(
        server["server"].url + "/recognize?method=likelihood",
        content=path.read_bytes(),
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 200 and r.json()["intent"] == "making_cereal"


def test_a_segment_on_the_previous_end_is_recognised_over_http(server) -> None:
    """The CAD-120 labelling glitch (a segment starting on the frame the previous one ends
    on) is resolved, recognised with 200 and reported in the answer; a real overlap is not."""
    http = server["server"].http
    demo = copy.deepcopy(DEMOS[SYMBOLIC["making_cereal"]])
    end = demo["segments"][1]["end"]
    demo["segments"][2]["start"] = end
    r = http.post("/recognize", json={"demonstration": demo, "method": "likelihood"})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["level"] == "symbolic" and answer["intent"] == "making_cereal"
    (warning,) = answer["warnings"]
    assert warning.startswith(f"segments[2].start: {end} moved to {end + 1}: ")
    assert answer["trajectory"]["steps"][2]["start"] == end + 1
    demo["segments"][2]["start"] = end - 1
    r = http.post("/recognize", json={"demonstration": demo})
    assert r.status_code == 422, r.text
    assert [e["field"] for e in r.json()["errors"]] == ["body.demonstration.segments[2]"]


def test_train_a_qualitative_model_and_recognise_with_it(server, qualitative_model) -> None:
    http = server["server"].http
    assert qualitative_model["result"]["levels"] == ["qualitative"]
    assert any("qualitative" in p for p in qualitative_model["progress"])
    detail = http.get("/models/qual").json()
    assert detail["intents"] == sorted(QUALITATIVE_TEST)
    names = detail["levels"]["qualitative"]["feature_names"]
    # objects by their use: what O-PrO says a cup and a microwave offer
    cup = load_world().use_of(["containable", "drinkable", "movable", "placeable", "pourable"])
    microwave = load_world().use_of(["closeable", "containable", "openable", "scrubbable"])
    assert {f"{cup}:grasped", f"{microwave}:openable", "key:contact_made"} <= set(names)
    correct = 0
    for intent, demo_id in QUALITATIVE_TEST.items():
        answer = recognize(http, demo_id, model="qual", level="qualitative")
        assert answer["level"] == answer["model_level"] == "qualitative"
        steps = answer["trajectory"]["steps"]
        assert steps and {s["source"] for s in steps} == {"inference"}
        assert all(s["action_marginals"] and s["affordance_marginals"] for s in steps)
        correct += answer["intent"] == intent
    assert correct >= len(QUALITATIVE_TEST) - 1
    # Listing the objects the other way round changes nothing: the MLN's answers are the
    # same and the key object is learned, not read from the order (the cleaning video: a
    # training video lists the microwave before the cloth).
    demo = DEMOS[QUALITATIVE_TEST["cleaning_objects"]]
    answers = [
        http.post(
            "/recognize", json={"demonstration": d, "model": "qual", "level": "qualitative"}
        ).json()
        for d in (demo, {**demo, "objects": demo["objects"][::-1]})
    ]
    microwave = next(o["id"] for o in demo["objects"] if o["type"] == "microwave")
    assert answers[0]["key_object"] == answers[1]["key_object"] == microwave
    assert [r["intent"] for r in answers[1]["ranking"]] == [
        r["intent"] for r in answers[0]["ranking"]
    ]
    assert [r["score"] for r in answers[1]["ranking"]] == pytest.approx(
        [r["score"] for r in answers[0]["ranking"]]
    )
    # Nor does a remote standing by that no hand takes.
    others = ["head", "right_hand", "left_hand", *(o["id"] for o in demo["objects"])]
    watched = {
        **demo,
        "objects": [*demo["objects"], {"id": "o9", "type": "remote"}],
        "relations": [
            {"frame": r["frame"], "pairs": r["pairs"] | {f"{e}|o9": "near" for e in others}}
            for r in demo["relations"]
        ],
    }
    bystander = http.post(
        "/recognize", json={"demonstration": watched, "model": "qual", "level": "qualitative"}
    ).json()
    assert bystander["trajectory"]["untouched"] == ["o9"]
    assert bystander["trajectory"]["steps"] == answers[0]["trajectory"]["steps"]
    assert bystander["ranking"] == answers[0]["ranking"]
    # A relations-only demonstration goes to the qualitative level by itself.
    assert recognize(http, "0510182057", model="qual")["level"] == "qualitative"
    png = http.get("/models/qual/reward.png")
    assert png.status_code == 200 and png.content[:4] == b"\x89PNG"


def test_advice_endpoints(server, qualitative_model) -> None:
    http = server["server"].http
    demo = DEMOS["1204142055"]
    objects = {o["id"]: o["type"] for o in demo["objects"]}
    segment = demo["segments"][2]
    relations = [f for f in demo["relations"] if segment["start"] <= f["frame"] <= segment["end"]]
    action = http.post(
        "/advice/action",
        json={
            "objects": objects,
            "relations": relations,
            "previous_action": demo["segments"][1]["action"],
        },
    )
    assert action.status_code == 200, action.text
    advice = action.json()
    assert advice["action"] in advice["action_marginals"]
    assert set(advice["affordances"]) == set(objects)
    state = http.get("/advice/state").json()
    assert state["vocabulary"] == ["touch", "near", "medium", "far"] and "px" in state["units"]
    frames = [
        {
            "frame": i,
            "joints": {"right_hand": [400 - 12 * i, 200, 0], "head": [0, 0, 0]},
            "objects": {"o1": [50, 200, 0]},
        }
        for i in range(40)
    ]
    segmented = http.post(
        "/advice/state",
        json={"objects": {"o1": "cup"}, "frames": frames, "units": "px", "min_duration": 5},
    ).json()
    assert len(segmented["relations"]) == 40 and len(segmented["segments"]) >= 2
    reward = http.post(
        "/advice/reward", json={"demonstrations": [DEMOS[i] for i in ("1204142055", "1204142227")]}
    ).json()
    assert reward["demonstrations"] == 2 and max(reward["weights"].values()) == 1.0
    qualitative_reward = http.post(
        "/advice/reward", json={"demonstrations": [DEMOS["0510182019"]], "level": "qualitative"}
    )
    assert qualitative_reward.status_code == 200, qualitative_reward.text
    intent = http.get("/advice/intent", params={"model": "qual"}).json()
    level = intent["levels"]["qualitative"]
    assert level["intents"] == sorted(QUALITATIVE_TEST) and level["consistency_ratios"]
    assert len(level["pairwise"][level["criteria"][0]]) == len(QUALITATIVE_TEST)
    types = http.get("/ontology/objects").json()
    assert "microwave" in types["types"] and types["reasoned"]
    bowl = http.get("/ontology/objects/bowl").json()
    assert "Container" in bowl["inferred_classes"] and bowl["asserted_classes"]
    assert "containable" in bowl["affordances"] and "openable" not in bowl["affordances"]


def _nan_body() -> bytes:
    demo = copy.deepcopy(DEMOS[SYMBOLIC["making_cereal"]])
    demo["segments"] = None
    demo["relations"] = None
    demo["frames"] = [{"frame": 0, "joints": {"head": [0.0, 1.0, 2.0]}}]
    text = json.dumps({"demonstration": demo})
    return text.replace("[0.0, 1.0, 2.0]", "[NaN, 1.0, 2.0]").encode()


def _spoon() -> dict:
    demo = copy.deepcopy(DEMOS["0510182019"])
    demo["objects"][0]["type"] = "spoon"
    return {"demonstration": demo, "model": "qual"}


BAD = [
    # (name, method, path, request kwargs, status, text in the detail)
    (
        "schema fault",
        "post",
        "/recognize",
        {"json": {"demonstration": {**DEMOS["0510175411"], "objects": []}}},
        422,
        "body.demonstration.objects",
    ),
    (
        "NaN coordinate (JSON token NaN)",
        "post",
        "/recognize",
        {"content": _nan_body(), "headers": {"content-type": "application/json"}},
        422,
        "body.demonstration.frames[0].joints.head[0]: Input should be a finite number",
    ),
    (
        "unknown field",
        "post",
        "/recognize",
        {"json": {"demonstration": {**DEMOS["0510175411"], "colour": "red"}}},
        422,
        "body.demonstration.colour: Extra inputs are not permitted",
    ),
    (
        "unknown model",
        "post",
        "/recognize",
        {"json": {"demonstration": DEMOS["0510175411"], "model": "nope"}},
        404,
        "unknown model 'nope'; known: default, qual",
    ),
    (
        "unknown object type",
        "post",
        "/recognize",
        {"json": _spoon()},
        422,
        "unknown object type 'spoon' in world 'cad120' (known: book, bowl",
    ),
    (
        "body over the limit",
        "post",
        "/recognize",
        {"content": b" " * (MAX_BODY + 1), "headers": {"content-type": "application/json"}},
        413,
        f"the limit is {MAX_BODY} bytes",
    ),
    (
        "too many frames",
        "post",
        "/recognize",
        {
            "json": {
                "demonstration": {
                    **DEMOS["0510182019"],
                    "relations": [{"frame": i, "pairs": {}} for i in range(MAX_FRAMES + 1)],
                }
            }
        },
        413,
        f"has {MAX_FRAMES + 1} relations; the limit is {MAX_FRAMES}",
    ),
    (
        "deeply nested JSON",
        "post",
        "/recognize",
        {
            "content": b'{"demonstration": ' + b"[" * 50_000,
            "headers": {"content-type": "application/json"},
        },
        422,
        "nested too deeply",
    ),
    (
        "not JSON",
        "post",
        "/recognize",
        {"content": b"<xml/>", "headers": {"content-type": "application/xml"}},
        415,
        "JSON",
    ),
    ("write without a key", "post", "/models", {"json": {"id": "x"}}, 401, "X-API-Key"),
    (
        "delete the default model",
        "delete",
        "/models/default",
        {"headers": HEADERS},
        409,
        "cannot be deleted",
    ),
    ("unknown job", "get", "/jobs/" + "0" * 32, {}, 404, "unknown job"),
]


def test_advice_takes_a_demonstrations_objects_as_they_are(server) -> None:
    """A demonstration's objects list, sent verbatim as clients copy it, is read as the map."""
    http = server["server"].http
    demo = DEMOS["1204142055"]
    relations = demo["relations"][100:140]
    by_list, by_map = (
        http.post("/advice/action", json={"objects": objects, "relations": relations})
        for objects in (demo["objects"], {o["id"]: o["type"] for o in demo["objects"]})
    )
    assert by_list.status_code == 200, by_list.text
    assert stable(by_list.json()) == stable(by_map.json())
    assert list(by_list.json()["affordances"]) == [o["id"] for o in demo["objects"]]
    twice = [*demo["objects"], demo["objects"][0]]
    r = http.post("/advice/action", json={"objects": twice, "relations": relations})
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["field"] == f"body.objects[{len(twice) - 1}].id"


def test_advice_on_a_step_with_its_context_is_the_recognizers(server, qualitative_model) -> None:
    """Over HTTP, a step of /recognize's trajectory, sent to /advice/action (to ask why)
    with the frame before it and the previous step's action, gets the step's answer."""
    http = server["server"].http
    demo = DEMOS[QUALITATIVE_TEST["taking_food"]]
    trajectory = recognize(http, demo["id"], model="qual", level="qualitative")["trajectory"]
    steps, objects = trajectory["steps"], trajectory["objects"]
    k = len(steps) // 2
    assert k > 0 and set(objects) == {o["id"] for o in demo["objects"]}
    step = steps[k]
    relations = [f for f in demo["relations"] if step["start"] <= f["frame"] <= step["end"]]
    before = [f for f in demo["relations"] if f["frame"] < step["start"]][-1]
    r = http.post(
        "/advice/action",
        json={
            "objects": [{"id": o, "type": t} for o, t in objects.items()],
            "relations": relations,
            "previous_relations": before,
            "previous_action": steps[k - 1]["action"],
        },
    )
    assert r.status_code == 200, r.text
    advice = r.json()
    assert (advice["action"], advice["action_marginals"]) == (
        step["action"],
        step["action_marginals"],
    )
    assert advice["affordance_marginals"] == step["affordance_marginals"]
    assert advice["context"] == {
        "previous_frame": before["frame"],
        "previous_action": steps[k - 1]["action"],
    }


def test_bad_inputs_table(server, qualitative_model) -> None:
    http = server["server"].http
    before = http.get("/models").json()
    for name, method, path, kwargs, status, text in BAD:
        r = http.request(method.upper(), path, **kwargs)
        assert r.status_code == status, (name, r.text)
        assert r.headers["content-type"].startswith("application/problem+json"), name
        assert text in r.json()["detail"], (name, r.json())
    assert http.get("/models").json() == before  # failed requests changed nothing stored


def test_parallel_requests_match_sequential(server, qualitative_model) -> None:
    demo = DEMOS["1204142055"]
    objects = {o["id"]: o["type"] for o in demo["objects"]}
    calls = [
        ("/recognize", {"demonstration": DEMOS[SYMBOLIC[i]]})
        for i in ("taking_food", "stacking_objects", "microwaving_food")
    ]
    calls += [
        ("/recognize", {"demonstration": DEMOS[d], "model": "qual", "level": "qualitative"})
        for d in ("0510180342", "1204142500")
    ]
    calls += [
        ("/advice/action", {"objects": objects, "relations": demo["relations"][i : i + 40]})
        for i in (0, 100, 200)
    ]

    def call(item):
        path, body = item
        r = httpx.post(server["server"].url + path, json=body, timeout=180)
        assert r.status_code == 200, r.text
        return stable(r.json())

    sequential = [call(c) for c in calls]
    with ThreadPoolExecutor(max_workers=len(calls)) as pool:
        parallel = list(pool.map(call, calls * 2))
    assert parallel == sequential * 2


def test_restart_serves_what_was_stored(
    server, qualitative_model, store: Path, tmp_path: Path
) -> None:
    old = server["server"]
    models = old.http.get("/models").json()
    answers = [
        stable(recognize(old.http, "0510182137", model="qual")),
        stable(recognize(old.http, SYMBOLIC["taking_food"])),
    ]
    old.stop()
    new = server_at(store, tmp_path / "restarted.log")
    server["server"] = new
    ready = new.wait_ready()
    assert ready["checks"]["default_model"]["state"] == "ready"
    assert not ready["checks"]["default_model"].get("progress")  # loaded, not retrained
    assert new.http.get("/models").json() == models
    assert [
        stable(recognize(new.http, "0510182137", model="qual")),
        stable(recognize(new.http, SYMBOLIC["taking_food"])),
    ] == answers


def test_several_workers_share_the_store(
    server, qualitative_model, store: Path, tmp_path: Path
) -> None:
    """Two uvicorn workers: a model trained through one is served by both, and the job can
    be polled through either."""
    multi = server_at(store, tmp_path / "workers.log", "--workers", "2")
    try:
        multi.wait_ready()
        body = {
            "id": "by-workers",
            "levels": ["symbolic"],
            "method": "likelihood",
            "demonstrations": [DEMOS[SYMBOLIC[i]] for i in ("taking_food", "making_cereal")],
        }
        r = multi.http.post("/models", json=body, headers=HEADERS)
        assert r.status_code == 202, r.text
        # New connections are spread over the workers by the kernel.
        job = r.json()
        deadline = time.monotonic() + 60
        while job["state"] in ("queued", "running"):
            assert time.monotonic() < deadline, job
            time.sleep(0.2)
            job = httpx.get(f"{multi.url}/jobs/{job['id']}").json()
        assert job["state"] == "succeeded", job
        for _ in range(6):
            r = httpx.get(f"{multi.url}/models/by-workers")
            assert r.status_code == 200, r.text
        assert "by-workers" in [
            m["id"] for m in server["server"].http.get("/models").json()["models"]
        ]
        assert multi.http.delete("/models/by-workers", headers=HEADERS).status_code == 204
    finally:
        multi.stop()


def test_a_separate_advisor_service_gives_the_same_answers(
    server, qualitative_model, tmp_path: Path
) -> None:
    """A learner whose backend calls a second service's /advice endpoints (--advisor-url)
    trains the same model and recognises the same way as the in-process one."""
    advisor = server_at(tmp_path / "advisor-store", tmp_path / "advisor.log", levels="none")
    try:
        advisor.wait_ready()
        learner = server_at(
            tmp_path / "learner-store", tmp_path / "learner.log", "--advisor-url", advisor.url
        )
        try:
            ready = learner.wait_ready()
            assert ready["checks"]["advisor"]["kind"] == f"remote {advisor.url}"
            r = learner.http.post("/models", json=qualitative_request(), headers=HEADERS)
            assert r.status_code == 202, r.text
            assert wait_job(learner.http, r.json())["state"] == "succeeded"
            local = server["server"].http
            assert (
                learner.http.get("/models/qual").json()["levels"]
                == local.get("/models/qual").json()["levels"]
            )
            for demo_id in ("0510180342", "0510182137"):
                assert stable(recognize(learner.http, demo_id, model="qual")) == stable(
                    recognize(local, demo_id, model="qual")
                )
            assert stable(recognize(learner.http, SYMBOLIC["making_cereal"])) == stable(
                recognize(local, SYMBOLIC["making_cereal"])
            )
            spoon = learner.http.post("/recognize", json=_spoon())
            assert spoon.status_code == 422 and "bowl" in spoon.json()["detail"]
        finally:
            learner.stop()
    finally:
        advisor.stop()


def test_thin_evidence_is_not_decided(server, qualitative_model) -> None:
    http = server["server"].http
    demo = DEMOS[QUALITATIVE_TEST["having_meal"]]
    options = {"model": "qual", "level": "qualitative"}

    def answer(changed: dict) -> dict:
        r = http.post("/recognize", json={"demonstration": {**demo, **changed}, **options})
        assert r.status_code == 200, r.text
        return r.json()

    # no hand ever touches anything: every object is untouched, nothing is decided
    far = [
        {"frame": r["frame"], "pairs": dict.fromkeys(r["pairs"], "far")} for r in demo["relations"]
    ]
    untouched = answer({"relations": far})
    assert untouched["decided"] is False
    assert untouched["undecided"] == "no hand handles any object"
    assert untouched["trajectory"]["untouched"] == [o["id"] for o in demo["objects"]]
    # three frames: whatever the ranking, the answer says why it does not decide
    short = answer({"relations": demo["relations"][:3]})
    assert short["decided"] is False and short["undecided"]
    # the whole demonstration: a model of four demonstrations cannot hold eight out to
    # calibrate a confidence, so it decides nothing, and says so
    whole = answer({})
    assert whole["confidence"] is None and whole["decided"] is False
    assert "no calibrated confidence" in whole["undecided"]


def test_an_intent_the_model_does_not_have_is_none_of_these(server) -> None:
    """A model trained over HTTP on both people's labelled segments of every intent but
    arranging answers an arranging video "none of these", undecided, and still answers
    a video of an intent it has without that answer."""
    http = server["server"].http
    labelled = [
        {k: v for k, v in d.items() if k not in ("relations", "frames")}
        for d in DEMOS.values()
        if d.get("segments") and d.get("intent")
    ]
    request = {
        "id": "no-arranging",
        "levels": ["symbolic"],
        "demonstrations": [d for d in labelled if d["intent"] != "arranging_objects"],
    }
    r = http.post("/models", json=request, headers=HEADERS)
    assert r.status_code == 202, r.text
    assert wait_job(http, r.json())["state"] == "succeeded"
    for method in ("likelihood", "ahp"):
        options = {"model": "no-arranging", "level": "symbolic", "method": method}
        novel = recognize(http, SYMBOLIC["arranging_objects"], **options)
        assert novel["none_of_these"] is True and novel["decided"] is False
        assert novel["undecided"].startswith("none of these")
        known = recognize(http, SYMBOLIC["making_cereal"], **options)
        assert known["none_of_these"] is False and known["intent"] == "making_cereal"
        assert known["confidence"] is not None

"""Streams in process (FastAPI TestClient over the real backend): a stream fed chunk by
chunk (frames, or labelled segments at the symbolic level) ends with /recognize's answer;
refused chunks leave it as it was; limits, expiry and the WebSocket."""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import replace

import pytest
from answers import comparable
from api_support import KEY, problem, settings, wait_ready
from fastapi.testclient import TestClient

from service.advisor.in_process import InProcessAdvisor
from service.api.app import create_app
from service.data import SAMPLE_DEMOS
from service.data.loaders import load_cad120
from service.data.synth import generate
from service.demonstration import Demonstration
from service.recognizer import DECIDE_AT
from service.scae.engine import SCAE
from service.streaming import StreamFollower

pytestmark = pytest.mark.java  # HermiT reasons the ontology

DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
TRAIN = ["0510180218", "0510181236", "1204142055", "0510182019"]  # one per intent
TESTS = ["0510180342", "0510181415"]  # taking_food (microwave, bowl), cleaning (+ cloth)
MODEL = "qual"
SYMBOLIC = "default"  # the symbolic model of the bundled sample the service trains
MAX_SEGMENTS = 40  # AFFIRL_MAX_SEGMENTS here: under AFFIRL_MAX_STREAM_FRAMES, so it binds


@pytest.fixture(scope="module")
def client(tmp_path_factory) -> TestClient:
    app = create_app(
        settings(
            tmp_path_factory.mktemp("store"),
            max_frames=2000,
            max_stream_frames=700,
            max_segments=MAX_SEGMENTS,
        )
    )
    with TestClient(app) as c:
        wait_ready(c)
        train(c, MODEL, TRAIN)
        yield c


def train(client: TestClient, model: str, demo_ids: list[str]) -> None:
    """A qualitative model of ``demo_ids``, trained through POST /models."""
    body = {
        "id": model,
        "levels": ["qualitative"],
        "demonstrations": [DEMOS[i] for i in demo_ids],
    }
    r = client.post("/models", json=body, headers={"X-API-Key": KEY})
    assert r.status_code == 202, r.text
    job = r.json()
    while job["state"] in ("queued", "running"):
        time.sleep(0.2)
        job = client.get(f"/jobs/{job['id']}").json()
    assert job["state"] == "succeeded", job


def open_stream(client: TestClient, demo: dict, **options) -> dict:
    r = client.post("/streams", json={"objects": demo["objects"], "model": MODEL, **options})
    assert r.status_code == 201, r.text
    assert r.headers["location"] == f"/streams/{r.json()['id']}"
    return r.json()


def feed(
    client: TestClient, stream: dict, part: str, frames: list, chunk: int, end: bool = True
) -> list[dict]:
    """``frames`` in chunks; the last one ends the demonstration when ``end``."""
    answers = []
    for i in range(0, len(frames), chunk):
        body = {part: frames[i : i + chunk], "end": end and i + chunk >= len(frames)}
        r = client.post(f"/streams/{stream['id']}/frames", json=body)
        assert r.status_code == 200, r.text
        answers.append(r.json())
    return answers


@pytest.mark.parametrize("demo_id", TESTS)
@pytest.mark.parametrize("chunk", [30, 7])
def test_a_stream_ends_with_the_answer_of_recognize(client, demo_id, chunk) -> None:
    demo = DEMOS[demo_id]
    whole = client.post(
        "/recognize", json={"demonstration": demo, "model": MODEL, "level": "qualitative"}
    ).json()
    stream = open_stream(client, demo)
    assert stream["recognition"] is None and stream["frames_seen"] == 0
    answers = feed(client, stream, "relations", demo["relations"], chunk)
    last = answers[-1]
    assert last["frames_seen"] == len(demo["relations"])
    assert last["last_frame"] == demo["relations"][-1]["frame"]
    assert comparable(last["recognition"]) == comparable(whole)
    assert last["ended"] and not any(
        s["provisional"] for s in last["recognition"]["trajectory"]["steps"]
    )
    steps = answers[-2]["recognition"]["trajectory"]["steps"]  # before the end
    assert [s["provisional"] for s in steps] == [False] * (len(steps) - 1) + [True]
    # the rankings along the way are rankings of the frames so far
    seen = [a["recognition"]["trajectory"]["steps"][-1]["end"] for a in answers]
    assert seen == sorted(seen) and seen[-1] == demo["relations"][-1]["frame"]
    now = client.get(f"/streams/{stream['id']}").json()
    assert comparable(now.pop("recognition")) == comparable(last.pop("recognition"))
    assert now == last
    assert client.delete(f"/streams/{stream['id']}").status_code == 204


def test_a_metric_stream_ends_with_the_answer_of_recognize(client, tmp_path) -> None:
    """SYNTHETIC metric frames (no bundled video has skeletons): abstracted chunk by chunk,
    they end where the whole demonstration's abstraction does."""
    generate(tmp_path, subjects=("Synth1",), videos_per_intent=1, seed=3)
    demo = next(d for d in load_cad120(tmp_path).demonstrations if d.intent == "taking_food")
    body = json.loads(demo.without_labels().model_dump_json(by_alias=True, exclude_none=True))
    whole = client.post(
        "/recognize", json={"demonstration": body, "model": MODEL, "level": "metric"}
    )
    assert whole.status_code == 200, whole.text
    stream = open_stream(client, body, level="metric", units=body["units"])
    last = feed(client, stream, "frames", body["frames"], 30)[-1]
    assert last["recognition"]["level"] == "metric"
    assert comparable(last["recognition"]) == comparable(whole.json())


def test_refused_chunks_leave_the_stream_as_it_was(client) -> None:
    demo = DEMOS[TESTS[0]]
    relations = demo["relations"]
    stream = open_stream(client, demo)
    url = f"/streams/{stream['id']}/frames"
    first = feed(client, stream, "relations", relations[:60], 60, end=False)[-1]

    def unchanged() -> None:
        now = client.get(f"/streams/{stream['id']}").json()
        assert (now["frames_seen"], now["last_frame"]) == (60, relations[59]["frame"])
        assert comparable(now["recognition"]) == comparable(first["recognition"])

    repeated = problem(client.post(url, json={"relations": relations[30:60]}), 409)
    assert "does not follow the stream's last frame" in repeated["detail"]
    assert repeated["last_frame"] == relations[59]["frame"]
    unchanged()
    stranger = [dict(relations[60], pairs={**relations[60]["pairs"], "o9|o1": "far"})]
    body = problem(client.post(url, json={"relations": stranger}), 422)
    assert "o9" in body["detail"] and "relations[0]" in body["errors"][0]["field"]
    unchanged()
    backwards = [relations[61], relations[60]]
    assert "increase" in problem(client.post(url, json={"relations": backwards}), 422)["detail"]
    unchanged()
    wrong_part = problem(client.post(url, json={"frames": []}), 422)
    assert "takes relations" in wrong_part["detail"]
    assert "no frames" in problem(client.post(url, json={"relations": []}), 422)["detail"]
    problem(client.post(url, json={"relations": relations[60:] * 2, "end": True}), 413)
    too_many = problem(client.post(url, json={"relations": relations[60:] * 2}), 413)
    assert "AFFIRL_MAX_STREAM_FRAMES" in too_many["detail"]
    unchanged()
    assert problem(client.post(url, json={"relations": [], "x": 1}), 422)["errors"]
    # and the stream goes on from where it was
    rest = feed(client, stream, "relations", relations[60:], 200)[-1]
    assert rest["frames_seen"] == len(relations)


def test_opening_a_stream_checks_what_it_follows(client) -> None:
    objects = DEMOS[TESTS[0]]["objects"]
    assert (
        "unknown model"
        in problem(client.post("/streams", json={"objects": objects, "model": "nope"}), 404)[
            "detail"
        ]
    )
    body = problem(
        client.post("/streams", json={"objects": [{"id": "o1", "type": "Toaster"}]}), 404
    )
    assert "Toaster" in body["detail"] and body["known"]
    twice = [{"id": "o1", "type": "bowl"}, {"id": "o1", "type": "cup"}]
    assert "duplicate" in problem(client.post("/streams", json={"objects": twice}), 422)["detail"]
    body = problem(client.post("/streams", json={"objects": objects, "level": "labels"}), 422)
    assert body["errors"][0]["field"] == "body.level"
    # a model without the symbolic level has no recognizer for a symbolic stream
    body = problem(
        client.post("/streams", json={"objects": objects, "model": MODEL, "level": "symbolic"}),
        404,
    )
    assert "no recognizer for the symbolic level" in body["detail"]
    # the default model here has the symbolic level only: the level is not found, as any
    # name the model lacks
    body = problem(client.post("/streams", json={"objects": objects, "model": "default"}), 404)
    assert "no recognizer for the qualitative level" in body["detail"]
    assert body["known"] == ["symbolic"]


def test_unknown_closed_expired_and_too_many_streams(client, tmp_path) -> None:
    assert "unknown stream" in problem(client.get("/streams/0123456789abcdef"), 404)["detail"]
    assert problem(client.post("/streams/../frames", json={"relations": []}), 404)
    stream = open_stream(client, DEMOS[TESTS[0]])
    assert client.delete(f"/streams/{stream['id']}").status_code == 204
    problem(client.delete(f"/streams/{stream['id']}"), 404)
    problem(client.get(f"/streams/{stream['id']}"), 404)

    store = tmp_path / "store"  # the same models, none of the open streams
    shutil.copytree(
        client.app.state.settings.models, store, ignore=shutil.ignore_patterns("streams")
    )
    app = create_app(settings(store, stream_idle=0.5, max_streams=2))
    with TestClient(app) as other:
        wait_ready(other)
        objects = {"objects": DEMOS[TESTS[0]]["objects"], "model": MODEL}
        streams = [other.post("/streams", json=objects).json() for _ in range(2)]
        full = problem(other.post("/streams", json=objects), 429)
        assert "AFFIRL_MAX_STREAMS" in full["detail"] and full["limit"] == 2
        time.sleep(0.7)
        expired = problem(other.get(f"/streams/{streams[0]['id']}"), 410)
        assert "AFFIRL_STREAM_IDLE" in expired["detail"]
        # idle streams no longer count against the limit
        assert other.post("/streams", json=objects).status_code == 201


def test_the_websocket_answers_every_chunk(client) -> None:
    demo = DEMOS[TESTS[1]]
    relations = demo["relations"]
    stream = open_stream(client, demo)
    with client.websocket_connect(f"/streams/{stream['id']}/ws") as ws:
        answers = []
        for i in range(0, len(relations), 30):
            end = i + 30 >= len(relations)
            ws.send_text(json.dumps({"relations": relations[i : i + 30], "end": end}))
            answers.append(ws.receive_json())
        ws.send_text(json.dumps({"relations": relations[:30]}))
        refused = ws.receive_json()
        assert refused["status"] == 409 and "has ended" in refused["detail"]
        ws.send_text("{not json")
        assert ws.receive_json()["status"] == 422
        ws.send_text(json.dumps({"relations": [{"frame": 1}]}))
        assert ws.receive_json()["errors"][0]["field"].startswith("body.relations[0]")
    assert answers[-1]["frames_seen"] == len(relations)
    whole = client.post(
        "/recognize", json={"demonstration": demo, "model": MODEL, "level": "qualitative"}
    ).json()
    assert comparable(answers[-1]["recognition"]) == comparable(whole)
    with client.websocket_connect("/streams/0123456789abcdef/ws") as ws:
        assert ws.receive_json()["status"] == 404


def test_closed_states_keep_their_action_advice(ontology) -> None:
    """Each chunk asks the Advisor about the open end only: no query is asked twice."""
    advisor = InProcessAdvisor.load(ontology=ontology)
    asked: list[tuple] = []

    class Counting:
        def __getattr__(self, name):
            return getattr(advisor, name)

        def action_advice(self, objects, summary, previous_action=None):
            asked.append((summary.start, summary.end, summary.key(), previous_action))
            return advisor.action_advice(objects, summary, previous_action)

    demo = Demonstration.model_validate(DEMOS[TESTS[0]]).without_labels()
    scae = SCAE(Counting())
    follower = StreamFollower(demo.model_copy(update={"relations": None}), "qualitative", scae)
    relations = demo.relations or []
    chunks = range(0, len(relations), 30)
    for i in chunks:
        follower.extend(demo.model_copy(update={"relations": relations[i : i + 30]}))
    assert follower.trajectory == replace(
        SCAE(advisor).trajectory(demo, "qualitative"), complete=False
    )
    assert len(asked) == len(set(asked))
    steps = len(follower.trajectory.steps)
    assert len(asked) < len(chunks) * steps / 2  # re-asking every state would ask this many


def test_a_stream_ends_when_a_chunk_says_so(client) -> None:
    """Before its end a stream's end is where observing has got to (no choice of the
    demonstrator's); a chunk with end: true, frames or none, completes it, and then it
    equals /recognize and takes no more frames."""
    demo = DEMOS[TESTS[1]]
    relations = demo["relations"]
    whole = client.post(
        "/recognize", json={"demonstration": demo, "model": MODEL, "level": "qualitative"}
    ).json()
    stream = open_stream(client, demo)
    url = f"/streams/{stream['id']}/frames"
    assert (
        "no frames" in problem(client.post(url, json={"relations": [], "end": True}), 422)["detail"]
    )
    going = client.post(url, json={"relations": relations}).json()
    assert not going["ended"] and going["recognition"]["trajectory"]["steps"][-1]["provisional"]
    # the same states, but the end is not weighed as the demonstrator's stopping
    assert going["recognition"]["trajectory"] == {
        **whole["trajectory"],
        "demonstration_id": going["recognition"]["trajectory"]["demonstration_id"],
        "steps": going["recognition"]["trajectory"]["steps"],
    }
    assert going["recognition"]["details"] != whole["details"]
    ended = client.post(url, json={"relations": [], "end": True}).json()
    assert ended["ended"] and ended["frames_seen"] == len(relations)
    assert comparable(ended["recognition"]) == comparable(whole)
    after = problem(client.post(url, json={"relations": [dict(relations[-1], frame=10**6)]}), 409)
    assert "has ended" in after["detail"]
    assert client.get(f"/streams/{stream['id']}").json()["ended"]


def test_keyed_reads_key_the_streams_and_their_websocket(client, tmp_path) -> None:
    store = tmp_path / "store"
    shutil.copytree(
        client.app.state.settings.models, store, ignore=shutil.ignore_patterns("streams")
    )
    with TestClient(create_app(settings(store, read_key="reader"))) as keyed:
        wait_ready(keyed)
        opening = {"objects": DEMOS[TESTS[0]]["objects"], "model": MODEL}
        problem(keyed.post("/streams", json=opening), 401)
        stream = keyed.post("/streams", json=opening, headers={"X-API-Key": "reader"}).json()
        with keyed.websocket_connect(f"/streams/{stream['id']}/ws") as ws:
            assert ws.receive_json()["status"] == 401
        chunk = {"relations": DEMOS[TESTS[0]]["relations"][:30]}
        with keyed.websocket_connect(f"/streams/{stream['id']}/ws?key=reader") as ws:
            ws.send_text(json.dumps(chunk))
            assert ws.receive_json()["frames_seen"] == 30


# A model that can calibrate its confidence: two people, four demonstrations of each of
# three intents, none of them streamed below.
CALIBRATED = {
    "taking_food": ["0510180218", "0510180532", "0510144215", "0510144139"],
    "cleaning_objects": ["0510181236", "0510181310", "0510144350", "0510144450"],
    "making_cereal": ["1204142055", "1204142616", "1204173536", "1204173846"],
}


def test_a_streams_first_chunk_is_not_decided_and_every_answer_says_how_sure(client) -> None:
    train(client, "sure", [i for ids in CALIBRATED.values() for i in ids])
    demo = DEMOS["0510180342"]  # taking food, not trained on
    stream = open_stream(client, demo, model="sure")
    answers = feed(client, stream, "relations", demo["relations"], 30)
    first = answers[0]["recognition"]
    assert first is None or (first["decided"] is False and first["undecided"])
    ranked = [a["recognition"] for a in answers if a["recognition"]]
    assert ranked and all(r["confidence"] is not None for r in ranked)
    assert all(r["decided"] == (r["undecided"] is None) for r in ranked)
    whole = client.post(
        "/recognize", json={"demonstration": demo, "model": "sure", "level": "qualitative"}
    ).json()
    assert comparable(ranked[-1]) == comparable(whole)


# -- the symbolic level: chunks of labelled segments ------------------------------------------


def recognize_symbolic(client: TestClient, demo: dict) -> dict:
    r = client.post(
        "/recognize", json={"demonstration": demo, "model": SYMBOLIC, "level": "symbolic"}
    )
    assert r.status_code == 200, r.text
    return r.json()


@pytest.mark.parametrize("demo_id", TESTS)
@pytest.mark.parametrize("chunk", [1, 3])
def test_a_symbolic_stream_ends_with_the_answer_of_recognize(client, demo_id, chunk) -> None:
    """Segments as an action segmenter sends them: each answer is the ranking of the
    segments so far as a demonstration still going on (the partial calibration), the last
    (end: true) /recognize's of the whole demonstration."""
    demo = DEMOS[demo_id]
    segments = demo["segments"]
    stream = open_stream(client, demo, model=SYMBOLIC, level="symbolic")
    assert stream["level"] == "symbolic" and stream["max_frames"] == MAX_SEGMENTS
    answers = feed(client, stream, "segments", segments, chunk)
    last = answers[-1]
    assert last["ended"] and last["frames_seen"] == len(segments)
    assert last["last_frame"] == segments[-1]["end"]
    assert comparable(last["recognition"]) == comparable(recognize_symbolic(client, demo))
    # along the way: the ranking IntentModel.rank gives the segments so far, not ended
    model = client.app.state.backend.models.get(SYMBOLIC, "model")
    for answer in answers[:-1]:
        seen = answer["frames_seen"]
        assert not answer["ended"] and seen == len(answer["recognition"]["trajectory"]["steps"])
        prefix = model.world.admit(
            Demonstration.model_validate({**demo, "segments": segments[:seen]})
        )
        trajectory = replace(model.scae.trajectory(prefix, "symbolic"), complete=False)
        ranked = model.rank(trajectory, "symbolic", decide_at=DECIDE_AT)
        recognition = answer["recognition"]
        assert recognition["intent"] == ranked.intent
        assert recognition["confidence"] == ranked.confidence
        assert recognition["decided"] == ranked.decided
        assert [(r["intent"], r["score"]) for r in recognition["ranking"]] == list(
            map(tuple, ranked.ranking.ranked)
        )
        # a segment comes whole: no state of a symbolic stream is provisional
        assert not any(s["provisional"] for s in recognition["trajectory"]["steps"])


def test_the_ranking_of_a_symbolic_stream_is_redone_only_when_it_changes(client) -> None:
    """A GET, or a chunk refused, ranks nothing again; an end with no segments does (the
    end is then weighed as the demonstrator's stopping)."""
    demo = DEMOS[TESTS[0]]
    stream = open_stream(client, demo, model=SYMBOLIC, level="symbolic")
    url = f"/streams/{stream['id']}/frames"
    assert client.post(url, json={"segments": demo["segments"][:4]}).status_code == 200
    model = client.app.state.backend.models.get(SYMBOLIC, "model")
    recognizer = model.recognizers["symbolic"]
    ranked: list[bool] = []

    class Counting:
        def __getattr__(self, name):
            return getattr(recognizer, name)

        def rank(self, trajectory, *args, **kwargs):
            ranked.append(trajectory.complete)
            return recognizer.rank(trajectory, *args, **kwargs)

    model.recognizers["symbolic"] = Counting()
    try:
        client.get(f"/streams/{stream['id']}")
        problem(client.post(url, json={"segments": demo["segments"][:1]}), 409)
        assert ranked == []
        assert client.post(url, json={"segments": demo["segments"][4:5]}).status_code == 200
        assert ranked == [False]
        assert client.post(url, json={"end": True}).json()["ended"]
        assert ranked == [False, True]
    finally:
        model.recognizers["symbolic"] = recognizer


def test_refused_segment_chunks_leave_the_stream_as_it_was(client) -> None:
    demo = DEMOS[TESTS[1]]
    segments = demo["segments"]
    stream = open_stream(client, demo, model=SYMBOLIC, level="symbolic")
    url = f"/streams/{stream['id']}/frames"
    first = feed(client, stream, "segments", segments[:4], 4, end=False)[-1]
    last_end = segments[3]["end"]

    def unchanged() -> None:
        now = client.get(f"/streams/{stream['id']}").json()
        assert (now["frames_seen"], now["last_frame"]) == (4, last_end)
        assert comparable(now["recognition"]) == comparable(first["recognition"])

    # the stream's past: sent twice, or overlapping its last segment
    repeated = problem(client.post(url, json={"segments": segments[2:4]}), 409)
    assert repeated["field"] == "body.segments[0].start" and repeated["last_frame"] == last_end
    assert f"not after the end ({last_end}) of the stream's last segment" in repeated["detail"]
    overlap = dict(segments[4], start=last_end - 1)
    assert problem(client.post(url, json={"segments": [overlap]}), 409)["field"] == (
        "body.segments[0].start"
    )
    unchanged()
    # faults within the chunk, named where the chunk has them
    refused = {
        "out of order": ([segments[5], segments[4]], "body.segments[1]", "overlaps"),
        "unknown object": (
            [dict(segments[4], affordances={"o9": "reachable"})],
            "body.segments[0].affordances",
            "unknown object id",
        ),
        "unknown action": ([dict(segments[4], action="juggling")], "body.segments[0].action", ""),
        "end before start": (
            [dict(segments[4], end=segments[4]["start"] - 1)],
            "body.segments[0]",
            "before start",
        ),
    }
    for name, (chunk, field, reason) in refused.items():
        body = problem(client.post(url, json={"segments": chunk}), 422)
        error = body["errors"][0]
        assert error["field"].startswith(field) and reason in error["reason"], (name, body)
        unchanged()
    wrong_part = problem(client.post(url, json={"relations": DEMOS[TESTS[1]]["relations"]}), 422)
    assert "a symbolic stream takes segments, not relations" in wrong_part["detail"]
    assert wrong_part["errors"][0]["field"] == "body.relations"
    assert "no segments" in problem(client.post(url, json={"segments": []}), 422)["detail"]
    # more than a demonstration may have (AFFIRL_MAX_SEGMENTS), counting the stream's
    start = last_end + 1
    many = [
        {"start": start + 2 * i, "end": start + 2 * i + 1, "action": "reaching"}
        for i in range(MAX_SEGMENTS - 3)
    ]
    too_many = problem(client.post(url, json={"segments": many}), 413)
    assert "AFFIRL_MAX_SEGMENTS" in too_many["detail"] and too_many["limit"] == MAX_SEGMENTS
    assert "with the 4 the stream has" in too_many["detail"]
    unchanged()
    # and the stream goes on from where it was
    rest = feed(client, stream, "segments", segments[4:], 100)[-1]
    assert rest["frames_seen"] == len(segments)
    assert comparable(rest["recognition"]) == comparable(recognize_symbolic(client, demo))


def test_a_qualitative_stream_refuses_segments(client) -> None:
    demo = DEMOS[TESTS[0]]
    stream = open_stream(client, demo)
    body = problem(
        client.post(f"/streams/{stream['id']}/frames", json={"segments": demo["segments"]}), 422
    )
    assert "a qualitative stream takes relations, not segments" in body["detail"]
    assert body["errors"][0]["field"] == "body.segments"


def test_a_segment_on_the_last_ones_end_frame_is_repaired_as_recognize_repairs_it(
    client,
) -> None:
    """CAD-120's boundary glitch (a segment starting on the frame the one before ends on),
    across chunks and within one: taken, started a frame later and reported, numbered as in
    the whole demonstration, as /recognize reports it."""
    demo = DEMOS[TESTS[0]]
    glitched = [dict(s) for s in demo["segments"]]
    for i in (3, 6):
        glitched[i]["start"] = glitched[i - 1]["end"]
    demo = {**demo, "segments": glitched}
    whole = recognize_symbolic(client, demo)
    assert [w.split(":")[0] for w in whole["warnings"]] == [
        "segments[3].start",
        "segments[6].start",
    ]
    stream = open_stream(client, demo, model=SYMBOLIC, level="symbolic")
    answers = feed(client, stream, "segments", glitched, 3)  # segments[3] starts chunk 2
    assert [len(a["recognition"]["warnings"]) for a in answers] == [0, 1, 2]
    assert answers[1]["recognition"]["warnings"] == whole["warnings"][:1]
    assert comparable(answers[-1]["recognition"]) == comparable(whole)
    steps = answers[-1]["recognition"]["trajectory"]["steps"]
    assert steps[3]["start"] == glitched[2]["end"] + 1


def test_a_symbolic_stream_is_read_back_from_its_journal(client, tmp_path) -> None:
    """Another service on the same store (a restarted worker) has no follower of the stream:
    it reads the journal, repairs and all, answers as the first did and goes on."""
    demo = DEMOS[TESTS[1]]
    glitched = [dict(s) for s in demo["segments"]]
    glitched[3]["start"] = glitched[2]["end"]  # across the chunks the journal has
    stream = open_stream(client, demo, model=SYMBOLIC, level="symbolic")
    before = feed(client, stream, "segments", glitched[:6], 3, end=False)[-1]
    assert len(before["recognition"]["warnings"]) == 1
    journal = client.app.state.settings.models / "streams" / stream["id"] / "chunks.jsonl"
    assert b'"segments"' in journal.read_bytes()
    with TestClient(create_app(settings(client.app.state.settings.models))) as other:
        wait_ready(other)
        again = other.get(f"/streams/{stream['id']}").json()
        assert comparable(again.pop("recognition")) == comparable(before.pop("recognition"))
        assert again == {**before, "max_frames": again["max_frames"]}
        last = feed(other, again, "segments", glitched[6:], 100)[-1]
    whole = recognize_symbolic(client, {**demo, "segments": glitched})
    assert comparable(last["recognition"]) == comparable(whole)
    assert len(whole["warnings"]) == 1

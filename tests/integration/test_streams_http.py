"""Streams over real HTTP (a real `affirl serve` on loopback, real HermiT and pracmln): real
bundled demonstrations streamed in chunks (of frames, or of labelled segments at the symbolic
level) end with /recognize's answer, over POST, over the WebSocket, through `affirl replay`,
across two workers and read back from the journal by another server; every refused input is
a problem document that leaves the stream as it was."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest
from answers import comparable
from live import REPO, Server, wait_job
from websockets.sync.client import connect

from service.data import SAMPLE_DEMOS

KEY = "stream-key"
HEADERS = {"X-API-Key": KEY}
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
TRAIN = ["0510180218", "0510181236", "1204142055", "0510182019"]  # one per intent
TESTS = ["0510180342", "1204142500"]  # taking_food, making_cereal (three objects)
MODEL = "qual"
LIMITS = {
    "AFFIRL_MAX_STREAMS": "6",
    "AFFIRL_MAX_STREAM_FRAMES": "700",
    "AFFIRL_STREAM_IDLE": "4",
}


def server_at(store: Path, log: Path, *args: str) -> Server:
    return Server(store, log, *args, key=KEY, env=LIMITS)


@pytest.fixture(scope="module")
def store(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("store")


@pytest.fixture(scope="module")
def server(store: Path, tmp_path_factory):
    live = server_at(store, tmp_path_factory.mktemp("logs") / "streams.log")
    live.wait_ready()
    body = {"id": MODEL, "levels": ["qualitative"], "demonstrations": [DEMOS[i] for i in TRAIN]}
    r = live.http.post("/models", json=body, headers=HEADERS)
    assert r.status_code == 202, r.text
    assert wait_job(live.http, r.json())["state"] == "succeeded"
    yield live
    live.stop()


def whole(http: httpx.Client, demo: dict) -> dict:
    r = http.post(
        "/recognize", json={"demonstration": demo, "model": MODEL, "level": "qualitative"}
    )
    assert r.status_code == 200, r.text
    return r.json()


def open_stream(http: httpx.Client, demo: dict) -> str:
    r = http.post("/streams", json={"objects": demo["objects"], "model": MODEL})
    assert r.status_code == 201, r.text
    return r.json()["id"]


def problem(r: httpx.Response, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    return r.json()


@pytest.mark.parametrize("demo_id", TESTS)
def test_a_real_stream_ends_with_the_answer_of_recognize(server, demo_id) -> None:
    demo = DEMOS[demo_id]
    stream = open_stream(server.http, demo)
    relations = demo["relations"]
    for i in range(0, len(relations), 30):
        body = {"relations": relations[i : i + 30], "end": i + 30 >= len(relations)}
        r = server.http.post(f"/streams/{stream}/frames", json=body)
        assert r.status_code == 200, r.text
    last = r.json()
    assert last["frames_seen"] == len(relations)
    assert comparable(last["recognition"]) == comparable(whole(server.http, demo))
    assert server.http.delete(f"/streams/{stream}").status_code == 204


def test_every_refused_input_is_a_problem_and_changes_nothing(server) -> None:
    http = server.http
    demo = DEMOS[TESTS[0]]
    relations = demo["relations"]
    stream = open_stream(http, demo)
    url = f"/streams/{stream}/frames"
    assert http.post(url, json={"relations": relations[:60]}).status_code == 200
    before = http.get(f"/streams/{stream}").json()
    stranger = [dict(relations[60], pairs={**relations[60]["pairs"], "o7|o1": "near"})]
    refused = {
        "repeated": (http.post(url, json={"relations": relations[30:60]}), 409, "does not follow"),
        "out of order": (
            http.post(url, json={"relations": relations[10:20]}),
            409,
            f"frame {relations[10]['frame']} does not follow",
        ),
        "unknown entity": (http.post(url, json={"relations": stranger}), 422, "o7"),
        "past the limit": (
            http.post(url, json={"relations": relations[60:] * 2}),
            413,
            "AFFIRL_MAX_STREAM_FRAMES",
        ),
        "metric frames": (http.post(url, json={"frames": relations[60:61]}), 422, "frames"),
        "not JSON": (
            http.post(url, content=b"{", headers={"content-type": "application/json"}),
            422,
            "JSON",
        ),
    }
    for name, (response, status, text) in refused.items():
        body = problem(response, status)
        assert text in body["detail"], (name, body)
    after = http.get(f"/streams/{stream}").json()
    assert (after["frames_seen"], after["last_frame"]) == (60, relations[59]["frame"])
    assert comparable(after["recognition"]) == comparable(before["recognition"])
    assert "unknown stream" in problem(http.get("/streams/00000000deadbeef"), 404)["detail"]
    assert problem(http.post("/streams/nope/frames", json={"relations": relations}), 404)
    problem(http.post("/streams", json={"objects": demo["objects"], "model": "missing"}), 404)
    time.sleep(4.5)  # AFFIRL_STREAM_IDLE
    assert "expired" in problem(http.post(url, json={"relations": relations[60:90]}), 410)["detail"]


def test_too_many_streams(server) -> None:
    objects = {"objects": DEMOS[TESTS[0]]["objects"], "model": MODEL}
    opened = []
    while True:
        r = server.http.post("/streams", json=objects)
        if r.status_code != 201:
            break
        opened.append(r.json()["id"])
    assert "AFFIRL_MAX_STREAMS" in problem(r, 429)["detail"]
    assert 0 < len(opened) <= int(LIMITS["AFFIRL_MAX_STREAMS"])
    for stream in opened:
        assert server.http.delete(f"/streams/{stream}").status_code == 204
    assert server.http.post("/streams", json=objects).status_code == 201


def test_the_websocket_pushes_a_ranking_per_chunk(server) -> None:
    demo = DEMOS[TESTS[1]]
    stream = open_stream(server.http, demo)
    relations = demo["relations"]
    answers = []
    with connect(f"ws://127.0.0.1:{server.port}/streams/{stream}/ws") as ws:
        for i in range(0, len(relations), 30):
            ws.send(
                json.dumps({"relations": relations[i : i + 30], "end": i + 30 >= len(relations)})
            )
            answers.append(json.loads(ws.recv(timeout=60)))
        ws.send(json.dumps({"relations": relations[:1]}))
        assert json.loads(ws.recv(timeout=60))["status"] == 409
    assert [a["frames_seen"] for a in answers] == [
        min(i + 30, len(relations)) for i in range(0, len(relations), 30)
    ]
    assert comparable(answers[-1]["recognition"]) == comparable(whole(server.http, demo))
    with connect(f"ws://127.0.0.1:{server.port}/streams/00000000deadbeef/ws") as ws:
        assert json.loads(ws.recv(timeout=60))["status"] == 404


def test_affirl_replay_prints_the_ranking_as_it_changes(
    server, store: Path, tmp_path: Path
) -> None:
    demo = DEMOS[TESTS[1]]
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(demo))
    streams = store / "streams"
    before = set(streams.iterdir())
    run = subprocess.run(
        [sys.executable, "-m", "service.cli", "replay", str(path), "--server", server.url]
        + ["--model", MODEL, "--fps", "600", "--chunk", "45"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    lines = run.stdout.strip().splitlines()
    expected = whole(server.http, demo)
    final = lines[-1].split()
    assert final[0] == f"{len(demo['relations'])}/{len(demo['relations'])}"
    assert final[4:7] == ["final", expected["intent"], f"{expected['ranking'][0]['score']:.3f}"]
    # then how sure, as /recognize answers it
    sure = lines[-1].split(f"{expected['ranking'][0]['score']:.3f}", 1)[1].strip()
    assert sure.endswith(", decided") == expected["decided"]
    confidence = expected["confidence"]
    assert sure.startswith(
        "no calibrated confidence" if confidence is None else f"confidence {confidence:.2f}"
    )
    assert len(lines) >= 2  # the ranking as it changed, then the final one
    # the stream is closed at the end (and older ones may have expired meanwhile)
    assert set(streams.iterdir()) <= before
    bad = subprocess.run(
        [sys.executable, "-m", "service.cli", "replay", str(path), "--server", server.url]
        + ["--model", "missing"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 1 and "unknown model 'missing'" in bad.stderr


def test_two_workers_serve_one_stream(server, store: Path, tmp_path: Path) -> None:
    """Each chunk on a new connection, which the kernel gives either worker: the stream is
    the same on both."""
    multi = server_at(store, tmp_path / "workers.log", "--workers", "2")
    try:
        multi.wait_ready()
        demo = DEMOS[TESTS[0]]
        stream = open_stream(multi.http, demo)
        relations = demo["relations"]
        for i in range(0, len(relations), 40):
            chunk = {"relations": relations[i : i + 40], "end": i + 40 >= len(relations)}
            deadline = time.monotonic() + 120
            while True:  # a worker still loading its Advisor says so, and when to retry
                with httpx.Client(base_url=multi.url, timeout=120) as fresh:
                    r = fresh.post(f"/streams/{stream}/frames", json=chunk)
                if r.status_code != 503 or time.monotonic() > deadline:
                    break
                time.sleep(float(r.headers.get("retry-after", 1)))
            assert r.status_code == 200, r.text
        assert comparable(r.json()["recognition"]) == comparable(whole(multi.http, demo))
    finally:
        multi.stop()


# -- the symbolic level: an action segmenter's labelled segments ------------------------------


def whole_symbolic(http: httpx.Client, demo: dict) -> dict:
    """/recognize of the whole demonstration at the symbolic level, by the default model (the
    server's, trained on the bundled sample at the symbolic level)."""
    r = http.post("/recognize", json={"demonstration": demo, "level": "symbolic"})
    assert r.status_code == 200, r.text
    return r.json()


def open_symbolic(http: httpx.Client, demo: dict) -> str:
    r = http.post("/streams", json={"objects": demo["objects"], "level": "symbolic"})
    assert r.status_code == 201, r.text
    assert r.json()["level"] == "symbolic" and r.json()["model"] == "default"
    return r.json()["id"]


def segment_chunks(segments: list[dict], size: int) -> list[dict]:
    return [
        {"segments": segments[i : i + size], "end": i + size >= len(segments)}
        for i in range(0, len(segments), size)
    ]


@pytest.mark.parametrize("demo_id", TESTS)
def test_a_real_symbolic_stream_ends_with_the_answer_of_recognize(server, demo_id) -> None:
    demo = DEMOS[demo_id]
    stream = open_symbolic(server.http, demo)
    answers = []
    for chunk in segment_chunks(demo["segments"], 2):
        r = server.http.post(f"/streams/{stream}/frames", json=chunk)
        assert r.status_code == 200, r.text
        answers.append(r.json())
    assert [a["frames_seen"] for a in answers] == [
        min(i + 2, len(demo["segments"])) for i in range(0, len(demo["segments"]), 2)
    ]
    assert [a["last_frame"] for a in answers] == [
        demo["segments"][a["frames_seen"] - 1]["end"] for a in answers
    ]
    assert answers[-1]["ended"] and not any(a["ended"] for a in answers[:-1])
    assert comparable(answers[-1]["recognition"]) == comparable(whole_symbolic(server.http, demo))
    assert server.http.delete(f"/streams/{stream}").status_code == 204


def test_a_symbolic_stream_refuses_what_it_does_not_take(server) -> None:
    http = server.http
    demo = DEMOS[TESTS[1]]
    segments = demo["segments"]
    stream = open_symbolic(http, demo)
    url = f"/streams/{stream}/frames"
    assert http.post(url, json={"segments": segments[:4]}).status_code == 200
    before = http.get(f"/streams/{stream}").json()
    refused = {
        "relations": (http.post(url, json={"relations": demo["relations"][:5]}), 422),
        "repeated": (http.post(url, json={"segments": segments[2:4]}), 409),
        "unordered": (http.post(url, json={"segments": [segments[6], segments[5]]}), 422),
    }
    fields = {name: problem(r, status) for name, (r, status) in refused.items()}
    assert "a symbolic stream takes segments" in fields["relations"]["detail"]
    assert fields["repeated"]["field"] == "body.segments[0].start"
    assert fields["unordered"]["errors"][0]["field"].startswith("body.segments[1]")
    after = http.get(f"/streams/{stream}").json()
    assert comparable(after.pop("recognition")) == comparable(before.pop("recognition"))
    assert after == before
    # and a qualitative stream refuses segments, saying what it takes
    qualitative = open_stream(http, demo)
    body = problem(http.post(f"/streams/{qualitative}/frames", json={"segments": segments}), 422)
    assert "a qualitative stream takes relations, not segments" in body["detail"]


def test_the_websocket_pushes_a_ranking_per_segment_chunk(server) -> None:
    demo = DEMOS[TESTS[0]]
    stream = open_symbolic(server.http, demo)
    answers = []
    with connect(f"ws://127.0.0.1:{server.port}/streams/{stream}/ws") as ws:
        ws.send(json.dumps({"relations": demo["relations"][:5]}))
        refused = json.loads(ws.recv(timeout=60))
        assert refused["status"] == 422 and "takes segments" in refused["detail"]
        for chunk in segment_chunks(demo["segments"], 1):
            ws.send(json.dumps(chunk))
            answers.append(json.loads(ws.recv(timeout=60)))
        ws.send(json.dumps({"segments": demo["segments"][-1:]}))
        assert json.loads(ws.recv(timeout=60))["status"] == 409  # ended
    assert [a["frames_seen"] for a in answers] == list(range(1, len(demo["segments"]) + 1))
    assert comparable(answers[-1]["recognition"]) == comparable(whole_symbolic(server.http, demo))


def test_a_symbolic_stream_is_read_back_from_its_journal_by_another_server(
    server, store: Path, tmp_path: Path
) -> None:
    """Another server on the store (as after a restart) has no follower of the stream: it
    reads the journal's segments, and the first server reads what the other appended."""
    demo = DEMOS[TESTS[1]]
    chunks = segment_chunks(demo["segments"], 3)
    other = server_at(store, tmp_path / "other.log")
    try:
        # ready before the stream opens: the stream would expire while it starts
        other.wait_ready()
        stream = open_symbolic(server.http, demo)
        for chunk in chunks[:2]:
            assert server.http.post(f"/streams/{stream}/frames", json=chunk).status_code == 200
        before = seen_without_timing(server.http, stream)
        assert seen_without_timing(other.http, stream) == before
        for chunk in chunks[2:]:
            r = other.http.post(f"/streams/{stream}/frames", json=chunk)
            assert r.status_code == 200, r.text
    finally:
        other.stop()
    last = seen_without_timing(server.http, stream)
    assert last["ended"] and last["frames_seen"] == len(demo["segments"])
    assert last["recognition"] == comparable(whole_symbolic(server.http, demo))


def seen_without_timing(http: httpx.Client, stream: str) -> dict:
    r = http.get(f"/streams/{stream}")
    assert r.status_code == 200, r.text
    return {**r.json(), "recognition": comparable(r.json()["recognition"])}

"""Streams and limits under faults, against real ``affirl serve`` processes on
loopback: a failed journal write loses no frame, a torn or tampered journal is never read past,
a stream does not expire under its chunk, no stream folder reaches outside the store, two
jobs never create one model, a learner dies with its server, followers of closed streams are
forgotten by every worker, and an idle body or one client cannot take a worker's share.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import time
import zlib
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest
from live import LatencyProbe, PeakRSS, Server, recognize_from, wait_job
from websockets.sync.client import connect

from service.data import SAMPLE_DEMOS

KEY = "faults-key"
HEADERS = {"X-API-Key": KEY}
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
TRAIN = ["0510180218", "0510181236", "1204142055", "0510182019"]  # one per intent
DEMO = DEMOS["0510180342"]  # 481 relation frames
MODEL = "qual"


def serve(store: Path, log: Path, *args: str, **env: str) -> Server:
    server = Server(store, log, *args, key=KEY, env=env)
    server.wait_ready()
    return server


def with_model(server: Server) -> Server:
    if server.http.get(f"/models/{MODEL}").status_code != 200:
        body = {"id": MODEL, "levels": ["qualitative"], "demonstrations": [DEMOS[i] for i in TRAIN]}
        r = server.http.post("/models", json=body, headers=HEADERS)
        assert r.status_code == 202, r.text
        assert wait_job(server.http, r.json())["state"] == "succeeded"
    return server


def open_stream(http: httpx.Client, **headers: str) -> str:
    r = http.post("/streams", json={"objects": DEMO["objects"], "model": MODEL}, headers=headers)
    assert r.status_code == 201, r.text
    return r.json()["id"]


def chunk(start: int, stop: int) -> dict:
    """Relation frames ``start`` to ``stop`` (1-based, inclusive) of the demonstration."""
    return {"relations": DEMO["relations"][start - 1 : stop]}


def send(http: httpx.Client, stream: str, start: int, stop: int) -> httpx.Response:
    return http.post(f"/streams/{stream}/frames", json=chunk(start, stop))


def problem(r: httpx.Response, status: int, text: str = "") -> dict:
    assert r.status_code == status, r.text[:500]
    assert r.headers["content-type"].startswith("application/problem+json"), r.headers
    assert text in r.json()["detail"], r.json()["detail"]
    return r.json()


def answer(r: httpx.Response, frames_seen: int, last_frame: int) -> dict:
    assert r.status_code == 200, r.text[:500]
    body = r.json()
    assert (body["frames_seen"], body["last_frame"]) == (frames_seen, last_frame), body
    return body


def _ranking(body: dict) -> list:
    return body["recognition"]["ranking"]


# -- 1. a failed journal write ----------------------------------------------------------------


@contextlib.contextmanager
def small_disk(folder: Path, megabytes: int) -> Iterator[Path]:
    folder.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={megabytes}m", "tmpfs", str(folder)],
        capture_output=True,
    )
    if mounted.returncode != 0:
        pytest.skip(f"needs a tmpfs (root): {mounted.stderr.decode().strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], check=False)


def fill(folder: Path, leave: int) -> Path:
    """Fill the disk of ``folder`` up to ``leave`` bytes free."""
    filler = folder / "filler"
    with open(filler, "wb", buffering=0) as out, contextlib.suppress(OSError):
        while True:
            out.write(b"\0" * 65536)
    with open(filler, "r+b") as out:
        out.truncate(max(0, filler.stat().st_size - leave))
    return filler


def test_a_failed_journal_write_loses_no_frame(tmp_path: Path) -> None:
    """On a full disk a chunk is refused with 507 and leaves the stream as it was; sent
    again once there is room, it is taken, and after a restart the stream has every frame."""
    with small_disk(tmp_path / "disk", 16) as disk:
        store = disk / "store"
        server = with_model(serve(store, tmp_path / "serve.log"))
        try:
            stream = open_stream(server.http)
            answer(send(server.http, stream, 1, 30), 30, 30)
            answer(send(server.http, stream, 31, 60), 60, 60)
            journal = store / "streams" / stream / "chunks.jsonl"
            before = journal.read_bytes()
            filler = fill(disk, 4096)
            problem(send(server.http, stream, 61, 120), 507, "disk is full")
            assert journal.read_bytes() == before
            answer(server.http.get(f"/streams/{stream}"), 60, 60)
            filler.unlink()
            answer(send(server.http, stream, 61, 120), 120, 120)  # the retry is taken
            live = answer(send(server.http, stream, 121, 150), 150, 150)
        finally:
            server.stop()
        restarted = serve(store, tmp_path / "restarted.log")
        try:
            again = answer(restarted.http.get(f"/streams/{stream}"), 150, 150)
            assert _ranking(again) == _ranking(live)
        finally:
            restarted.stop()


# -- 2. a torn or tampered journal ------------------------------------------------------------


def _line(payload: dict) -> bytes:
    data = json.dumps(payload, separators=(",", ":")).encode()
    return b"%d %08x %s\n" % (len(data), zlib.crc32(data), data)


def test_a_torn_or_tampered_journal_is_never_read_past(tmp_path: Path) -> None:
    """A journal whose last write a crash cut short is cut back to its last whole chunk (and
    logged); one truncated under the server, with a line that does not verify, or with a
    chunk going back in frames is a 409 for that stream alone, after a restart too."""
    store = tmp_path / "store"
    server = with_model(serve(store, tmp_path / "serve.log"))
    streams = {name: open_stream(server.http) for name in ("torn", "flipped", "back", "cut")}
    for stream in streams.values():
        answer(send(server.http, stream, 1, 30), 30, 30)
        answer(send(server.http, stream, 31, 60), 60, 60)
    journal = {name: store / "streams" / s / "chunks.jsonl" for name, s in streams.items()}

    # truncated under a running server, then a chunk: refused, not appended after the cut
    with open(journal["cut"], "r+b") as handle:
        handle.truncate(journal["cut"].stat().st_size - 500)
    cut = journal["cut"].read_bytes()
    problem(send(server.http, streams["cut"], 61, 90), 409, "cannot be trusted")
    assert journal["cut"].read_bytes() == cut
    server.stop()

    whole = journal["torn"].read_bytes()
    with open(journal["torn"], "ab") as handle:  # a write that a crash cut short
        handle.write(_line(chunk(61, 90))[:-200])
    flipped = bytearray(journal["flipped"].read_bytes())
    flipped[40] ^= 0x01  # a bit in the first chunk's payload
    journal["flipped"].write_bytes(bytes(flipped))
    with open(journal["back"], "ab") as handle:  # verifies, but goes back to frame 1
        handle.write(_line(chunk(1, 30)))

    restarted = serve(store, tmp_path / "restarted.log")
    try:
        http = restarted.http
        answer(http.get(f"/streams/{streams['torn']}"), 60, 60)
        assert journal["torn"].read_bytes() == whole
        assert "cut off the last" in restarted.tail()
        answer(send(http, streams["torn"], 61, 90), 90, 90)
        for name, text in (
            ("flipped", "does not verify"),
            ("back", "does not follow"),
            ("cut", "shorter than"),
        ):
            for r in (http.get(f"/streams/{streams[name]}"), send(http, streams[name], 61, 90)):
                body = problem(r, 409, text)
                assert body["stream"] == streams[name], body
            assert http.delete(f"/streams/{streams[name]}").status_code == 204
        answer(send(http, streams["torn"], 91, 120), 120, 120)  # the others unharmed
    finally:
        restarted.stop()


# -- 3. expiry under a chunk ------------------------------------------------------------------


def test_a_stream_does_not_expire_under_its_chunk(tmp_path: Path) -> None:
    """A large chunk that arrives just before its stream would expire is taken (or refused
    410, when it came too late) while other clients open streams, which sweeps expired ones:
    never a 500."""
    server = with_model(serve(tmp_path / "store", tmp_path / "serve.log", AFFIRL_STREAM_IDLE="1"))
    relations = [dict(f, frame=i) for i, f in enumerate((DEMO["relations"] * 25)[:10_000], 1)]
    big = json.dumps({"relations": relations}).encode()
    statuses = []
    try:
        for delay in (0.45, 0.55, 0.65, 0.75, 0.85):
            stream = open_stream(server.http)
            opened = time.monotonic()
            time.sleep(delay)
            with ThreadPoolExecutor(1) as pool:
                taken = pool.submit(
                    httpx.post,
                    f"{server.url}/streams/{stream}/frames",
                    content=big,
                    headers={"content-type": "application/json"},
                    timeout=60,
                )
                with httpx.Client(base_url=server.url, timeout=60) as other:
                    while not taken.done() and time.monotonic() - opened < 4:
                        r = other.post(
                            "/streams", json={"objects": DEMO["objects"], "model": MODEL}
                        )
                        assert r.status_code == 201, r.text
                        time.sleep(0.03)
                r = taken.result()
            statuses.append(r.status_code)
            assert r.status_code in (200, 404, 410), r.text[:500]
    finally:
        server.stop()
    assert 200 in statuses, statuses
    assert "FileNotFoundError" not in server.tail()


# -- 8. a stream folder that is a symbolic link ---------------------------------------------


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_a_stream_folder_that_is_a_link_touches_nothing_outside_the_store(
    tmp_path: Path,
) -> None:
    store = tmp_path / "store"
    server = with_model(serve(store, tmp_path / "serve.log"))
    try:
        http = server.http
        real = open_stream(http)
        answer(send(http, real, 1, 30), 30, 30)
        outside = tmp_path / "outside"
        shutil.copytree(store / "streams" / real, outside, ignore=shutil.ignore_patterns(".lock"))
        (outside / "chunks.jsonl").write_bytes(b"")
        linked = "0123456789abcdef"
        (store / "streams" / linked).symlink_to(outside)
        # and a real folder whose journal is a link to a file outside
        answer(send(http, real, 31, 60), 60, 60)
        elsewhere = tmp_path / "elsewhere.jsonl"
        shutil.copy(store / "streams" / real / "chunks.jsonl", elsewhere)
        (store / "streams" / real / "chunks.jsonl").unlink()
        (store / "streams" / real / "chunks.jsonl").symlink_to(elsewhere)
        before, journal = _tree(outside), elsewhere.read_bytes()

        for stream in (linked, real):
            problem(http.get(f"/streams/{stream}"), 404, "symbolic link")
            problem(send(http, stream, 61, 90), 404, "symbolic link")
        assert http.delete(f"/streams/{linked}").status_code == 204
        assert not (store / "streams" / linked).exists()
        r = http.post("/streams", json={"objects": DEMO["objects"], "model": MODEL})
        assert r.status_code == 201  # the sweep of expired streams passes the links by
        assert _tree(outside) == before and elsewhere.read_bytes() == journal
        assert not (outside / ".lock").exists()
    finally:
        server.stop()


# -- 7. two jobs for one new model --------------------------------------------------------


def test_concurrent_requests_for_one_new_model_queue_one_job(tmp_path: Path) -> None:
    """Four concurrent POST /models with one new id and replace false, over two workers:
    exactly one is accepted, the others are 409, and the model stored is that job's."""
    server = serve(tmp_path / "store", tmp_path / "serve.log", "--workers", "2")
    body = {"levels": ["symbolic"], "demonstrations": [DEMOS[i] for i in TRAIN[:2]]}

    def post(model_id: str) -> httpx.Response:
        # a connection each, so that both workers take some
        return httpx.post(
            f"{server.url}/models", json={"id": model_id, **body}, headers=HEADERS, timeout=60
        )

    try:
        with ThreadPoolExecutor(4) as pool:
            for trial in range(8):
                answers = list(pool.map(post, [f"new{trial}"] * 4))
                accepted = [r for r in answers if r.status_code == 202]
                assert len(accepted) == 1, [(r.status_code, r.text[:200]) for r in answers]
                for r in answers:
                    if r.status_code != 202:
                        problem(r, 409, f"model 'new{trial}'")
                job = wait_job(server.http, accepted[0].json())
                assert job["state"] == "succeeded", job
        ids = [m["id"] for m in server.http.get("/models").json()["models"]]
        assert sorted(ids) == ["default"] + [f"new{t}" for t in range(8)]
    finally:
        server.stop()


# -- 6. an orphaned learner -------------------------------------------------------------------


def _learners(pid: int) -> list[int]:
    """The processes ``pid`` spawned to learn MLNs (multiprocessing's spawned workers)."""
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        for child in map(int, (task / "children").read_text().split()):
            with contextlib.suppress(FileNotFoundError):
                if b"spawn_main" in Path(f"/proc/{child}/cmdline").read_bytes():
                    found.append(child)
    return found


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


def test_a_learner_dies_with_its_server_and_its_folder_is_swept(tmp_path: Path) -> None:
    """SIGKILL to the server during a learn_mln job ends the learning process it spawned, and
    the next start removes the learner's work folder."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {"TMPDIR": str(tmp)}
    server = serve(tmp_path / "store", tmp_path / "serve.log", **env)
    body = {
        "id": "learned",
        "levels": ["qualitative"],
        "learn_mln": True,
        "demonstrations": [DEMOS[i] for i in TRAIN],
    }
    learners: list[int] = []
    try:
        r = server.http.post("/models", json=body, headers=HEADERS)
        assert r.status_code == 202, r.text
        deadline = time.monotonic() + 60
        while not learners:
            assert time.monotonic() < deadline, server.tail()
            time.sleep(0.1)
            learners = _learners(server.proc.pid)
        assert list(tmp.glob("affirl-mln-*")), list(tmp.iterdir())
        os.kill(server.proc.pid, signal.SIGKILL)  # the server alone, as kill -9 would
        server.proc.wait(15)
        deadline = time.monotonic() + 10
        while any(map(_alive, learners)) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(map(_alive, learners)), learners
    finally:
        server.stop()
        for pid in learners:  # at the code before the fix, they stayed
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
    assert list(tmp.glob("affirl-mln-*"))
    restarted = serve(tmp_path / "store", tmp_path / "restarted.log", **env)
    try:
        assert not list(tmp.glob("affirl-mln-*"))
        assert "left by a learning run whose server was killed" in restarted.tail()
    finally:
        restarted.stop()


# -- 4. followers of streams closed by another worker ----------------------------------------


def test_every_worker_forgets_the_streams_closed_or_expired_in_another(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two workers' journals over one store: a stream both follow, closed by one, and one
    that expired and was swept by it, are forgotten by the other at its next request."""
    from service.store import streams as journal_module

    monkeypatch.setattr(journal_module, "PRUNE_EVERY", 0.0, raising=False)
    root = tmp_path / "streams"
    first, second = (journal_module.StreamJournal(root, max_streams=8, idle=0.5) for _ in range(2))
    closed, expiring, kept = (first.open({"name": name}) for name in ("closed", "expiring", "kept"))
    for worker in (first, second):
        for stream in (closed, expiring, kept):
            with worker.stream(stream) as entry:
                entry.state = bytearray(1 << 20)  # a follower's memory
    assert second.followed == {closed, expiring, kept}
    first.close(closed)
    time.sleep(0.6)
    os.utime(root / kept / "chunks.jsonl")  # a chunk came: it stays open
    first.open({"name": "next"})  # sweeps the expired one
    assert not (root / expiring).exists()
    with second.stream(kept):
        pass
    assert second.followed == {kept}


# -- 9. an idle body, and one client opening every stream -------------------------------------


def test_a_body_that_never_comes_holds_nothing(tmp_path: Path) -> None:
    """A connection that declares a body of almost 10 MB and sends nothing neither makes the
    worker refuse the other requests (it holds no bytes) nor stays longer than
    AFFIRL_BODY_STALL_TIMEOUT; and one client may open AFFIRL_MAX_STREAMS_PER_CLIENT streams,
    a client being its API key, or its address without a valid one."""
    server = with_model(
        serve(
            tmp_path / "store",
            tmp_path / "serve.log",
            AFFIRL_BODY_STALL_TIMEOUT="2",
            AFFIRL_MAX_STREAMS_PER_CLIENT="3",
        )
    )
    try:
        idle = socket.create_connection(("127.0.0.1", server.port))
        idle.sendall(
            b"POST /recognize HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Content-Length: 10485000\r\n\r\n"
        )
        began = time.monotonic()
        time.sleep(0.3)
        body = {"demonstration": DEMOS["1204142227"]}
        statuses = [server.http.post("/recognize", json=body).status_code for _ in range(5)]
        assert statuses == [200] * 5, statuses
        idle.settimeout(10)
        received = b""
        while part := idle.recv(65536):  # until the server closes the connection
            received += part
        assert received.startswith(b"HTTP/1.1 408"), received[:300]
        assert b"no byte of it came for 2 s" in received, received
        assert time.monotonic() - began < 5
        idle.close()

        anonymous = [open_stream(server.http) for _ in range(3)]
        problem(
            server.http.post("/streams", json={"objects": DEMO["objects"], "model": MODEL}),
            429,
            "AFFIRL_MAX_STREAMS_PER_CLIENT=3",
        )
        # a key the server does not know is no other client
        r = server.http.post(
            "/streams",
            json={"objects": DEMO["objects"], "model": MODEL},
            headers={"X-API-Key": "made-up"},
        )
        problem(r, 429, "AFFIRL_MAX_STREAMS_PER_CLIENT=3")
        keyed = [open_stream(server.http, **HEADERS) for _ in range(3)]
        problem(
            server.http.post(
                "/streams", json={"objects": DEMO["objects"], "model": MODEL}, headers=HEADERS
            ),
            429,
            "this client",
        )
        assert server.http.delete(f"/streams/{anonymous[0]}").status_code == 204
        open_stream(server.http)  # room again
        assert len(set(anonymous + keyed)) == 6
    finally:
        server.stop()


# -- 5. what a request costs, over HTTP and the WebSocket -----------------------------------

WORKER_MEMORY = 600e6  # bytes a worker may take (the benchmark's target)
JSON = {"content-type": "application/json"}


def _segmented(segments: int) -> bytes:
    """A symbolic demonstration of ``segments`` labelled segments (80 bytes each, 55 KB of
    a recognition's memory)."""
    labels = DEMO["segments"]
    demo = {k: v for k, v in DEMO.items() if k not in ("relations", "segments")}
    demo["segments"] = [
        {**labels[i % len(labels)], "start": 10 * i + 1, "end": 10 * i + 10}
        for i in range(segments)
    ]
    return json.dumps({"demonstration": demo}).encode()


def _relations_message(size: int) -> str:
    """A stream chunk of about ``size`` bytes (more frames than a stream takes)."""
    frames = size // len(json.dumps(DEMO["relations"][0]))
    relations = [dict(DEMO["relations"][i % 481], frame=i + 1) for i in range(frames)]
    return json.dumps({"relations": relations})


def test_what_requests_cost_is_bounded_over_http_and_the_websocket(tmp_path: Path) -> None:
    """A demonstration with more labelled segments than AFFIRL_MAX_SEGMENTS is a 413; six
    clients posting 2,000-segment ones (160 KB bodies, 110 MB each to recognise) and four
    WebSockets sending 9 MB messages keep the worker under 600 MB, the WebSocket's messages
    are parsed off the event loop (/health answers meanwhile), and a binary message is read
    as a text one."""
    server = with_model(serve(tmp_path / "store", tmp_path / "serve.log"))

    def socket_client(stream: str) -> list[dict]:
        with connect(f"ws://127.0.0.1:{server.port}/streams/{stream}/ws", max_size=None) as ws:
            answers = []
            for _ in range(2):
                ws.send(message)
                answers.append(json.loads(ws.recv(timeout=120)))
            return answers

    try:
        problem(
            server.http.post("/recognize", content=_segmented(10_000), headers=JSON),
            413,
            "the limit is 2000 (AFFIRL_MAX_SEGMENTS)",
        )
        with PeakRSS(server) as rss:
            answers = recognize_from(server.url, _segmented(2000), clients=6, seconds=5)
        statuses = [r.status_code for r in answers]
        http_peak = rss.peak

        message = _relations_message(9 * 1024 * 1024)
        streams = [open_stream(server.http) for _ in range(4)]
        with PeakRSS(server) as rss, LatencyProbe(server) as probe, ThreadPoolExecutor(4) as pool:
            answers = [a for got in pool.map(socket_client, streams) for a in got]
        ws_peak = rss.peak
        latencies = sorted(probe.latencies["/health"])
        p90 = latencies[int(0.9 * len(latencies))]
        print(
            f"peak RSS {http_peak / 1e6:.0f} MB (HTTP), {ws_peak / 1e6:.0f} MB (WebSocket); "
            f"/health p90 {p90:.1f} ms, max {latencies[-1]:.1f} ms; "
            f"{statuses.count(200)} answered, {statuses.count(503)} told to retry"
        )
        assert http_peak < WORKER_MEMORY and ws_peak < WORKER_MEMORY, (http_peak, ws_peak)
        assert p90 < 150 and latencies[-1] < 1000, latencies[-20:]
        assert 200 in statuses and 503 in statuses, statuses
        assert {a["status"] for a in answers} == {413, 503}, answers

        # the small things: a binary message, and a message that is no JSON
        with connect(f"ws://127.0.0.1:{server.port}/streams/{streams[0]}/ws") as ws:
            ws.send(json.dumps(chunk(1, 30)).encode())
            assert json.loads(ws.recv(timeout=60))["frames_seen"] == 30
            ws.send("not json")
            bad = json.loads(ws.recv(timeout=60))
            assert bad["status"] == 422 and bad["type"].endswith("/validation"), bad
        relations = chunk(31, 31)["relations"]
        r = server.http.post(
            f"/streams/{streams[0]}/frames", json={"relations": [{**relations[0], "frame": True}]}
        )
        problem(r, 422, "not a boolean")
        assert "Content-Security-Policy" in server.http.get("/docs").headers
    finally:
        server.stop()

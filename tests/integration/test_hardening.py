"""Hardening against the live service: limits in bounded memory, load while a model
trains, SIGKILL while a model is being stored, corrupted model files; and what the store and
the server promise under faults: no undone delete, killed jobs reported when the
server was PID 1, nothing touched outside the store, bounded memory under concurrency, slow
clients cut off, form bodies refused.

Every server here runs with the service's default limits (10 MB bodies, 20,000 frames), a
symbolic-only default model and its own model store.
"""

from __future__ import annotations

import hashlib
import json
import socket
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest
from live import LatencyProbe, PeakRSS, Server, recognize_from, stable, wait_job

from service.data import SAMPLE_DEMOS

KEY = "hardening-key"
HEADERS = {"X-API-Key": KEY}
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
MB = 1024 * 1024
DEFAULT_MAX_BODY = 10 * MB
DEFAULT_MAX_FRAMES = 20_000


def train(
    http: httpx.Client, model_id: str, demo_ids: list[str], levels: list[str], replace: bool = False
) -> dict:
    body = {
        "id": model_id,
        "levels": levels,
        "method": "likelihood",
        "replace": replace,
        "demonstrations": [DEMOS[i] for i in demo_ids],
    }
    r = http.post("/models", json=body, headers=HEADERS)
    assert r.status_code == 202, r.text
    return r.json()


def trained(http: httpx.Client, model_id: str, demo_ids: list[str], replace: bool = False) -> None:
    job = wait_job(http, train(http, model_id, demo_ids, ["symbolic"], replace))
    assert job["state"] == "succeeded", job


def recognize(http: httpx.Client, demo_id: str, **options) -> httpx.Response:
    return http.post("/recognize", json={"demonstration": DEMOS[demo_id], **options})


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hardening")
    server = Server(tmp / "store", tmp / "serve.log", key=KEY)
    server.wait_ready()
    yield server
    server.stop()


# -- limits -----------------------------------------------------------------------------------


def _relations_only(frames: int) -> bytes:
    demo = {
        "id": "long",
        "objects": [{"id": "o1", "type": "cup"}],
        "relations": [{"frame": i, "pairs": {}} for i in range(1, frames + 1)],
    }
    return json.dumps({"demonstration": demo}, separators=(",", ":")).encode()


def _nan_coordinates() -> bytes:
    frames = [{"frame": 0, "joints": {"head": [0.0, 1.0, 2.0]}, "objects": {"o1": [1, 2, 3]}}]
    text = json.dumps(
        {"demonstration": {"id": "nan", "objects": [{"id": "o1", "type": "cup"}], "frames": frames}}
    )
    return text.replace("[0.0, 1.0, 2.0]", "[NaN, 1.0, 2.0]").encode()


def _chunks(data: bytes, size: int = 1 << 16):
    for start in range(0, len(data), size):
        yield data[start : start + size]


FIFTY_MB = b'{"demonstration": "' + b"x" * (50 * MB) + b'"}'
LIMITS = [
    # (name, body, status, text in the detail)
    ("a 50 MB body", FIFTY_MB, 413, f"is {len(FIFTY_MB)} bytes; the limit is {DEFAULT_MAX_BODY}"),
    (
        "a 50 MB body streamed without Content-Length",
        _chunks(FIFTY_MB),
        413,
        "ran over; the limit is",
    ),
    (
        "a demonstration with a million frames",
        _relations_only(1_000_000),
        413,
        f"the limit is {DEFAULT_MAX_BODY} bytes",
    ),
    (
        "more frames than the limit, in a body under it",
        _relations_only(DEFAULT_MAX_FRAMES + 1),
        413,
        f"has {DEFAULT_MAX_FRAMES + 1} relations; the limit is {DEFAULT_MAX_FRAMES}",
    ),
    (
        "deeply nested JSON",
        b'{"demonstration": ' + b"[" * 100_000 + b"]" * 100_000 + b"}",
        422,
        "nested too deeply",
    ),
    (
        "an unknown field",
        json.dumps({"demonstration": {**DEMOS["0510175411"], "colour": 1}}),
        422,
        "body.demonstration.colour: Extra inputs are not permitted",
    ),
    (
        "a wrong type",
        json.dumps({"demonstration": {**DEMOS["0510175411"], "objects": "cup"}}),
        422,
        "body.demonstration.objects",
    ),
    (
        "NaN in coordinates",
        _nan_coordinates(),
        422,
        "body.demonstration.frames[0].joints.head[0]: Input should be a finite number",
    ),
]


def test_limits_answer_their_4xx_in_bounded_memory(served: Server) -> None:
    before = served.http.get("/models").json()
    with PeakRSS(served) as rss:
        for name, body, status, text in LIMITS:
            # A hung or crashed server fails this through the timeout, not a timed assertion.
            r = served.http.post(
                "/recognize", content=body, timeout=60, headers={"content-type": "application/json"}
            )
            assert r.status_code == status, (name, r.text[:500])
            assert r.headers["content-type"].startswith("application/problem+json"), name
            assert text in r.json()["detail"], (name, r.json()["detail"])
    # A server that read the 50 MB bodies whole, or parsed the million frames, would grow by
    # hundreds of MB; refusing them needs at most one body-limit's worth of buffer.
    assert rss.peak - rss.baseline < 6 * DEFAULT_MAX_BODY, (rss.baseline, rss.peak)
    assert served.http.get("/models").json() == before
    assert recognize(served.http, "1204142227").status_code == 200


# -- load while training -------------------------------------------------------------------


def test_concurrent_requests_while_a_model_trains(served: Server) -> None:
    """/recognize and /advice/action from 8 clients while a qualitative model trains (which
    needs the same Advisor): every answer arrives and equals the one given at rest."""
    demo = DEMOS["1204142055"]
    objects = {o["id"]: o["type"] for o in demo["objects"]}
    calls = [
        ("/recognize", {"demonstration": DEMOS[d]})
        for d in ("0510180342", "1204144736", "1204150828", "1204142227")
    ]
    calls += [
        ("/advice/action", {"objects": objects, "relations": demo["relations"][i : i + 40]})
        for i in (0, 60, 120, 180)
    ]
    url = served.url

    def call(item: tuple[str, dict]) -> dict:
        path, body = item
        r = httpx.post(url + path, json=body, timeout=120)
        assert r.status_code == 200, (path, r.text[:500])
        return stable(r.json())

    at_rest = [call(c) for c in calls]
    job = train(
        served.http, "under-load", ["0510180218", "0510181236", "1204142055"], ["qualitative"]
    )
    rounds, answered = 0, 0
    with ThreadPoolExecutor(max_workers=8) as pool:
        # Rounds go on while the job runs (at least one; bounded so a stuck job cannot hang).
        while rounds == 0 or (job["state"] in ("queued", "running") and rounds < 30):
            running = served.http.get(f"/jobs/{job['id']}").json()
            answers = list(pool.map(call, calls * 2))
            assert answers == at_rest * 2
            answered += len(answers)
            rounds += 1
            job = served.http.get(f"/jobs/{job['id']}").json()
            if rounds == 1:
                assert running["state"] in ("queued", "running"), "the job ended before the load"
    assert answered == rounds * 2 * len(calls)
    job = wait_job(served.http, job)
    assert job["state"] == "succeeded", job
    r = recognize(served.http, "0510180342", model="under-load", level="qualitative")
    assert r.status_code == 200, r.text
    # trained with the default features: contact events too
    level = served.http.get("/models/under-load").json()["levels"]["qualitative"]
    assert "key:contact_made" in level["feature_names"]


# -- crash safety ------------------------------------------------------------------------------


def _files(store: Path) -> set[str]:
    return {p.name for p in store.iterdir() if p.is_file() and not p.name.endswith(".lock")}


def _listed_files(store: Path) -> set[str]:
    manifest = json.loads((store / "manifest.json").read_text())
    return {"manifest.json"} | {e["file"] for e in manifest["models"].values()}


@pytest.mark.parametrize("failpoint", ["store.model-file", "store.manifest"])
def test_sigkill_while_storing_keeps_the_last_complete_models(
    tmp_path: Path, failpoint: str
) -> None:
    store, logs = tmp_path / "store", tmp_path
    first = Server(store, logs / "first.log", key=KEY)
    try:
        first.wait_ready()
        trained(first.http, "m", ["0510180342", "1204142227"])
        stored = first.http.get("/models").json()
        detail = first.http.get("/models/m").json()
        answer = stable(recognize(first.http, "1204144736", model="m").json())
    finally:
        first.stop()

    # Replace m, and SIGKILL the service half-way through writing the new model file (or the
    # manifest that would list it).
    crashing = Server(
        store, logs / "crashing.log", key=KEY, env={"AFFIRL_FAILPOINT": f"{failpoint}:300"}
    )
    try:
        crashing.wait_ready()
        job = train(
            crashing.http,
            "m",
            ["0510180342", "1204142227", "1204144736"],
            ["symbolic"],
            replace=True,
        )
        deadline = time.monotonic() + 120
        while f"failpoint {failpoint}" not in crashing.tail():
            assert time.monotonic() < deadline and crashing.proc.poll() is None, crashing.tail()
            time.sleep(0.05)
        assert crashing.http.get(f"/jobs/{job['id']}").json()["state"] == "running"
    finally:
        crashing.kill()
    assert any(name.endswith(".part") for name in _files(store))  # a half-written file

    restarted = Server(store, logs / "restarted.log", key=KEY)
    try:
        restarted.wait_ready()
        assert restarted.http.get("/models").json() == stored
        assert all(m["available"] for m in stored["models"])
        assert restarted.http.get("/models/m").json() == detail
        assert stable(recognize(restarted.http, "1204144736", model="m").json()) == answer
        assert _files(store) == _listed_files(store)  # the half-written file was removed
        killed = restarted.http.get(f"/jobs/{job['id']}").json()
        assert killed["state"] == "failed" and "nothing was stored" in killed["error"]["detail"]
        # The store is not wedged: the same replacement now goes through.
        trained(restarted.http, "m", ["0510180342", "1204142227", "1204144736"], replace=True)
        assert len(restarted.http.get("/models/m").json()["intents"]) == 3
    finally:
        restarted.stop()


def test_a_corrupted_model_file_is_refused_alone(tmp_path: Path) -> None:
    store = tmp_path / "store"
    first = Server(store, tmp_path / "first.log", key=KEY)
    try:
        first.wait_ready()
        for model_id in ("flipped", "not-json", "intact"):
            trained(first.http, model_id, ["0510180342", "1204142227"])
        intact = stable(recognize(first.http, "1204142227", model="intact").json())
    finally:
        first.stop()

    manifest = json.loads((store / "manifest.json").read_text())
    flipped = store / manifest["models"]["flipped"]["file"]
    data = bytearray(flipped.read_bytes())
    data[len(data) // 2] ^= 0x01  # one bit, as a failing disk would
    flipped.write_bytes(bytes(data))
    # A file edited by hand with its checksum updated to match: it must still not be served.
    not_json = store / manifest["models"]["not-json"]["file"]
    text = not_json.read_bytes()[:500]
    not_json.write_bytes(text)
    manifest["models"]["not-json"].update(sha256=hashlib.sha256(text).hexdigest(), bytes=len(text))
    (store / "manifest.json").write_text(json.dumps(manifest))

    server = Server(store, tmp_path / "second.log", key=KEY)
    try:
        server.wait_ready()
        listed = {m["id"]: m for m in server.http.get("/models").json()["models"]}
        assert listed["default"]["available"] and listed["intact"]["available"]
        assert not listed["flipped"]["available"] and "checksum" in listed["flipped"]["error"]
        assert not listed["not-json"]["available"] and "not JSON" in listed["not-json"]["error"]
        for model_id, reason in (("flipped", "checksum"), ("not-json", "not JSON")):
            r = recognize(server.http, "1204142227", model=model_id)
            assert r.status_code == 404, r.text
            assert f"model '{model_id}' is stored but refused" in r.json()["detail"]
            assert reason in r.json()["detail"]
        assert stable(recognize(server.http, "1204142227", model="intact").json()) == intact
        assert recognize(server.http, "1204142227").status_code == 200
        # Training the refused model again repairs it.
        trained(server.http, "flipped", ["0510180342", "1204142227"], replace=True)
        assert recognize(server.http, "1204142227", model="flipped").status_code == 200
    finally:
        server.stop()


# -- what the store and the server promise under faults ------------------------------------


def _problem(r: httpx.Response, status: int, text: str) -> dict:
    assert r.status_code == status, r.text[:500]
    assert r.headers["content-type"].startswith("application/problem+json"), r.headers
    problem = r.json()
    assert text in problem["detail"], problem["detail"]
    return problem


def _started(http: httpx.Client, job: dict) -> dict:
    """Poll a job until it has left the queue."""
    deadline = time.monotonic() + 60
    while job["state"] == "queued":
        assert time.monotonic() < deadline, job
        time.sleep(0.05)
        job = http.get(f"/jobs/{job['id']}").json()
    return job


def test_a_delete_is_refused_while_a_job_will_store_the_model(tmp_path: Path) -> None:
    """A 204 is a delete that happened: while a running or a queued job will store the model,
    DELETE answers 409 naming the job, and after the jobs it deletes for good."""
    store = tmp_path / "store"
    # Every job is held 2 s when it starts running: the first replaces m while the second,
    # which creates m2, waits in the queue behind it.
    server = Server(store, tmp_path / "serve.log", key=KEY, env={"AFFIRL_FAILPOINT": "job.start:2"})
    try:
        server.wait_ready()
        trained(server.http, "m", ["0510180342", "1204142227"])
        running = train(
            server.http, "m", ["0510180342", "1204142227", "1204144736"], ["symbolic"], replace=True
        )
        queued = train(server.http, "m2", ["0510180342", "1204142227"], ["symbolic"])
        _started(server.http, running)
        before = server.http.get("/models").json()
        for model_id, job, state in (("m", running, "running"), ("m2", queued, "queued")):
            r = server.http.delete(f"/models/{model_id}", headers=HEADERS)
            problem = _problem(r, 409, f"being trained by job {job['id']} ({state})")
            assert problem["job"] == job["id"] and problem["job_state"] == state
        assert server.http.get("/models").json() == before
        for job in (running, queued):
            assert wait_job(server.http, job)["state"] == "succeeded"
        assert len(server.http.get("/models/m").json()["intents"]) == 3
        assert server.http.get("/models/m2").status_code == 200
        # No job will store m now: the delete happens, and stays done.
        assert server.http.delete("/models/m", headers=HEADERS).status_code == 204
        _problem(server.http.get("/models/m"), 404, "unknown model 'm'")
        manifest = json.loads((store / "manifest.json").read_text())
        assert sorted(manifest["models"]) == ["default", "m2"]
    finally:
        server.stop()


def _pid_namespaces() -> bool:
    try:
        return subprocess.run(UNSHARE + ["true"], capture_output=True, timeout=30).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


UNSHARE = ["unshare", "--pid", "--fork", "--mount-proc"]


@pytest.mark.skipif(
    not _pid_namespaces(),
    reason="needs PID namespaces (unshare --pid, as root or in a user namespace)",
)
def test_jobs_of_a_killed_server_are_interrupted_when_it_was_pid_1(tmp_path: Path) -> None:
    """As in the project's Docker image, the server is PID 1 in its PID namespace, and so is
    the one restarted after a SIGKILL: the killed job is reported interrupted all the same."""
    store = tmp_path / "store"
    # The job is held half-way through writing its model file (no default model, whose
    # storing the failpoint would hold too).
    crashing = Server(
        store,
        tmp_path / "crashing.log",
        key=KEY,
        wrap=UNSHARE,
        levels="none",
        env={"AFFIRL_FAILPOINT": "store.model-file:300"},
    )
    try:
        crashing.wait_ready()
        job = train(crashing.http, "a", ["0510180342", "1204142227"], ["symbolic"])
        deadline = time.monotonic() + 60
        while "failpoint store.model-file" not in crashing.tail():
            assert time.monotonic() < deadline and crashing.proc.poll() is None, crashing.tail()
            time.sleep(0.05)
        assert crashing.http.get(f"/jobs/{job['id']}").json()["state"] == "running"
    finally:
        crashing.kill()

    restarted = Server(store, tmp_path / "restarted.log", key=KEY, wrap=UNSHARE, levels="none")
    try:
        restarted.wait_ready()
        killed = restarted.http.get(f"/jobs/{job['id']}").json()
        assert killed["state"] == "failed" and killed["finished"], killed
        assert "stopped before it finished" in killed["error"]["detail"]
        assert restarted.http.get("/models").json()["models"] == []
        # The killed job does not hold its model id: it can be trained now.
        trained(restarted.http, "a", ["0510180342", "1204142227"])
    finally:
        restarted.stop()


def test_a_tampered_manifest_touches_nothing_outside_the_store(tmp_path: Path) -> None:
    """Manifest entries pointing at ../canary and at an absolute path are refused and
    reported; deleting and replacing their models leaves both files alone."""
    store = tmp_path / "store"
    server = Server(store, tmp_path / "serve.log", key=KEY)
    try:
        server.wait_ready()
        trained(server.http, "relative", ["0510180342", "1204142227"])
        trained(server.http, "absolute", ["0510180342", "1204142227"])
        canary = tmp_path / "canary"
        elsewhere = tmp_path / "elsewhere" / "canary"
        elsewhere.parent.mkdir()
        for path in (canary, elsewhere):
            path.write_text("not the store's")
        manifest = json.loads((store / "manifest.json").read_text())
        manifest["models"]["relative"]["file"] = "../canary"
        manifest["models"]["absolute"]["file"] = str(elsewhere)
        (store / "manifest.json").write_text(json.dumps(manifest))

        refused = {m["id"]: m for m in server.http.get("/models").json()["models"]}
        served = [
            recognize(server.http, "1204142227", model=model_id)
            for model_id in ("relative", "absolute")
        ]

        assert server.http.delete("/models/relative", headers=HEADERS).status_code == 204
        trained(server.http, "absolute", ["0510180342", "1204142227", "1204144736"], replace=True)
        assert canary.read_text() == elsewhere.read_text() == "not the store's"
        for (model_id, named), r in zip(
            (("relative", "'../canary'"), ("absolute", repr(str(elsewhere)))), served, strict=True
        ):
            assert not refused[model_id]["available"]
            assert (
                f"names the file {named}, which is not a file of this store"
                in refused[model_id]["error"]
            )
            _problem(r, 404, f"model '{model_id}' is stored but refused")
        assert refused["default"]["available"]
        listed = {m["id"]: m for m in server.http.get("/models").json()["models"]}
        assert sorted(listed) == ["absolute", "default"]
        assert listed["absolute"]["available"] and len(listed["absolute"]["intents"]) == 3
        assert "left it alone" in server.tail() and "incident" not in server.tail()
    finally:
        server.stop()


def _metric_demonstration(frames: int = DEFAULT_MAX_FRAMES, objects: int = 10) -> bytes:
    """As large a metric demonstration as the limits allow: 10 objects, 20,000 frames, 8 MB."""
    objs = [{"id": f"o{k}", "type": "cup"} for k in range(objects)]
    rows = [
        {
            "frame": i,
            "joints": {
                j: [round(0.1 * (i % 30), 3), 1.0, 2.0] for j in ("head", "left_hand", "right_hand")
            },
            "objects": {
                f"o{k}": [0.5 + 0.01 * k, 1.0, round(0.1 * (i % 7), 3)] for k in range(objects)
            },
        }
        for i in range(frames)
    ]
    return json.dumps(
        {"demonstration": {"id": "large", "objects": objs, "frames": rows}}, separators=(",", ":")
    ).encode()


WORKER_MEMORY = 600e6  # bytes a worker may take (the benchmark's target)


def test_concurrent_large_requests_stay_in_bounded_memory(tmp_path: Path) -> None:
    """Twelve clients post the largest metric demonstration the limits allow (8 MB, which
    one worker turns into about 200 MB while it recognises it) for a few seconds: the worker
    takes what fits, answers the rest 503 with Retry-After at once, stays under 600 MB, and
    answers /health and /ready meanwhile."""
    # the default world only: what is bounded is what large requests cost a worker, not the
    # other served worlds' Advisors (each holds its reasoned ontology: Breakfast's raises the
    # worker's resident memory before any request)
    server = Server(
        tmp_path / "store",
        tmp_path / "serve.log",
        key=KEY,
        levels="symbolic,qualitative",
        env={"AFFIRL_WORLDS": "cad120"},
    )
    body = _metric_demonstration()
    try:
        server.wait_ready()
        assert recognize(server.http, "1204142227").status_code == 200
        with PeakRSS(server) as rss, LatencyProbe(server) as probe:
            answers = recognize_from(server.url, body, clients=12, seconds=6)
        peak = max(server.peak_rss_bytes().values())  # VmHWM: since the server started
    finally:
        server.stop()
    statuses = [r.status_code for r in answers]
    busy = [r for r in answers if r.status_code == 503]
    answered = statuses.count(200)
    assert max(rss.peak, peak) < WORKER_MEMORY, (rss.baseline, rss.peak, peak, answered)
    assert answered >= 2 and busy and set(statuses) == {200, 503}, statuses
    for r in busy[:5]:
        _problem(r, 503, "AFFIRL_MAX_CONCURRENT_BYTES")
        assert r.headers["retry-after"] == "1"
    assert probe.statuses == {200}
    for path, latencies in probe.latencies.items():
        latencies.sort()
        p90 = latencies[int(0.9 * len(latencies))]
        print(
            f"{path}: {len(latencies)} answers under load, p50 "
            f"{latencies[len(latencies) // 2]:.1f} ms, p90 {p90:.1f} ms, max "
            f"{latencies[-1]:.1f} ms; peak RSS {max(rss.peak, peak) / 1e6:.0f} MB, "
            f"{answered} answered, {len(busy)} told to retry"
        )
        assert len(latencies) > 50 and p90 < 100, (path, latencies[-20:])


def test_slow_clients_are_cut_off(tmp_path: Path) -> None:
    """A client that sends nothing, one that sends its headers a byte at a time and one that
    sends less body than its Content-Length are each answered 408 and disconnected."""
    server = Server(
        tmp_path / "store",
        tmp_path / "serve.log",
        key=KEY,
        env={"AFFIRL_HEADER_TIMEOUT": "1", "AFFIRL_BODY_TIMEOUT": "1"},
    )
    try:
        server.wait_ready()

        def cut_off(sock: socket.socket, trickle: bytes) -> tuple[bytes, float]:
            """What the server sends until it closes, while ``trickle`` goes a byte every
            0.1 s, and when it closed."""
            began, received = time.monotonic(), b""
            sock.setblocking(False)
            while time.monotonic() - began < 10:
                try:
                    if trickle:
                        sock.send(trickle[:1])
                        trickle = trickle[1:]
                except OSError:
                    pass
                time.sleep(0.1)
                try:
                    chunk = sock.recv(65536)
                except BlockingIOError:
                    continue
                except OSError:
                    break
                if not chunk:
                    break
                received += chunk
            return received, time.monotonic() - began

        headers = b"POST /recognize HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        cases = [  # (name, sent at once, then a byte at a time, the part that was too slow)
            ("silent", b"", b"", "headers"),
            ("headers a byte at a time", b"", headers * 40, "headers"),
            ("a short body", headers + b'Content-Length: 1000\r\n\r\n{"demo', b"", "body"),
        ]
        sockets = [socket.create_connection(("127.0.0.1", server.port)) for _ in cases]
        for sock, (_, at_once, _, _) in zip(sockets, cases, strict=True):
            sock.sendall(at_once)
        with ThreadPoolExecutor(len(cases)) as pool:
            results = list(pool.map(cut_off, sockets, [case[2] for case in cases]))
        for (name, _, _, part), (received, seconds) in zip(cases, results, strict=True):
            head, _, text = received.partition(b"\r\n\r\n")
            assert head.startswith(b"HTTP/1.1 408"), (name, received[:300])
            assert b"application/problem+json" in head.lower(), name
            problem = json.loads(text)
            assert problem["status"] == 408, name
            assert f"request {part} did not arrive within 1 s" in problem["detail"], name
            assert seconds < 5, (name, seconds)  # cut off, not left until the test gave up
        for sock in sockets:
            sock.close()
        assert server.http.get("/health").status_code == 200
    finally:
        server.stop()


def test_form_bodies_are_refused_and_bodies_without_a_type_read_as_json(served: Server) -> None:
    before = served.http.get("/models").json()
    body = json.dumps({"demonstration": DEMOS["1204142227"]}).encode()
    form = httpx.post(
        served.url + "/recognize",
        content=body,
        headers={"content-type": "application/x-www-form-urlencoded"},
    )
    _problem(form, 415, "must be JSON (application/json), not application/x-www-form-urlencoded")
    untyped = httpx.post(served.url + "/recognize", content=body)
    assert "content-type" not in untyped.request.headers
    assert untyped.status_code == 200, untyped.text[:500]
    assert untyped.json()["demonstration_id"] == "1204142227"
    assert served.http.get("/models").json() == before

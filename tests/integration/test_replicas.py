"""Replicas over one real PostgreSQL (issue 29): real ``affirl serve --store postgresql://...``
processes on their own loopback ports, the requests spread over them in turn. A model trained
through one is served by the other and a delete on one is seen by both; a stream's chunks
(frames, or labelled segments) alternating between replicas end with /recognize's answer and
a repeated chunk changes nothing; a replica killed in the middle of a training job leaves it
to another; the database stopped under load gives 503 problems and the replicas recover when
it is back."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import psycopg
import pytest
from answers import comparable
from live import Server, wait_job
from prometheus_client.parser import text_string_to_metric_families

from service.bench.postgres import LocalPostgres, binaries
from service.data import SAMPLE_DEMOS

if binaries() is None:
    pytest.skip(
        "no PostgreSQL server binaries (initdb, pg_ctl): apt-get install postgresql, "
        "or set AFFIRL_PG_BIN",
        allow_module_level=True,
    )

KEY = "replica-key"
HEADERS = {"X-API-Key": KEY}
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
TRAIN = ["0510180218", "0510181236", "1204142055", "0510182019"]  # one per intent
TEST = "0510180342"  # taking_food
MODEL = "shared"
LEASE = "2"  # seconds: a killed replica's job is taken over soon after


def replica(pg: LocalPostgres, folder: Path, name: str, **env: str) -> Server:
    """A replica of the PostgreSQL store (its --models folder holds nothing of the store)."""
    (folder / name).mkdir(exist_ok=True)
    return Server(
        folder / name,
        folder / f"{name}.log",
        "--store",
        pg.url,
        key=KEY,
        levels="none",
        env={"AFFIRL_REPLICA": name, "AFFIRL_JOB_LEASE": LEASE, **env},
    )


@pytest.fixture(scope="module")
def pg() -> Iterator[LocalPostgres]:
    with LocalPostgres() as server:
        yield server


@pytest.fixture(scope="module")
def replicas(pg: LocalPostgres, tmp_path_factory) -> Iterator[list[Server]]:
    folder = tmp_path_factory.mktemp("replicas")
    both = [replica(pg, folder, "a"), replica(pg, folder, "b")]  # start at once: one migrates
    try:
        for server in both:
            server.wait_ready()
        yield both
    finally:
        for server in both:
            server.stop()


def train(server: Server, model: str, *, levels: tuple[str, ...] = ("qualitative",)) -> dict:
    body = {"id": model, "levels": list(levels), "demonstrations": [DEMOS[i] for i in TRAIN]}
    r = server.http.post("/models", json=body, headers=HEADERS)
    assert r.status_code == 202, r.text
    return r.json()


def recognize(server: Server, model: str) -> httpx.Response:
    return server.http.post(
        "/recognize",
        json={"demonstration": DEMOS[TEST], "model": model, "level": "qualitative"},
    )


def problem(r: httpx.Response, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    return r.json()


def seen(server: Server, stream: str) -> dict:
    """The stream as ``server`` has it, without the timings."""
    r = server.http.get(f"/streams/{stream}")
    assert r.status_code == 200, r.text
    out = r.json()
    return {**out, "recognition": comparable(out["recognition"])}


def test_the_schema_is_migrated_once_and_ready_names_the_store(pg, replicas) -> None:
    with psycopg.connect(pg.url) as conn:
        assert conn.execute("SELECT version FROM affirl_migrations").fetchall() == [(1,)]
    for server in replicas:
        store = server.http.get("/ready").json()["checks"]["store"]
        assert store["kind"] == "postgresql" and store["reachable"] is True, store


def test_a_model_trained_through_one_replica_is_served_by_both_and_deleted_for_both(
    replicas,
) -> None:
    a, b = replicas
    job = train(a, MODEL)
    done = wait_job(b.http, b.http.get(f"/jobs/{job['id']}").json())  # asked of the other one
    assert done["state"] == "succeeded", done
    assert done["replica"] in ("a", "b") and done["attempts"] == 1, done
    answers = [recognize(server, MODEL) for server in replicas]
    assert [r.status_code for r in answers] == [200, 200], answers[0].text
    assert comparable(answers[0].json()) == comparable(answers[1].json())
    for server in replicas:
        listed = {m["id"]: m for m in server.http.get("/models").json()["models"]}
        assert listed[MODEL]["available"], listed

    doomed = "doomed"
    assert wait_job(a.http, train(a, doomed, levels=("symbolic",)))["state"] == "succeeded"
    assert b.http.get(f"/models/{doomed}").status_code == 200
    assert b.http.delete(f"/models/{doomed}", headers=HEADERS).status_code == 204
    for server in replicas:
        problem(server.http.get(f"/models/{doomed}"), 404)
        assert doomed not in {m["id"] for m in server.http.get("/models").json()["models"]}


def test_chunks_alternating_between_replicas_end_with_the_answer_of_recognize(
    replicas,
) -> None:
    demo = DEMOS[TEST]
    a, b = replicas
    r = a.http.post("/streams", json={"objects": demo["objects"], "model": MODEL})
    assert r.status_code == 201, r.text
    stream = r.json()["id"]
    relations = demo["relations"]
    chunks = [
        {"relations": relations[i : i + 25], "end": i + 25 >= len(relations)}
        for i in range(0, len(relations), 25)
    ]
    assert len(chunks) >= 4
    for i, chunk in enumerate(chunks[:-1]):
        server = replicas[i % 2]
        r = server.http.post(f"/streams/{stream}/frames", json=chunk)
        assert r.status_code == 200, r.text
        # the same chunk again, to the other replica: a 409 that changes nothing
        other = replicas[(i + 1) % 2]
        before = seen(other, stream)
        problem(other.http.post(f"/streams/{stream}/frames", json=chunk), 409)
        assert seen(other, stream) == before == seen(server, stream)
    last = replicas[(len(chunks) - 1) % 2].http.post(f"/streams/{stream}/frames", json=chunks[-1])
    assert last.status_code == 200, last.text
    answer = last.json()
    assert answer["frames_seen"] == len(relations) and answer["ended"]
    assert comparable(answer["recognition"]) == comparable(recognize(a, MODEL).json())
    assert b.http.delete(f"/streams/{stream}").status_code == 204
    problem(a.http.get(f"/streams/{stream}"), 404)


def test_segment_chunks_alternating_between_replicas_end_with_the_answer_of_recognize(
    replicas,
) -> None:
    """A symbolic stream's chunks of labelled segments are rows of the database as any
    chunk: each replica reads the other's, a repeated chunk is a 409 that changes nothing."""
    demo = DEMOS[TEST]
    a, b = replicas
    assert wait_job(a.http, train(a, "labels", levels=("symbolic",)))["state"] == "succeeded"
    opening = {"objects": demo["objects"], "model": "labels", "level": "symbolic"}
    r = b.http.post("/streams", json=opening)
    assert r.status_code == 201, r.text
    stream = r.json()["id"]
    segments = demo["segments"]
    chunks = [
        {"segments": segments[i : i + 2], "end": i + 2 >= len(segments)}
        for i in range(0, len(segments), 2)
    ]
    for i, chunk in enumerate(chunks):
        server, other = replicas[i % 2], replicas[(i + 1) % 2]
        r = server.http.post(f"/streams/{stream}/frames", json=chunk)
        assert r.status_code == 200, r.text
        before = seen(other, stream)
        problem(other.http.post(f"/streams/{stream}/frames", json=chunk), 409)
        assert seen(other, stream) == before == seen(server, stream)
    answer = seen(a, stream)
    assert answer["frames_seen"] == len(segments) and answer["ended"]
    whole = a.http.post(
        "/recognize", json={"demonstration": demo, "model": "labels", "level": "symbolic"}
    )
    assert answer["recognition"] == comparable(whole.json())
    assert a.http.delete(f"/streams/{stream}").status_code == 204


STREAMED = [
    "0510143426",
    "0510143446",
    "0510143618",
    "0510144215",
    "0510175411",
    "0510180532",
    "0510144139",
    "0510144350",
]


def test_eight_streams_over_three_replicas_one_killed_and_restarted(
    pg, replicas, tmp_path: Path
) -> None:
    """Each chunk to the next replica in turn; the third is killed with SIGKILL while the
    clients stream and restarted. A chunk the killed replica left unanswered is sent to the
    next one: answered 200 it was not taken before, 409 it was (then the stream shows it)."""
    a, b = replicas
    c = replica(pg, tmp_path, "c")
    c.wait_ready()
    serving: list[Server] = [a, b, c]
    lock = threading.Lock()
    failures: list[str] = []
    finals: dict[str, tuple[str, dict]] = {}

    away: list[str] = []

    def post(server: Server, path: str, body: dict) -> httpx.Response | None:
        """The answer, or None when the replica is away (killed, restarting)."""
        try:
            with httpx.Client(base_url=server.url, timeout=60) as http:
                r = http.post(path, json=body)
        except httpx.HTTPError:
            away.append(server.url)
            return None
        if r.status_code >= 500 and server in (a, b):
            failures.append(f"{server.url}{path}: {r.status_code} {r.text}")
        return None if r.status_code >= 500 else r

    def client(k: int, demo_id: str) -> None:
        demo = DEMOS[demo_id]
        relations = demo["relations"]
        turn = k
        r = None
        while r is None:
            with lock:
                server = serving[turn % 3]
            turn += 1
            r = post(server, "/streams", {"objects": demo["objects"], "model": MODEL})
        assert r.status_code == 201, r.text
        stream = r.json()["id"]
        chunks = [
            {"relations": relations[i : i + 40], "end": i + 40 >= len(relations)}
            for i in range(0, len(relations), 40)
        ]
        for chunk in chunks:
            while True:
                with lock:
                    server = serving[turn % 3]
                turn += 1
                r = post(server, f"/streams/{stream}/frames", chunk)
                if r is None:
                    continue  # not answered: send it to the next replica
                if r.status_code == 409:  # taken before its replica died unanswered
                    now = a.http.get(f"/streams/{stream}").json()
                    if now["last_frame"] != chunk["relations"][-1]["frame"]:
                        failures.append(f"stream {stream}: 409 for a chunk not taken: {r.text}")
                    break
                if r.status_code != 200:
                    failures.append(f"stream {stream}: {r.status_code} {r.text}")
                break
        final = a.http.get(f"/streams/{stream}").json()
        with lock:
            finals[demo_id] = (stream, final)

    clients = [
        threading.Thread(target=client, args=(k, demo_id)) for k, demo_id in enumerate(STREAMED)
    ]
    for t in clients:
        t.start()
    time.sleep(1.5)
    assert all(t.is_alive() for t in clients)  # killed while every client streams
    c.kill()
    time.sleep(1)
    restarted = replica(pg, tmp_path, "c")
    try:
        restarted.wait_ready()
        with lock:
            serving[2] = restarted
        for t in clients:
            t.join()
    finally:
        restarted.stop()
    assert failures == []
    assert away, "no chunk met the killed replica"
    assert sorted(finals) == sorted(STREAMED)
    with psycopg.connect(pg.url) as conn:
        for demo_id, (stream, final) in finals.items():
            demo = DEMOS[demo_id]
            rows = conn.execute(
                "SELECT sequence FROM affirl_stream_chunks WHERE stream = %s ORDER BY sequence",
                (stream,),
            ).fetchall()
            assert [r[0] for r in rows] == list(range(1, -(-len(demo["relations"]) // 40) + 1))
            assert final["frames_seen"] == len(demo["relations"]) and final["ended"]
            whole = a.http.post(
                "/recognize",
                json={"demonstration": demo, "model": MODEL, "level": "qualitative"},
            )
            assert whole.status_code == 200, whole.text
            assert comparable(final["recognition"]) == comparable(whole.json()), demo_id


def test_a_replica_killed_mid_training_leaves_the_job_to_another(
    pg, tmp_path: Path, replicas
) -> None:
    for server in replicas:  # only the doomed replica claims jobs until it is killed
        server.stop()
    doomed = replica(pg, tmp_path, "doomed", AFFIRL_FAILPOINT="job.start:600")
    try:
        doomed.wait_ready()
        job = train(doomed, "taken-over", levels=("symbolic",))
        deadline = time.monotonic() + 30
        while (state := doomed.http.get(f"/jobs/{job['id']}").json())["state"] != "running":
            assert time.monotonic() < deadline, state
            time.sleep(0.1)
        assert state["replica"] == "doomed" and state["attempts"] == 1, state
        doomed.kill()
    finally:
        doomed.stop()
    with replica(pg, tmp_path, "heir") as heir:
        heir.wait_ready()
        began = time.monotonic()
        done = wait_job(heir.http, heir.http.get(f"/jobs/{job['id']}").json())
        assert done["state"] == "succeeded", done
        assert done["replica"] == "heir" and done["attempts"] == 2, done
        assert time.monotonic() - began < 60
    with psycopg.connect(pg.url) as conn:  # stored once
        assert conn.execute(
            "SELECT version FROM affirl_model_versions WHERE model = 'taken-over'"
        ).fetchall() == [(1,)]


def test_the_database_stopped_under_load_gives_503_problems_and_the_service_recovers(
    pg, tmp_path: Path
) -> None:
    servers = [replica(pg, tmp_path, "c"), replica(pg, tmp_path, "d")]
    try:
        for server in servers:
            server.wait_ready()
        if recognize(servers[0], MODEL).status_code == 404:  # this test alone
            assert wait_job(servers[0].http, train(servers[0], MODEL))["state"] == "succeeded"
        assert recognize(servers[0], MODEL).status_code == 200
        statuses: list[tuple[int, float, str]] = []
        stop = threading.Event()

        def load(server: Server) -> None:
            with httpx.Client(base_url=server.url, timeout=60) as http:
                while not stop.is_set():
                    began = time.monotonic()
                    r = http.post(
                        "/recognize",
                        json={"demonstration": DEMOS[TEST], "model": MODEL, "level": "qualitative"},
                    )
                    statuses.append(
                        (r.status_code, time.monotonic() - began, r.headers["content-type"])
                    )

        threads = [threading.Thread(target=load, args=(s,)) for s in servers for _ in range(2)]
        for t in threads:
            t.start()
        time.sleep(2)
        pg.stop()
        down = time.monotonic()
        time.sleep(6)
        ready = servers[1].http.get("/ready")
        assert ready.status_code == 503 and ready.json()["checks"]["store"]["reachable"] is False
        pg.start()
        up = time.monotonic()
        deadline = up + 30
        while recognize(servers[0], MODEL).status_code != 200:
            assert time.monotonic() < deadline, servers[0].tail()
            time.sleep(0.2)
        recovered = time.monotonic() - up
        time.sleep(1)
        stop.set()
        for t in threads:
            t.join()
    finally:
        for server in servers:
            server.stop()
    codes = {code for code, _, _ in statuses}
    assert codes <= {200, 503}, statuses
    refused = [(s, ms, ct) for s, ms, ct in statuses if s == 503]
    assert refused, "no request met the stopped database"
    assert all(ct.startswith("application/problem+json") for _, _, ct in refused)
    assert max(ms for _, ms, _ in refused) < 15, refused  # no hang
    assert recovered < 30 and down < up


def test_metrics_are_scraped_with_the_official_parser(pg, tmp_path: Path) -> None:
    with replica(pg, tmp_path, "m", AFFIRL_WORKERS="2") as server:
        server.wait_ready()
        if recognize(server, MODEL).status_code == 404:  # this test alone
            assert wait_job(server.http, train(server, MODEL))["state"] == "succeeded"
        for _ in range(4):  # over both workers
            assert recognize(server, MODEL).status_code == 200
        stream = server.http.post(
            "/streams", json={"objects": DEMOS[TEST]["objects"], "model": MODEL}
        )
        assert stream.status_code == 201
        r = server.http.get("/metrics", headers={"X-Request-ID": "scrape-1"})
        assert r.status_code == 200 and r.headers["x-request-id"] == "scrape-1"
        assert r.headers["content-type"].startswith("text/plain")
        samples = {
            (s.name, tuple(sorted(s.labels.items()))): s.value
            for family in text_string_to_metric_families(r.text)
            for s in family.samples
        }
    route = (("method", "POST"), ("route", "/recognize"), ("status", "200"))
    assert samples[("affirl_http_requests_total", route)] >= 4
    buckets = [
        v
        for (name, labels), v in samples.items()
        if name == "affirl_http_request_duration_seconds_count"
        and dict(labels) == {"method": "POST", "route": "/recognize"}
    ]
    assert buckets and buckets[0] >= 4
    intents = {
        dict(labels)["intent"]: v
        for (name, labels), v in samples.items()
        if name == "affirl_recognitions_total" and dict(labels)["level"] == "qualitative"
    }
    assert sum(intents.values()) >= 4
    assert samples[("affirl_streams_open", ())] >= 1
    assert samples[("affirl_jobs", (("state", "succeeded"),))] >= 1

"""The replicas part of ``affirl bench``: 1, 2 and 3 replicas of ``affirl serve --store
postgresql://...`` over one real PostgreSQL (:class:`service.bench.postgres.LocalPostgres`),
``/recognize`` and streams spread over them request by request in turn, each replica's peak
RSS; and the latency the PostgreSQL store adds over the file store on the same requests.
Every process runs on this machine: the replicas, PostgreSQL and the clients share its
cores."""

from __future__ import annotations

import itertools
import json
import threading
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import httpx

from service.demonstration import Demonstration

from .postgres import LocalPostgres
from .recognition import bodies, start_server, warm_up
from .serving import LocalServer
from .streaming import _opening, chunked
from .timing import Timing

REPLICAS = (1, 2, 3)


@dataclass
class Spread:
    """What clients got from ``replicas`` replicas in ``seconds``."""

    replicas: int
    what: str
    clients: int
    seconds: float
    answers: int
    errors: int
    per_s: float
    latency: Timing
    peak_rss_mb: dict[str, float]
    statuses: dict[str, int]

    def row(self) -> str:
        rss = ", ".join(f"{k} {v:.0f} MB" for k, v in self.peak_rss_mb.items())
        return (
            f"{self.what}, {self.replicas} replica(s) x {self.clients} clients: "
            f"{self.per_s:.1f}/s, p50 {1e3 * self.latency.median_s:.1f} ms, "
            f"p99 {1e3 * self.latency.p99_s:.1f} ms, {self.errors} errors; peak RSS {rss}"
        )


def _spread(
    servers: Sequence[LocalServer],
    what: str,
    clients: int,
    seconds: float,
    work: Callable[[Callable[[], httpx.Client], list[float], Counter[str]], None],
) -> Spread:
    """``clients`` threads running ``work`` for ``seconds``; ``work`` gets the next replica's
    client in turn (``turn()``) and records each request's latency and status."""
    deadline = time.monotonic() + seconds
    latencies: list[float] = []
    statuses: Counter[str] = Counter()

    def client(k: int) -> None:
        https = [httpx.Client(base_url=s.url, timeout=60) for s in servers]
        order = itertools.cycle(https[k % len(https) :] + https[: k % len(https)])
        try:
            while time.monotonic() < deadline:
                work(lambda: next(order), latencies, statuses)
        finally:
            for http in https:
                http.close()

    began = time.perf_counter()
    threads = [threading.Thread(target=client, args=(k,)) for k in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    elapsed = time.perf_counter() - began
    rss = {
        f"replica {k + 1}": max(s.peak_rss_bytes().values()) / 1e6 for k, s in enumerate(servers)
    }
    errors = sum(n for code, n in statuses.items() if code not in ("200", "201", "204"))
    return Spread(
        len(servers),
        what,
        clients,
        elapsed,
        len(latencies),
        errors,
        len(latencies) / elapsed,
        Timing.of(f"{what}, {len(servers)} replica(s)", latencies),
        rss,
        dict(statuses),
    )


def _timed(
    latencies: list[float],
    statuses: Counter[str],
    call: Callable[..., httpx.Response],
    *args: object,
    **kwargs: object,
) -> None:
    """``call(*args, **kwargs)``, its latency and status recorded."""
    began = time.perf_counter()
    try:
        status = str(call(*args, **kwargs).status_code)
    except httpx.HTTPError as exc:
        status = type(exc).__name__
    latencies.append(time.perf_counter() - began)
    statuses[status] += 1


JSON = {"content-type": "application/json"}


def recognitions(
    servers: Sequence[LocalServer], payloads: Sequence[bytes], clients: int, seconds: float
) -> Spread:
    """``/recognize`` with the payloads, each request to the next replica."""
    bodies_ = itertools.cycle(payloads)

    def work(turn, latencies, statuses) -> None:
        _timed(latencies, statuses, turn().post, "/recognize", content=next(bodies_), headers=JSON)

    return _spread(servers, "/recognize", clients, seconds, work)


def streams(
    servers: Sequence[LocalServer],
    demos: Sequence[Demonstration],
    chunk: int,
    clients: int,
    seconds: float,
) -> Spread:
    """Streams of the demonstrations, each chunk (of ``chunk`` frames, as fast as they are
    answered) to the next replica; the latency is the chunks'."""
    followed = itertools.cycle(demos)

    def work(turn, latencies, statuses) -> None:
        demo = next(followed)
        opened = turn().post("/streams", json=_opening(demo))
        if opened.status_code != 201:
            statuses[f"open {opened.status_code}"] += 1
            return
        stream = opened.json()["id"]
        for frames, end in chunked(demo, chunk):
            body = json.dumps({"relations": frames, "end": end}).encode()
            path = f"/streams/{stream}/frames"
            _timed(latencies, statuses, turn().post, path, content=body, headers=JSON)
        turn().delete(f"/streams/{stream}")

    return _spread(servers, f"stream chunks of {chunk} frames", clients, seconds, work)


def _copy_default(store: Path, url: str) -> None:
    """The file store's default model (trained by the benchmark) into the database."""
    from service.models import IntentModel
    from service.store import ModelStore, StreamLimits
    from service.store.postgres import PostgresStore

    model = ModelStore(store).get("default")
    if model is None:
        raise RuntimeError(f"no default model in {store}")
    target = PostgresStore(
        url, limits=StreamLimits(1, 1.0), replica="bench", loader=IntentModel.from_dict
    )
    try:
        target.models.save(model)
    finally:
        target.close()


def _replicas(pg: LocalPostgres, work: Path, n: int) -> list[LocalServer]:
    servers = []
    for k in range(n):
        folder = work / f"replica-{k + 1}"
        folder.mkdir(exist_ok=True)
        servers.append(
            LocalServer(
                folder,
                work / f"replica-{k + 1}.log",
                "--store",
                pg.url,
                levels="symbolic,qualitative",
                env={"AFFIRL_REPLICA": f"replica-{k + 1}", "AFFIRL_MAX_STREAMS": "1024"},
            )
        )
    return servers


def run(
    demos: Sequence[Demonstration],
    store: Path,
    work: Path,
    *,
    clients: int,
    seconds: float,
    chunk: int,
    rounds: int,
    say: Callable[[str], None],
) -> dict:
    """The figures: throughput and latency with 1, 2 and 3 replicas, and the PostgreSQL
    store's extra latency over the file store's (``store``, holding the default model)."""
    payloads = bodies(demos, "qualitative")
    followed = [d for d in demos if d.relations]
    spreads: list[Spread] = []
    with LocalPostgres() as pg:
        _copy_default(store, pg.url)
        for n in REPLICAS:
            say(f"{n} replica(s) over one PostgreSQL, {clients} clients, {seconds:g} s each ...")
            servers = _replicas(pg, work, n)
            try:
                for server in servers:
                    server.wait_ready()
                    warm_up(server, payloads, 1)
                spreads.append(recognitions(servers, payloads, clients, seconds))
                spreads.append(streams(servers, followed, chunk, clients, seconds))
            finally:
                for server in servers:
                    server.stop()
            for spread in spreads[-2:]:
                say("  " + spread.row())
        say(
            "the PostgreSQL store beside the file store: one replica each, up at once, the "
            "same requests to one then the other, in turn ..."
        )
        (pg_server,) = _replicas(pg, work, 1)
        file_server = start_server(store, work / "file-store.log")
        try:
            pg_server.wait_ready()
            for server in (file_server, pg_server):
                warm_up(server, payloads, 1)
            measured = _side_by_side(file_server, pg_server, payloads, followed, chunk, rounds)
        finally:
            pg_server.stop()
            file_server.stop()
    (on_file, file_chunks), (on_pg, pg_chunks) = measured["file"], measured["PostgreSQL"]
    timings = [on_file, on_pg, file_chunks, pg_chunks]
    for t in timings:
        say("  " + t.row())
    return {
        "spreads": [asdict(s) | {"latency": s.latency.as_dict()} for s in spreads],
        "store_timings": [t.as_dict() for t in timings],
        "recognize_extra_ms_p50": 1e3 * (on_pg.median_s - on_file.median_s),
        "chunk_extra_ms_p50": 1e3 * (pg_chunks.median_s - file_chunks.median_s),
        "note": "replicas, PostgreSQL and the clients share this machine's cores",
    }


def _side_by_side(
    file_server: LocalServer,
    pg_server: LocalServer,
    payloads: Sequence[bytes],
    demos: Sequence[Demonstration],
    chunk: int,
    rounds: int,
) -> dict[str, tuple[Timing, Timing]]:
    """``/recognize`` of each payload and each chunk of each demonstration's stream, sent to
    the file store's replica and then to the PostgreSQL store's (one keep-alive connection
    each), so that what else loads the machine weighs on both alike: by store (``file``,
    ``PostgreSQL``), the timings of /recognize and of the chunks."""
    servers = {"file": file_server, "PostgreSQL": pg_server}
    recognize: dict[str, list[float]] = {name: [] for name in servers}
    chunks: dict[str, list[float]] = {name: [] for name in servers}
    https = {name: httpx.Client(base_url=s.url, timeout=60) for name, s in servers.items()}

    def timed(samples: list[float], http: httpx.Client, path: str, body: bytes) -> httpx.Response:
        began = time.perf_counter()
        r = http.post(path, content=body, headers=JSON)
        samples.append(time.perf_counter() - began)
        if r.status_code != 200:
            raise RuntimeError(f"{path} answered {r.status_code}: {r.text[:300]}")
        return r

    try:
        for _ in range(rounds):
            for body in payloads:
                for name, http in https.items():
                    timed(recognize[name], http, "/recognize", body)
        for demo in demos:
            opened = {
                name: http.post("/streams", json=_opening(demo)).json()["id"]
                for name, http in https.items()
            }
            for frames, end in chunked(demo, chunk):
                body = json.dumps({"relations": frames, "end": end}).encode()
                for name, http in https.items():
                    timed(chunks[name], http, f"/streams/{opened[name]}/frames", body)
            for name, http in https.items():
                http.delete(f"/streams/{opened[name]}")
    finally:
        for http in https.values():
            http.close()
    return {
        name: (
            Timing.of(f"HTTP qualitative /recognize, {name} store", recognize[name]),
            Timing.of(f"stream chunk of {chunk} frames over HTTP, {name} store", chunks[name]),
        )
        for name in servers
    }

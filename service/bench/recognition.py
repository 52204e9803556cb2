"""``/recognize`` latency: in-process (the backend's own call, no HTTP) and over HTTP against
a real ``affirl serve`` on loopback, warm and cold (MLN cache off); the servers the other
parts load, and their warm-up."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx

from service.api import schemas
from service.api.backend import Backend
from service.demonstration import Demonstration

from .serving import LocalServer
from .timing import Timing, durations

#: The parts of a demonstration each benchmarked level reads.
LEVEL_PART = {"symbolic": "segments", "qualitative": "relations"}


def bodies(demos: Sequence[Demonstration], level: str) -> list[bytes]:
    """One ``/recognize`` body per demonstration that carries what ``level`` needs."""
    part = LEVEL_PART[level]
    return [
        json.dumps(
            {"demonstration": d.model_dump(mode="json", exclude_none=True), "level": level}
        ).encode()
        for d in demos
        if getattr(d, part)
    ]


def _timed(name: str, call: Callable, items: Sequence, rounds: int, warm_up: bool) -> Timing:
    if warm_up:
        durations(items, call)
    return Timing.of(name, durations(items, call, rounds))


def in_process(
    backend: Backend, level: str, payloads: Sequence[bytes], rounds: int, state: str, warm_up: bool
) -> Timing:
    """``RecognitionService.recognize`` on validated requests (what the route handler
    calls)."""
    requests = [schemas.RecognizeRequest.model_validate_json(p) for p in payloads]
    return _timed(
        f"in-process {level} ({state})", backend.recognition.recognize, requests, rounds, warm_up
    )


def over_http(
    server: LocalServer,
    level: str,
    payloads: Sequence[bytes],
    rounds: int,
    state: str,
    warm_up: bool,
) -> Timing:
    """POST /recognize on one keep-alive connection; every answer must be 200."""

    def post(body: bytes) -> None:
        r = server.http.post(
            "/recognize", content=body, headers={"content-type": "application/json"}
        )
        if r.status_code != 200:
            raise RuntimeError(f"/recognize answered {r.status_code}: {r.text[:300]}")

    return _timed(f"HTTP {level} ({state})", post, payloads, rounds, warm_up)


def warm_up(
    server: LocalServer,
    payloads: Sequence[bytes],
    workers: int,
    fast_s: float = 0.5,
    limit_s: float = 300.0,
) -> None:
    """Rounds of every payload from ``2 * workers`` concurrent clients, each request on a new
    connection (so every worker gets its share), until ``2 * workers`` rounds in a row need
    no MLN inference (no request slower than ``fast_s``), or ``limit_s`` passes."""

    def post(body: bytes) -> float:
        began = time.perf_counter()
        httpx.post(
            server.url + "/recognize",
            content=body,
            timeout=120,
            headers={"content-type": "application/json"},
        )
        return time.perf_counter() - began

    deadline = time.monotonic() + limit_s
    quiet_rounds = 0
    with ThreadPoolExecutor(max_workers=2 * workers) as pool:
        while quiet_rounds < 2 * workers and time.monotonic() < deadline:
            slowest = max(pool.map(post, payloads))
            quiet_rounds = quiet_rounds + 1 if slowest < fast_s else 0


def start_server(
    store: Path, log: Path, *, workers: int = 1, env: dict[str, str] | None = None
) -> LocalServer:
    server = LocalServer(
        store, log, "--workers", str(workers), levels="symbolic,qualitative", env=env
    )
    server.wait_ready()
    return server

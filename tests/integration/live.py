"""The integration tests' live service: :class:`service.bench.serving.LocalServer` with the
test's API key and the package's learned MLNs, plus job and answer helpers and a latency
probe."""

from __future__ import annotations

import copy
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path

import httpx

from service.bench.serving import REPO, LocalServer
from service.worlds import load_world

__all__ = ["REPO", "LatencyProbe", "PeakRSS", "Server", "recognize_from", "stable", "wait_job"]


class Server(LocalServer):
    def __init__(
        self,
        store: Path,
        log: Path,
        *args: str,
        key: str,
        levels: str = "symbolic",
        env: dict[str, str] | None = None,
        wrap: Sequence[str] = (),
    ) -> None:
        super().__init__(
            store,
            log,
            *args,
            levels=levels,
            env={
                "AFFIRL_API_KEY": key,
                "AFFIRL_RULES_DIR": str(load_world().rules_dir),
                **(env or {}),
            },
            wrap=wrap,
        )

    def wait_ready(self, timeout: float = 120.0) -> dict:
        try:
            return super().wait_ready(timeout)
        except RuntimeError as exc:
            raise AssertionError(str(exc)) from None


def recognize_from(
    url: str, body: bytes | str, clients: int, seconds: float
) -> list[httpx.Response]:
    """``clients`` threads posting ``body`` to ``url``'s /recognize for ``seconds``, each
    waiting as a 503's Retry-After says before it tries again: every answer they got."""
    until = time.monotonic() + seconds
    answers: list[httpx.Response] = []

    def client() -> None:
        with httpx.Client(base_url=url, timeout=120) as http:
            while time.monotonic() < until:
                r = http.post(
                    "/recognize", content=body, headers={"content-type": "application/json"}
                )
                answers.append(r)
                if r.status_code == 503:
                    time.sleep(float(r.headers["retry-after"]))

    threads = [threading.Thread(target=client) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return answers


def wait_job(http: httpx.Client, job: dict, timeout: float = 180.0) -> dict:
    """Poll a training job until it ends."""
    deadline = time.monotonic() + timeout
    while job["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.2)
        job = http.get(f"/jobs/{job['id']}").json()
    return job


def stable(answer: dict) -> dict:
    """An answer without what legitimately varies between runs (timings, cache hits)."""
    answer = copy.deepcopy(answer)
    for varying in ("timing", "seconds", "cached"):
        answer.pop(varying, None)
    return answer


_PROBE = """
import http.client, sys, threading, time
host, port = sys.argv[1], int(sys.argv[2])
stop = threading.Event()
threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
conn = http.client.HTTPConnection(host, port, timeout=60)
while not stop.is_set():
    for path in ("/health", "/ready"):
        began = time.perf_counter()
        conn.request("GET", path)
        response = conn.getresponse()
        response.read()
        print(path, response.status, (time.perf_counter() - began) * 1000, flush=True)
    time.sleep(0.01)
"""


class LatencyProbe:
    """``GET /health`` and ``/ready``, one after the other every 10 ms, from a process of its
    own (the test's own threads would otherwise add their waits for its GIL to the
    latencies), for as long as the block runs; ``latencies`` in ms by path."""

    def __init__(self, server: Server) -> None:
        self.server = server
        self.latencies: dict[str, list[float]] = {"/health": [], "/ready": []}
        self.statuses: set[int] = set()

    def __enter__(self) -> LatencyProbe:
        self._proc = subprocess.Popen(
            [sys.executable, "-c", _PROBE, "127.0.0.1", str(self.server.port)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        return self

    def __exit__(self, *exc: object) -> None:
        out, _ = self._proc.communicate("", timeout=120)
        for line in out.splitlines():
            path, status, ms = line.split()
            self.latencies[path].append(float(ms))
            self.statuses.add(int(status))


class PeakRSS:
    """Samples the server's resident set size every few milliseconds while in the block."""

    def __init__(self, server: Server) -> None:
        self.server, self.peak, self._stop = server, 0, threading.Event()
        self._thread = threading.Thread(target=self._sample, daemon=True)

    def _sample(self) -> None:
        while not self._stop.is_set():
            self.peak = max(self.peak, self.server.rss_bytes())
            time.sleep(0.005)

    def __enter__(self) -> PeakRSS:
        self.baseline = self.server.rss_bytes()
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

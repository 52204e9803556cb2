"""The streaming part of ``affirl bench``: a stream fed chunk by chunk as a robot would feed
it, in-process and over HTTP, and many streams at once at the camera's rate."""

from __future__ import annotations

import json
import threading
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import httpx

from service.api.backend import Backend
from service.api.schemas import StreamChunk, StreamOpenRequest
from service.demonstration import Demonstration

from .serving import LocalServer
from .timing import Timing

MODEL = "default"


def chunked(demo: Demonstration, chunk: int) -> list[tuple[list[dict[str, Any]], bool]]:
    """The demonstration's per-frame relations as chunks of ``chunk`` frames (JSON-ready),
    each with whether the demonstration ends with it."""
    relations = [r.model_dump() for r in demo.relations or []]
    starts = range(0, len(relations), chunk)
    return [(relations[i : i + chunk], i + chunk >= len(relations)) for i in starts]


def _opening(demo: Demonstration) -> dict[str, Any]:
    return {"objects": [o.model_dump() for o in demo.objects], "model": MODEL}


def in_process(backend: Backend, demos: Sequence[Demonstration], chunk: int) -> Timing:
    """Each demonstration streamed through the stream service (validation, SCAE, the
    ranking, the answer's model), timed per chunk; a first pass fills the MLN cache."""
    streams = backend.streams
    samples: list[float] = []
    for record in (False, True):
        for demo in demos:
            stream = streams.open(StreamOpenRequest.model_validate(_opening(demo)))
            for frames, end in chunked(demo, chunk):
                began = time.perf_counter()
                body = {"relations": frames, "end": end}
                streams.append(stream.id, StreamChunk.model_validate(body))
                if record:
                    samples.append(time.perf_counter() - began)
            streams.close(stream.id)
    return Timing.of(f"stream chunk of {chunk} frames in-process (warm)", samples)


def over_http(server: LocalServer, demos: Sequence[Demonstration], chunk: int) -> Timing:
    """The same over one keep-alive connection to ``affirl serve``."""
    samples: list[float] = []
    with httpx.Client(base_url=server.url, timeout=60) as http:
        for record in (False, True):
            for demo in demos:
                stream = http.post("/streams", json=_opening(demo)).json()["id"]
                for frames, end in chunked(demo, chunk):
                    body = json.dumps({"relations": frames, "end": end}).encode()
                    began = time.perf_counter()
                    r = http.post(
                        f"/streams/{stream}/frames",
                        content=body,
                        headers={"content-type": "application/json"},
                    )
                    if record:
                        samples.append(time.perf_counter() - began)
                    r.raise_for_status()
                http.delete(f"/streams/{stream}")
    return Timing.of(f"stream chunk of {chunk} frames over HTTP (warm)", samples)


@dataclass
class Concurrent:
    streams: int
    fps: float
    chunk: int
    seconds: float
    chunks: int
    errors: int
    worst_lag_s: float  # how late the last chunk of the worst stream was sent
    latency: Timing
    peak_rss_mb: dict[str, float]
    statuses: dict[str, int]  # chunk answers by status, and failed opens

    def rows(self) -> list[str]:
        rss = ", ".join(f"{k} {v:.0f} MB" for k, v in self.peak_rss_mb.items())
        return [
            f"{self.streams} streams at {self.fps:g} frames/s in chunks of {self.chunk}, "
            f"{self.seconds:.0f} s: {self.chunks} chunks, {self.errors} errors, worst lag "
            f"{1e3 * self.worst_lag_s:.0f} ms; answers {self.statuses}",
            self.latency.row(),
            f"peak RSS: {rss}",
        ]


def concurrent(
    server: LocalServer,
    demos: Sequence[Demonstration],
    streams: int,
    fps: float,
    chunk: int,
    seconds: float,
) -> Concurrent:
    """``streams`` clients, each a robot feeding a stream at ``fps``: chunk k is due at
    start + k * chunk / fps and sent when due or, if the answer to the one before came later,
    at once; a stream falls behind when its sending slips past its schedule. Each client
    loops over the demonstrations, a new stream for each."""
    period = chunk / fps
    lock = threading.Lock()
    latencies: list[float] = []
    lags: list[float] = []
    statuses: Counter[str] = Counter()
    demo_chunks = [chunked(d, chunk) for d in demos]
    openings = [_opening(d) for d in demos]

    def robot(k: int, start: float, stop: float) -> None:
        due = start + period * k / streams  # staggered over the first period
        lag = 0.0
        with httpx.Client(base_url=server.url, timeout=60) as http:
            d = k
            while due < stop:
                which = d % len(demos)
                d += 1
                opened = http.post("/streams", json=openings[which])
                if opened.status_code != 201:
                    with lock:
                        statuses[f"open {opened.status_code}"] += 1
                    due += period
                    continue
                stream = opened.json()["id"]
                for frames, end in demo_chunks[which]:
                    if due >= stop:
                        break
                    time.sleep(max(0.0, due - time.monotonic()))
                    lag = max(0.0, time.monotonic() - due)
                    body = json.dumps({"relations": frames, "end": end}).encode()
                    began = time.perf_counter()
                    try:
                        status = str(
                            http.post(
                                f"/streams/{stream}/frames",
                                content=body,
                                headers={"content-type": "application/json"},
                            ).status_code
                        )
                    except httpx.HTTPError as exc:
                        status = type(exc).__name__
                    with lock:
                        latencies.append(time.perf_counter() - began)
                        statuses[status] += 1
                    due += period
                http.delete(f"/streams/{stream}")
        with lock:
            lags.append(lag)

    start = time.monotonic() + 1.0
    threads = [
        threading.Thread(target=robot, args=(k, start, start + seconds)) for k in range(streams)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    rss = {f"worker {k + 1}": v / 1e6 for k, v in enumerate(server.peak_rss_bytes().values())}
    return Concurrent(
        streams,
        fps,
        chunk,
        seconds,
        len(latencies),
        sum(n for status, n in statuses.items() if status != "200"),
        max(lags, default=0.0),
        Timing.of(f"stream chunk latency, {streams} concurrent streams", latencies),
        rss,
        dict(statuses),
    )

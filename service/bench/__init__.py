"""Benchmarks (``affirl bench``): medians and spreads measured side by side in one run, in one
process tree on the machine it runs on, and the targets beside them.

Parts (each can be run alone with ``--only``): ``recognize`` (``/recognize`` in-process and
over HTTP, warm and cold), ``mln`` (MLN queries through the adapter, cold and cached, beside
naive pracmln), ``mln-learning`` (MLN weight learning through the adapter beside pracmln's
own), ``training`` (MLIRL beside irl-maxent, each learning from one person and tested on
the other), ``throughput`` (several workers under wrk, beside the HTTP floor, peak RSS),
``streaming`` (a stream fed chunk by chunk in-process and over HTTP; many streams at once at
the camera's rate on several workers, peak RSS), ``replicas`` (1, 2 and 3 replicas over one
PostgreSQL, and the PostgreSQL store's extra latency over the file store's).
"""

from __future__ import annotations

import os
import platform
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from service.demonstration import Demonstration

from .timing import Timing, ratio

if TYPE_CHECKING:
    from service.api.settings import Settings

PARTS = ("recognize", "mln", "mln-learning", "training", "throughput", "streaming", "replicas")
WARM = "warm"
FIRST_SIGHT = "cold: fresh process, each demonstration once"
CACHE_OFF = "cold: MLN cache off"


@dataclass
class Options:
    rounds: int = 5
    cold_rounds: int = 1
    segments: int = 40
    naive_queries: int = 10
    learning_demos: int = 4
    learning_rounds: int = 3
    seconds: float = 20.0
    clients: int = 16
    workers: int = 2
    streams: int = 500
    fps: float = 30.0
    chunk: int = 30
    parts: Sequence[str] = PARTS


@dataclass(frozen=True)
class Target:
    name: str
    value: float
    limit: float
    unit: str
    at_most: bool = True

    @property
    def met(self) -> bool:
        return self.value <= self.limit if self.at_most else self.value >= self.limit

    def row(self) -> str:
        sign = "<=" if self.at_most else ">="
        verdict = "met" if self.met else "MISSED"
        return (
            f"{self.name:<64}{self.value:>10.2f} {self.unit:<6} target {sign} "
            f"{self.limit:g} {self.unit}: {verdict}"
        )


def _ms(t: Timing, attr: str = "median_s") -> float:
    return 1e3 * getattr(t, attr)


def run(
    demos: Sequence[Demonstration], options: Options, say: Callable[[str], None] = print
) -> dict[str, Any]:
    """Run the chosen parts; returns the figures (also printed through ``say``)."""
    report: dict[str, Any] = {
        "machine": {
            "cpus": os.cpu_count(),
            "python": sys.version.split()[0],
            "platform": platform.platform(),
        },
        "options": {k: list(v) if k == "parts" else v for k, v in asdict(options).items()},
    }
    targets: list[Target] = []
    with tempfile.TemporaryDirectory(prefix="affirl-bench-") as tmp:
        work = Path(tmp)
        if {"recognize", "throughput", "streaming", "replicas"} & set(options.parts):
            _prepare_store(work, say)
        if "recognize" in options.parts:
            report["recognize"], found = _recognize(demos, work, options, say)
            targets += found
        if "mln" in options.parts:
            report["mln"], found = _mln(demos, options, say)
            targets += found
        if "mln-learning" in options.parts:
            report["mln-learning"], found = _mln_learning(demos, options, say)
            targets += found
        if "training" in options.parts:
            report["training"], found = _training(demos, say)
            targets += found
        if "throughput" in options.parts:
            report["throughput"], found = _throughput(demos, work, options, say)
            targets += found
        if "streaming" in options.parts:
            report["streaming"], found = _streaming(demos, work, options, say)
            targets += found
        if "replicas" in options.parts:
            report["replicas"], found = _replicas(demos, work, options, say)
            targets += found
    say("\ntargets")
    for target in targets:
        say("  " + target.row())
    report["targets"] = [{**asdict(t), "met": t.met} for t in targets]
    return report


def _settings(store: Path, **overrides: Any) -> Settings:
    from service.api.settings import Settings

    return Settings(models=store, **overrides)


def _prepare_store(work: Path, say: Callable[[str], None]) -> None:
    """The default model (both levels) trained once into the benchmark's store."""
    from service.api.backend import Backend

    say("training the default model (symbolic and qualitative) into a temporary store ...")
    backend = Backend(_settings(work / "store"))
    backend.start(background=False)
    backend.close()


def _recognize(demos, work: Path, options: Options, say) -> tuple[dict, list[Target]]:
    from service.api.backend import Backend

    from . import recognition as rec

    payloads = {level: rec.bodies(demos, level) for level in rec.LEVEL_PART}
    # (state, MLN cache size, warm-up pass, rounds, levels). "first sight": a fresh process,
    # its MLN cache empty, every demonstration sent once (evidence that repeats within and
    # across demonstrations is answered from the cache as it fills); "cache off": every
    # query of every request inferred afresh.
    runs = [
        (WARM, None, True, options.rounds, list(rec.LEVEL_PART)),
        (FIRST_SIGHT, None, False, 1, ["qualitative"]),
        (CACHE_OFF, 0, False, options.cold_rounds, ["qualitative"]),
    ]
    timings: list[Timing] = []
    say("/recognize in-process ...")
    for state, cache, warm_up, rounds, levels in runs:
        settings = _settings(work / "store", **({} if cache is None else {"mln_cache": cache}))
        backend = Backend(settings)
        backend.start(background=False)
        try:
            timings += [
                rec.in_process(backend, level, payloads[level], rounds, state, warm_up)
                for level in levels
            ]
        finally:
            backend.close()
    say("/recognize over HTTP (affirl serve on loopback) ...")
    first_after_ready: Timing | None = None
    for state, cache, warm_up, rounds, levels in runs:
        env = {} if cache is None else {"AFFIRL_MLN_CACHE": str(cache)}
        server = rec.start_server(work / "store", work / "serve.log", env=env)
        try:
            sent = dict(payloads)
            if state == FIRST_SIGHT:
                # the first request a fresh server gets once /ready says ready: a
                # demonstration it has not seen, which the first-sight pass then leaves out
                *rest, first = payloads["qualitative"]
                first_after_ready = rec.over_http(
                    server, "qualitative", [first], 1, "the first after /ready", False
                )
                sent["qualitative"] = rest
            timings += [
                rec.over_http(server, level, sent[level], rounds, state, warm_up)
                for level in levels
            ]
        finally:
            server.stop()
    assert first_after_ready is not None
    timings.append(first_after_ready)
    for t in timings:
        say("  " + t.row())
    by_name = {t.name: t for t in timings}
    targets = []
    for level in rec.LEVEL_PART:
        warm_http = by_name[f"HTTP {level} ({WARM})"]
        targets += [
            Target(f"HTTP {level} warm p50", _ms(warm_http), 20, "ms"),
            Target(f"HTTP {level} warm p99", _ms(warm_http, "p99_s"), 100, "ms"),
        ]
    targets += [
        Target(
            "HTTP qualitative cold p50 (first sight)",
            _ms(by_name[f"HTTP qualitative ({FIRST_SIGHT})"]),
            60,
            "ms",
        ),
        Target("HTTP qualitative, the first after /ready", _ms(first_after_ready), 100, "ms"),
    ]
    overhead = {
        level: ratio(by_name[f"HTTP {level} ({WARM})"], by_name[f"in-process {level} ({WARM})"])
        for level in rec.LEVEL_PART
    }
    return {"timings": [t.as_dict() for t in timings], "http_over_in_process": overhead}, targets


def _mln(demos, options: Options, say) -> tuple[dict, list[Target]]:
    from service.advisor.reasoner import Reasoner

    from . import mln

    say("MLN queries (adapter cold and cached, naive pracmln) ...")
    advisor = Reasoner.load()
    segs = mln.segments(demos, options.segments)
    advice = mln.action_advice_costs(advisor, segs)
    cold, cached, naive = mln.action_query_costs(advisor, segs, options.naive_queries)
    for t in (*advice, cold, cached, naive):
        say("  " + t.row())
    ratios = {
        "naive / adapter cached": ratio(naive, cached),
        "naive / adapter cold": ratio(naive, cold),
        "adapter cold / adapter cached": ratio(cold, cached),
        "action advice cold / cached": ratio(*advice),
    }
    for name, value in ratios.items():
        say(f"  {name}: {value:,.0f}x")
    return (
        {"timings": [t.as_dict() for t in (*advice, cold, cached, naive)], "ratios": ratios},
        [
            Target(
                "cached MLN query vs naive pracmln",
                ratios["naive / adapter cached"],
                1000,
                "x",
                at_most=False,
            )
        ],
    )


def _mln_learning(demos, options: Options, say) -> tuple[dict, list[Target]]:
    from service.advisor.ontology import OntologyKB

    from . import mln

    say(
        f"MLN weight learning ({options.learning_demos} labelled demonstrations, "
        f"{options.learning_rounds} rounds each way) ..."
    )
    costs = mln.learning_costs(
        OntologyKB.load(), demos, options.learning_demos, options.learning_rounds
    )
    timings = [t for c in costs for t in (c.adapter, c.naive)]
    for t in timings:
        say("  " + t.row())
    ratios = {c.network: ratio(c.naive, c.adapter) for c in costs}
    for c in costs:
        say(
            f"  {c.network} network ({c.databases} databases): naive / adapter "
            f"{ratios[c.network]:,.1f}x, same weights: {'yes' if c.same_weights else 'NO'}"
        )
    return (
        {
            "timings": [t.as_dict() for t in timings],
            "naive_over_adapter": ratios,
            "same_weights": {c.network: c.same_weights for c in costs},
            "databases": {c.network: c.databases for c in costs},
        },
        [],
    )


def _training(demos, say) -> tuple[list[dict], list[Target]]:
    from .training import compare

    results = compare(demos, progress=lambda m: say(m))
    for r in results:
        say("  " + r.row())
    ours = results[0]
    return (
        [
            {
                "learner": r.learner,
                "training": r.training.as_dict(),
                "correct": r.correct,
                "n": r.n,
                "accuracy": r.correct / r.n,
            }
            for r in results
        ],
        [Target("training every intent on one person (MLIRL)", ours.training.median_s, 10, "s")],
    )


def _throughput(demos, work: Path, options: Options, say) -> tuple[dict, list[Target]]:
    from . import load
    from . import recognition as rec

    if not load.available():
        say("throughput: wrk is not installed (apt-get install wrk; make install does): skipped")
        return {"skipped": "wrk is not installed"}, []
    bodies = load.bodies(demos)
    say(
        f"throughput (wrk): {options.workers} workers, {options.clients} connections and one, "
        f"{options.seconds:g} s each; bodies: "
        + ", ".join(f"{level} {len(body) / 1e3:.1f} KB" for level, body in bodies.items())
        + " ..."
    )
    server = rec.start_server(work / "store", work / "throughput.log", workers=options.workers)
    try:
        rec.warm_up(server, list(bodies.values()), options.workers)
        runs = {
            (name, conns): load.run(server, name, path, body, conns, options.seconds)
            for name, path, body in [
                ("GET /health (the floor)", "/health", None),
                *((f"POST /recognize {lv}", "/recognize", bodies[lv]) for lv in bodies),
            ]
            for conns in (options.clients, 1)
        }
        rss = {f"worker {k + 1}": v / 1e6 for k, v in enumerate(server.peak_rss_bytes().values())}
    finally:
        server.stop()
    for run in runs.values():
        say("  " + run.row(runs["GET /health (the floor)", run.connections]))
    say("  peak RSS: " + ", ".join(f"{k} {v:.0f} MB" for k, v in rss.items()))
    targets = []
    for level, least, p50 in (("symbolic", 1000, 3), ("qualitative", 300, 8)):
        loaded = runs[f"POST /recognize {level}", options.clients]
        alone = runs[f"POST /recognize {level}", 1]
        targets += [
            Target(
                f"/recognize {level}, {options.clients} connections",
                loaded.requests_per_s,
                least,
                "req/s",
                at_most=False,
            ),
            Target(
                f"/recognize {level}, {options.clients} connections p99",
                1e3 * loaded.p99_s,
                50,
                "ms",
            ),
            Target(f"/recognize {level}, one connection p50", 1e3 * alone.p50_s, p50, "ms"),
        ]
    targets.append(Target("errors under load", sum(r.errors for r in runs.values()), 0, ""))
    targets += [Target(f"peak RSS, {name}", mb, 600, "MB") for name, mb in rss.items()]
    return {
        "generator": "wrk",
        "runs": [r.as_dict() for r in runs.values()],
        "over_the_floor": {
            f"{name}, {conns} connection(s)": r.requests_per_s
            / runs["GET /health (the floor)", conns].requests_per_s
            for (name, conns), r in runs.items()
        },
        "peak_rss_mb": rss,
    }, targets


def _streaming(demos, work: Path, options: Options, say) -> tuple[dict, list[Target]]:
    from service.api.backend import Backend

    from . import recognition as rec
    from . import streaming

    followed = [d for d in demos if d.relations]
    say(f"streams in chunks of {options.chunk} frames, in-process ...")
    backend = Backend(_settings(work / "store"))
    backend.start(background=False)
    try:
        timings = [streaming.in_process(backend, followed, options.chunk)]
    finally:
        backend.close()
    say("streams over HTTP (affirl serve on loopback, one keep-alive connection) ...")
    server = rec.start_server(work / "store", work / "streams.log")
    try:
        timings.append(streaming.over_http(server, followed, options.chunk))
    finally:
        server.stop()
    say(
        f"{options.streams} concurrent streams at {options.fps:g} frames/s on "
        f"{options.workers} workers, {options.seconds:g} s ..."
    )
    # every robot is one client here (one address, no key): the per-client bound is lifted
    env = {
        "AFFIRL_MAX_STREAMS": str(2 * options.streams),
        "AFFIRL_MAX_STREAMS_PER_CLIENT": str(2 * options.streams),
    }
    server = rec.start_server(
        work / "store", work / "streams-load.log", workers=options.workers, env=env
    )
    try:
        rec.warm_up(server, rec.bodies(followed, "qualitative"), options.workers)
        load = streaming.concurrent(
            server, followed, options.streams, options.fps, options.chunk, options.seconds
        )
    finally:
        server.stop()
    for t in timings:
        say("  " + t.row())
    for row in load.rows():
        say("  " + row)
    local, http = timings
    period_ms = 1e3 * options.chunk / options.fps
    targets = [
        Target(f"stream chunk ({options.chunk} frames) in-process p50", _ms(local), 5, "ms"),
        Target(
            f"stream chunk ({options.chunk} frames) in-process p99", _ms(local, "p99_s"), 50, "ms"
        ),
        Target(f"stream chunk ({options.chunk} frames) HTTP p50", _ms(http), 15, "ms"),
        Target(f"stream chunk ({options.chunk} frames) HTTP p99", _ms(http, "p99_s"), 50, "ms"),
        Target(
            f"{options.streams} streams at {options.fps:g} fps: worst lag",
            1e3 * load.worst_lag_s,
            period_ms,
            "ms",
        ),
        Target(f"{options.streams} streams: errors", load.errors, 0, ""),
        Target(f"{options.streams} streams: chunk p99", _ms(load.latency, "p99_s"), 100, "ms"),
    ]
    targets += [
        Target(f"peak RSS under streams, {name}", mb, 600, "MB")
        for name, mb in load.peak_rss_mb.items()
    ]
    concurrent = asdict(load) | {"latency": load.latency.as_dict()}
    return {"timings": [t.as_dict() for t in timings], "concurrent": concurrent}, targets


def _replicas(demos, work: Path, options: Options, say) -> tuple[dict, list[Target]]:
    from . import replicas

    figures = replicas.run(
        demos,
        work / "store",
        work,
        clients=options.clients,
        seconds=options.seconds,
        chunk=options.chunk,
        rounds=options.rounds,
        say=say,
    )
    say(f"  ({figures['note']})")
    targets = [
        Target(
            "PostgreSQL store's extra /recognize latency, p50",
            figures["recognize_extra_ms_p50"],
            2,
            "ms",
        ),
        Target(
            f"PostgreSQL store's extra stream chunk ({options.chunk} frames) latency, p50",
            figures["chunk_extra_ms_p50"],
            2,
            "ms",
        ),
    ]
    for spread in figures["spreads"]:
        what = f"{spread['what']}, {spread['replicas']} replica(s)"
        targets.append(Target(f"{what}: errors", spread["errors"], 0, ""))
        targets += [
            Target(f"peak RSS, {what}, {name}", mb, 600, "MB")
            for name, mb in spread["peak_rss_mb"].items()
        ]
    return figures, targets

"""``affirl bench``: the latency, MLN, training and throughput benchmarks."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from service.bench import PARTS


def add_bench(sub: Any) -> None:
    be = sub.add_parser(
        "bench",
        help="latency, MLN, training and throughput benchmarks on the bundled sample",
        description="Measures, side by side in one run on this machine: /recognize latency "
        "in-process and over HTTP against a real `affirl serve` (warm, and cold with "
        "the MLN cache off); MLN queries through the adapter cold and cached beside "
        "naive pracmln; MLN weight learning through the adapter beside "
        "pracmln's own MLN.learn; training every sample intent with MLIRL beside "
        "irl-maxent; "
        "throughput of several workers (measured by wrk, beside GET /health on the same "
        "server: the floor) at 16 connections and at one, with peak RSS; "
        "streams fed chunk by chunk in-process and over HTTP, and many at once at the "
        "camera's rate on several workers; 1, 2 and 3 replicas over one PostgreSQL. "
        "Prints a table with the targets and writes the figures as JSON.",
    )
    be.add_argument("--json", type=Path, metavar="OUT.json", help="write the figures here")
    be.add_argument(
        "--only",
        nargs="+",
        choices=PARTS,
        metavar="PART",
        help=f"run only these parts ({', '.join(PARTS)}; default: all)",
    )
    be.add_argument(
        "--rounds",
        type=int,
        default=5,
        help="warm passes over the sample demonstrations (default 5)",
    )
    be.add_argument(
        "--cold-rounds",
        type=int,
        default=1,
        help="cold passes (each request infers afresh; default 1)",
    )
    be.add_argument("--segments", type=int, default=40, help="segments for the MLN timings")
    be.add_argument(
        "--naive-queries",
        type=int,
        default=10,
        help="naive pracmln queries to time (seconds each; default 10)",
    )
    be.add_argument(
        "--learning-demos",
        type=int,
        default=4,
        help="labelled demonstrations whose databases the MLN learning timings "
        "learn from (default 4)",
    )
    be.add_argument(
        "--learning-rounds",
        type=int,
        default=3,
        help="times each network is learned each way (default 3)",
    )
    be.add_argument(
        "--seconds",
        type=float,
        default=20.0,
        help="duration of each throughput run and of the concurrent streams (20)",
    )
    be.add_argument(
        "--clients", type=int, default=16, help="concurrent connections of wrk's runs (16)"
    )
    be.add_argument("--workers", type=int, default=2, help="uvicorn workers (2)")
    be.add_argument(
        "--streams", type=int, default=500, help="concurrent streams (streaming part; 500)"
    )
    be.add_argument("--fps", type=float, default=30.0, help="frames/s of each stream (30)")
    be.add_argument("--chunk", type=int, default=30, help="frames per stream chunk (30)")
    be.set_defaults(func=cmd_bench)


def cmd_bench(args: argparse.Namespace) -> int:
    from service.bench import Options, run
    from service.data import SAMPLE_DEMOS
    from service.data.loaders import load_demonstrations

    options = Options(
        rounds=args.rounds,
        cold_rounds=args.cold_rounds,
        segments=args.segments,
        naive_queries=args.naive_queries,
        learning_demos=args.learning_demos,
        learning_rounds=args.learning_rounds,
        seconds=args.seconds,
        clients=args.clients,
        workers=args.workers,
        streams=args.streams,
        fps=args.fps,
        chunk=args.chunk,
        parts=args.only or PARTS,
    )
    report = run(load_demonstrations(SAMPLE_DEMOS).demonstrations, options)
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))
        print(f"wrote {args.json}")
    return 0

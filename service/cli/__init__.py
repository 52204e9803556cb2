"""``affirl``: the command line of affordance-irl, a module per group of commands:
:mod:`~service.cli.evaluation` (``evaluate``), :mod:`~service.cli.training` (``learn-mln``,
``train``), :mod:`~service.cli.data` (``trajectory``, ``synth``, and how the commands read
DATA), :mod:`~service.cli.convert` (``convert``), :mod:`~service.cli.bench` (``bench``),
:mod:`~service.cli.serving` (``serve``, ``openapi``), :mod:`~service.cli.recognition`
(``recognize``) and :mod:`~service.cli.replay` (``replay``). The top layer: it may use every
part of the system, and nothing imports it."""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from service.cli import (
    bench,
    convert,
    data,
    evaluation,
    recognition,
    replay,
    serving,
    training,
)

DESCRIPTION = """\
affordance-irl: recognise the intent behind a human-object demonstration.

A demonstration (demonstration/v1 JSON, or a CAD-120 annotation folder) goes through SCAE
(qualitative abstraction and segmentation), the Advisor (O-PrO ontology reasoned by HermiT,
MLN inference with pracmln) and an extended MLIRL agent whose per-intent reward weights over
object affordances rank the intents.
"""

#: The commands, in the order ``affirl --help`` lists them.
COMMANDS = (
    evaluation.add_evaluate,
    training.add_learn_mln,
    data.add_trajectory,
    data.add_synth,
    convert.add_convert,
    bench.add_bench,
    serving.add_serve,
    recognition.add_recognize,
    training.add_train,
    replay.add_replay,
    serving.add_openapi,
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="affirl", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from service.runtime import single_threaded_blas

    single_threaded_blas()
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    # MLIRL reports a Boltzmann backup that stopped short of its tolerance; the fit goes on
    # from the last iterate, and a terminal full of them helps nobody.
    from irl.solver import ValueIterationWarning

    warnings.filterwarnings("ignore", category=ValueIterationWarning)
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

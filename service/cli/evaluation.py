"""``affirl evaluate``: intent recognition accuracy across people, beside the baselines."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from service.cli.data import add_data_argument, load_data
from service.domain import LEVELS, METHODS
from service.worlds import load_world


def add_evaluate(sub: Any) -> None:
    ev = sub.add_parser(
        "evaluate",
        help="intent recognition accuracy across people",
        description="Train per-intent rewards on all subjects but one, test on "
        "that one (loso), for every subject; or learn from TRAIN "
        "and test on DATA (--train). Prints each fold beside the "
        "plain nearest-neighbour baseline of the level on the same "
        "folds (label bags at the symbolic level, relation "
        "statistics by object type below it).",
    )
    add_data_argument(ev)
    ev.add_argument(
        "--train",
        type=Path,
        metavar="TRAIN",
        help="learn from these demonstrations (a folder of demonstration/v1 files "
        "or a CAD-120 annotation root; the MLN too below the symbolic level) "
        "and test on DATA, instead of cross-validating DATA",
    )
    ev.add_argument(
        "--protocol",
        choices=["loso", "lodo"],
        default="loso",
        help="leave one subject out (falls back to lodo for a single subject) or "
        "leave one demonstration out",
    )
    ev.add_argument(
        "--level",
        choices=LEVELS,
        default="symbolic",
        help="symbolic: labelled segments; qualitative: per-frame relations only; "
        "metric: positions only",
    )
    ev.add_argument(
        "--method",
        choices=[*METHODS, "both", "nn"],
        default="likelihood",
        help="ranking: posterior under each intent's policy, or the paper's AHP; both: one "
        "after the other (--json then writes an object with one result per method); nn is a "
        "baseline (1-nearest-neighbour over label sequences)",
    )
    ev.add_argument("--json", type=Path, metavar="OUT.json", help="write the results here")
    ev.add_argument(
        "--plots",
        type=Path,
        metavar="DIR",
        help="write reward-weight, intent-score and confusion PNGs here",
    )
    ev.add_argument(
        "--mln-folds",
        type=int,
        default=5,
        help="under lodo, learn the MLN this many times, each on the other groups",
    )
    ev.add_argument(
        "--cross-fit",
        action="store_true",
        help="below the symbolic level, infer each training demonstration with an "
        "MLN that did not see its labels either (an MLN per pair of folds)",
    )
    ev.add_argument(
        "--no-contact-events",
        action="store_true",
        help="below the symbolic level, reward affordances only, not also the "
        "events SCAE observes (contacts between objects made, broken and at "
        "the end; a hand's grasp and release; an object raised to the head)",
    )
    ev.add_argument(
        "--jobs",
        type=int,
        metavar="N",
        help="below the symbolic level, learn N folds' MLNs at once, each in its own "
        "process (default: one per CPU; 1: one after the other)",
    )
    ev.add_argument(
        "--early",
        action="store_true",
        help="also rank every test demonstration after 10%%, 25%%, 50%% and 75%% of its "
        "frames (of its segments at the symbolic level): accuracy at each and the median "
        "fraction at which the top intent becomes right and stays right (JSON 'early', "
        "--plots LEVEL_METHOD_early.png); below the symbolic level it infers each part again",
    )
    ev.add_argument(
        "--open-set",
        action="store_true",
        help="also leave each intent out of training in turn, in every fold, and report the "
        "share of its demonstrations answered 'none of these' beside the accuracy on the "
        "other intents with and without that answer (JSON 'open_set'); trains a model per "
        "intent and fold, so it takes about as many times longer",
    )
    ev.add_argument(
        "--discriminative",
        type=float,
        metavar="RIDGE",
        help="refine the intents' MLIRL weights jointly, so that each training "
        "demonstration's own intent ranks it first, with this ridge towards the MLIRL weights "
        "(e.g. 1.0); about ten times slower to train",
    )
    ev.add_argument(
        "--swap-objects",
        action="store_true",
        help="also rank each test demonstration with its objects' types swapped for others "
        "that O-PrO says offer the same affordances (a book for a plate, a medicine box for "
        "a cereal box), types its intent's training demonstrations did not use where there "
        "are such: how many answers stay right (JSON 'swapped')",
    )
    ev.add_argument("--quiet", action="store_true", help="no progress bars")
    ev.set_defaults(func=cmd_evaluate)


def _is_synthetic(path: Path) -> bool:
    return any((p / "SYNTHETIC.md").exists() for p in (path, *path.parents))


def cmd_evaluate(args: argparse.Namespace) -> int:
    from service.evaluation import evaluate
    from service.evaluation.options import EvaluationOptions
    from service.evaluation.summary import write_json

    methods = list(METHODS) if args.method == "both" else [args.method]
    if (args.no_contact_events or args.discriminative) and args.method == "nn":
        raise SystemExit(
            "error: --no-contact-events and --discriminative change the reward; the nn "
            "baseline has none (use --method likelihood or ahp)"
        )
    report = load_data(args.data, args.strict, args.world)
    world = load_world(report.world)
    train = load_data(args.train, args.strict, world).demonstrations if args.train else None
    synthetic = _is_synthetic(args.data) or bool(args.train and _is_synthetic(args.train))
    results = []
    for method in methods:
        recognizer = None
        if args.no_contact_events or args.discriminative:
            from functools import partial

            from service.episodes import FeatureSpace
            from service.recognizer import IntentRecognizer

            recognizer = partial(
                IntentRecognizer,
                method=method,
                features=FeatureSpace(world=world, events=()) if args.no_contact_events else None,
                discriminative=args.discriminative,
                world=world.name,
            )
        try:
            options = EvaluationOptions(
                protocol=args.protocol,
                level=args.level,
                method=method,
                mln_folds=args.mln_folds,
                recognizer=recognizer,
                progress=not args.quiet,
                synthetic=synthetic,
                cross_fit=args.cross_fit,
                jobs=args.jobs,
                early=args.early,
                open_set=args.open_set,
                swap_objects=args.swap_objects,
                world=world,
            )
            result = evaluate(report.demonstrations, options, train=train)
        except ValueError as exc:
            raise SystemExit(f"error: {exc}") from None
        print(result.table())
        results.append(result)
        if args.plots:
            from service.plots import evaluation_plots

            for path in evaluation_plots(result, args.plots):
                print(f"wrote {path}")
    if args.json:
        if len(results) == 1:
            write_json(results[0], args.json)
        else:
            args.json.write_text(json.dumps({r.method: r.to_json() for r in results}, indent=2))
        print(f"wrote {args.json}")
    return 0

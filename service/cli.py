"""``affirl``: the command line of affordance-irl."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from service.api.cli_commands import load_data
from service.bench import PARTS
from service.domain import LEVELS, METHODS

DESCRIPTION = """\
affordance-irl: recognise the intent behind a human-object demonstration.

A demonstration (demonstration/v1 JSON, or a CAD-120 annotation folder) goes through SCAE
(qualitative abstraction and segmentation), the Advisor (O-PrO ontology reasoned by HermiT,
MLN inference with pracmln) and an extended MLIRL agent whose per-intent reward weights over
object affordances rank the intents.
"""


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
    report = load_data(args.data, args.strict)
    train = load_data(args.train, args.strict).demonstrations if args.train else None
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
                features=FeatureSpace(events=()) if args.no_contact_events else None,
                discriminative=args.discriminative,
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


def cmd_learn_mln(args: argparse.Namespace) -> int:
    from functools import partial

    from mln_rules import RULES_DIR
    from service.advisor.advisor import unoffered_labels
    from service.advisor.mln.evidence import object_properties
    from service.advisor.mln.from_demonstrations import learn
    from service.advisor.ontology import OntologyKB

    if args.out.resolve() == RULES_DIR.resolve():
        raise ValueError(
            f"--out {args.out} is the package's mln_rules/, whose weights the service uses: "
            "write to another folder (AFFIRL_RULES_DIR or affirl serve --rules-dir use it)"
        )
    report = load_data(args.data, args.strict)
    ontology = OntologyKB.load(args.owl)
    for problem in unoffered_labels(report.demonstrations, ontology):
        print(f"warning: {problem}", file=sys.stderr)
    written = learn(report.demonstrations, partial(object_properties, ontology), args.out)
    for name, path in written.items():
        print(f"wrote {name} network: {path}")
    return 0


def cmd_trajectory(args: argparse.Namespace) -> int:
    from service.advisor.advisor import Advisor
    from service.data.json_files import repair_issues
    from service.demonstration import Demonstration
    from service.scae.engine import SCAE

    text = args.file.read_text()
    demo = Demonstration.model_validate_json(text)
    for issue in repair_issues(args.file, text, demo):  # e.g. a resolved boundary glitch
        print(f"warning: {issue}", file=sys.stderr)
    level = args.level or SCAE.best_level(demo)
    advisor = None if level == "symbolic" else Advisor.load(extra_owl=args.owl)
    trajectory = SCAE(advisor).trajectory(demo, level)
    if args.json:
        print(json.dumps(trajectory.to_dict(), indent=2, default=str))
        return 0
    print(f"{demo.id}: {len(trajectory.steps)} steps at the {level} level")
    for step in trajectory.steps:
        affordances = ", ".join(f"{o}={a}" for o, a in step.affordances.items())
        print(f"  {step.start:>5}-{step.end:<5} {step.action:<10} {affordances}  ({step.source})")
    return 0


def cmd_synth(args: argparse.Namespace) -> int:
    from service.data.synth import generate

    files = generate(
        args.out,
        subjects=args.subjects,
        videos_per_intent=args.videos_per_intent,
        seed=args.seed,
        left_handed=args.left_handed,
    )
    print(
        f"wrote {len(files)} SYNTHETIC files under {args.out} (seed {args.seed}); "
        "never mix them with results on real data"
    )
    return 0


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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="affirl", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def data_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "data",
            type=Path,
            metavar="DATA",
            help="a folder of demonstration/v1 JSON files (searched recursively), "
            "a CAD-120 annotation root (SubjectN_annotations folders), or a "
            "folder with both (each video's parts joined by its id)",
        )
        p.add_argument(
            "--strict",
            action="store_true",
            help="stop at the first malformed file instead of reporting and skipping",
        )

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
    data_arg(ev)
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

    lm = sub.add_parser(
        "learn-mln",
        help="learn the MLN weights from labelled segments",
        description="Learn action.learned.mln and affordance.learned.mln with "
        "pracmln from demonstrations that carry both segments and "
        "relations.",
    )
    data_arg(lm)
    lm.add_argument(
        "--out",
        type=Path,
        required=True,
        help="output folder (required, and never the package's mln_rules/, whose weights the "
        "service uses); then AFFIRL_RULES_DIR=DIR affirl serve (or --rules-dir DIR) uses them",
    )
    lm.add_argument(
        "--owl",
        type=Path,
        action="append",
        default=[],
        help="an extra OWL file with more object types (repeatable)",
    )
    lm.set_defaults(func=cmd_learn_mln)

    tr = sub.add_parser(
        "trajectory",
        help="show the symbolic trajectory of a demonstration",
        description="What SCAE and the Advisor make of one demonstration/v1 file: its "
        "symbolic states (frames, base action, each object's affordance, from the labels "
        "at the symbolic level or inferred by the MLN below it), without a service or a "
        "model. Below the symbolic level HermiT reasons the ontology first (a Java runtime).",
    )
    tr.add_argument("file", type=Path, help="a demonstration/v1 JSON file")
    tr.add_argument("--level", choices=LEVELS, help="default: the most abstract one present")
    tr.add_argument(
        "--owl",
        type=Path,
        action="append",
        default=[],
        help="an extra OWL file with more object types (repeatable)",
    )
    tr.add_argument("--json", action="store_true", help="print JSON")
    tr.set_defaults(func=cmd_trajectory)

    sy = sub.add_parser(
        "synth",
        help="generate SYNTHETIC demonstrations (CAD-120 layout)",
        description="Synthetic skeletons and object tracks following each "
        "intent's sub-activity script; labelled synthetic.",
    )
    sy.add_argument("out", type=Path, help="output folder (new or already synthetic)")
    sy.add_argument(
        "--subjects",
        nargs="+",
        default=["Synth1", "Synth2"],
        metavar="NAME",
        help="the synthetic people, one folder of videos each (default: Synth1 Synth2)",
    )
    sy.add_argument(
        "--left-handed",
        nargs="*",
        default=["Synth2"],
        metavar="NAME",
        help="which of them act with the left hand (default: Synth2; none: the flag alone)",
    )
    sy.add_argument(
        "--videos-per-intent",
        type=int,
        default=3,
        metavar="N",
        help="videos of each intent per person (default: 3)",
    )
    sy.add_argument(
        "--seed",
        type=int,
        default=0,
        help="random seed: the same arguments write the same bytes (default: 0)",
    )
    sy.set_defaults(func=cmd_synth)

    be = sub.add_parser(
        "bench",
        help="latency, MLN, training and throughput benchmarks on the bundled sample",
        description="Measures, side by side in one run on this machine: /recognize latency "
        "in-process and over HTTP against a real `affirl serve` (warm, and cold with "
        "the MLN cache off); MLN queries through the adapter cold and cached beside "
        "naive pracmln; MLN weight learning through the adapter beside "
        "pracmln's own MLN.learn; training every sample intent with MLIRL beside "
        "irl-maxent; "
        "throughput of several workers under concurrent clients with peak RSS; "
        "streams fed chunk by chunk in-process and over HTTP, and many at once at the "
        "camera's rate on several workers. "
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
    be.add_argument("--seconds", type=float, default=20.0, help="throughput duration (20)")
    be.add_argument("--clients", type=int, default=32, help="concurrent clients (32)")
    be.add_argument("--workers", type=int, default=2, help="uvicorn workers (2)")
    be.add_argument(
        "--streams", type=int, default=100, help="concurrent streams (streaming part; 100)"
    )
    be.add_argument("--fps", type=float, default=30.0, help="frames/s of each stream (30)")
    be.add_argument("--chunk", type=int, default=30, help="frames per stream chunk (30)")
    be.set_defaults(func=cmd_bench)

    from service.api.cli_commands import register

    register(sub)  # serve, recognize, train, openapi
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


if __name__ == "__main__":
    sys.exit(main())

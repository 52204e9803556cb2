"""The demonstrations: how the commands read DATA (:func:`add_data_argument`,
:func:`load_data`), ``affirl trajectory`` (what SCAE and the Advisor make of one) and
``affirl synth`` (synthetic ones)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from service.domain import LEVELS
from service.worlds import World, WorldError, bundled_worlds, load_world


def add_world_argument(p: argparse.ArgumentParser, what: str) -> None:
    """--world NAME|DIR, as every command that reads demonstrations or serves models takes it."""
    p.add_argument(
        "--world",
        metavar="NAME|DIR",
        help=f"{what}: a bundled world by name ({', '.join(bundled_worlds())}) or a folder "
        "with a world.toml (docs/worlds.md)",
    )


def add_data_argument(p: argparse.ArgumentParser) -> None:
    """DATA, --world and --strict, as the commands that read demonstrations take them."""
    p.add_argument(
        "data",
        type=Path,
        metavar="DATA",
        help="a folder of demonstration/v1 JSON files (searched recursively), "
        "a CAD-120 annotation root (SubjectN_annotations folders), or a "
        "folder with both (each video's parts joined by its id), or Breakfast label files "
        "(groundTruth frame labels or segmentation_coarse 'start-end label' lines)",
    )
    add_world_argument(
        p,
        "the world the demonstrations are of (default: the one their layout says, Breakfast "
        "label files breakfast's, else cad120)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="stop at the first malformed file instead of reporting and skipping",
    )


def load_data(path: Path, strict: bool, world: str | Path | World | None = None) -> Any:
    """The demonstrations under ``path`` (a LoadReport) read in ``world`` (default: the one
    their layout says), its problems printed as warnings."""
    from service.data.loaders import detect_and_load

    try:
        of = load_world(world) if world is not None else None
    except WorldError as exc:
        raise SystemExit(f"error: --world: {exc}") from None
    report = detect_and_load(path, strict=strict, world=of)
    for issue in report.issues:
        print(f"warning: {issue}", file=sys.stderr)
    if not report.demonstrations:
        raise SystemExit(f"error: no demonstration could be loaded from {path}")
    return report


def add_trajectory(sub: Any) -> None:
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


def cmd_trajectory(args: argparse.Namespace) -> int:
    from service.advisor.in_process import InProcessAdvisor
    from service.data.json_files import repair_issues
    from service.demonstration import Demonstration
    from service.scae.engine import SCAE

    text = args.file.read_text()
    demo = Demonstration.model_validate_json(text)
    for issue in repair_issues(args.file, text, demo):  # e.g. a resolved boundary glitch
        print(f"warning: {issue}", file=sys.stderr)
    level = args.level or SCAE.best_level(demo)
    advisor = None if level == "symbolic" else InProcessAdvisor.load(extra_owl=args.owl)
    trajectory = SCAE(advisor).trajectory(demo, level)
    if args.json:
        print(json.dumps(trajectory.to_dict(), indent=2, default=str))
        return 0
    print(f"{demo.id}: {len(trajectory.steps)} steps at the {level} level")
    for step in trajectory.steps:
        affordances = ", ".join(f"{o}={a}" for o, a in step.affordances.items())
        print(f"  {step.start:>5}-{step.end:<5} {step.action:<10} {affordances}  ({step.source})")
    return 0


def add_synth(sub: Any) -> None:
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

"""``affirl train`` (an intent model into the model store the service serves) and
``affirl learn-mln`` (the MLN weights from labelled segments)."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

from service.cli.data import add_data_argument, add_world_argument, load_data
from service.domain import LEVELS, METHODS, MODEL_ID_PATTERN
from service.worlds import bundled_worlds, load_world, spec_of


def add_train(sub: Any) -> None:
    tn = sub.add_parser(
        "train",
        help="train an intent model into the model store the service serves",
        description="Learn an intent model from DATA, as POST /models does (the same "
        "checks, training and atomic store write, without the request body's size limit), "
        "and store it as NAME in the model store (--models) that `affirl serve --models DIR` "
        'serves: then POST /recognize with "model": NAME, or `affirl recognize FILE '
        "--model NAME --models DIR`. Below the symbolic level the training trajectories are "
        "inferred by SCAE and the service's learned MLNs (--rules-dir), as at recognition "
        "time, or with MLNs learned from DATA and stored in the model (--learn-mln). The "
        "stored model records its training data's SHA-256 (training.data_sha256 in GET "
        "/models/NAME) and, with --evaluate, each level's cross-validated accuracy "
        "(training.evaluation).",
    )
    tn.add_argument(
        "data",
        type=Path,
        metavar="DATA",
        help="a folder of demonstration/v1 JSON files (searched recursively), a CAD-120 "
        "annotation root (SubjectN_annotations folders), or a folder with both",
    )
    tn.add_argument(
        "--name",
        required=True,
        help="the model's id: 1 to 64 letters, digits, '_', '.' or '-', starting with a "
        "letter or digit; 'default' is reserved",
    )
    tn.add_argument(
        "--models",
        type=Path,
        metavar="DIR",
        help="model store directory (AFFIRL_MODELS; default ~/.local/share/affordance-irl/models)",
    )
    tn.add_argument(
        "--levels",
        type=_levels,
        metavar="LEVELS",
        help=f"comma-separated levels to train, of {','.join(LEVELS)} (default: every "
        "level the demonstrations carry)",
    )
    tn.add_argument(
        "--method",
        choices=METHODS,
        default="ahp",
        help="the model's default ranking method (default: ahp)",
    )
    tn.add_argument("--description", default="", help="a description stored with the model")
    tn.add_argument(
        "--no-contact-events",
        action="store_true",
        help="below the symbolic level, reward affordances only, not also the events SCAE observes",
    )
    tn.add_argument(
        "--replace", action="store_true", help="replace a stored model with the same NAME"
    )
    tn.add_argument(
        "--evaluate",
        action="store_true",
        help="also cross-validate each level as `affirl evaluate` does (leave one subject "
        "out; leave one demonstration out when DATA has a single subject) and store the "
        "accuracy with the model; below the symbolic level this learns an MLN per fold",
    )
    tn.add_argument(
        "--learn-mln",
        action="store_true",
        help="below the symbolic level, first learn the MLN weights from DATA's labelled "
        "segments (as `affirl learn-mln` does, in a process of its own), infer the "
        "training trajectories with them and store them in the model: the service then "
        "recognises with the model's own MLNs, whatever --rules-dir it serves with",
    )
    tn.add_argument(
        "--rules-dir",
        type=Path,
        metavar="DIR",
        help="folder of the learned MLNs (AFFIRL_RULES_DIR; default: the world's rules/): "
        "the one the service will serve with",
    )
    tn.add_argument(
        "--strict",
        action="store_true",
        help="stop at the first malformed file instead of reporting and skipping",
    )
    add_world_argument(
        tn,
        "the world the demonstrations are of, which the model records (default: the one their "
        "layout says, Breakfast label files breakfast's, else cad120)",
    )
    tn.add_argument("--quiet", action="store_true", help="no progress bars")
    tn.set_defaults(func=cmd_train)


def _levels(text: str) -> list[str]:
    levels = [v.strip() for v in text.split(",") if v.strip()]
    unknown = [v for v in levels if v not in LEVELS]
    if unknown or not levels:
        raise argparse.ArgumentTypeError(
            f"unknown levels {', '.join(unknown) or repr(text)}; use some of {', '.join(LEVELS)}"
        )
    return levels


def cmd_train(args: argparse.Namespace) -> int:
    from pydantic import ValidationError
    from tqdm import tqdm

    from service.api import schemas
    from service.api.backend import advisor_from
    from service.api.problems import Problem
    from service.api.services.context import ADVISOR_WAIT, ServiceContext
    from service.api.services.training import TrainingService
    from service.api.settings import Settings
    from service.runtime import single_threaded_blas

    if not re.match(MODEL_ID_PATTERN, args.name):
        print(
            f"error: --name {args.name!r} is not a model id: 1 to 64 letters, digits, "
            "'_', '.' or '-', starting with a letter or digit",
            file=sys.stderr,
        )
        return 2
    report = load_data(args.data, args.strict, args.world)
    try:
        request = schemas.TrainRequest(
            id=args.name,
            world=report.world,
            demonstrations=list(report.demonstrations),
            levels=args.levels,
            description=args.description,
            method=args.method,
            contact_events=not args.no_contact_events,
            replace=args.replace,
            learn_mln=args.learn_mln,
        )
    except ValidationError as exc:
        for err in exc.errors(include_url=False):
            where = ".".join(map(str, err["loc"]))
            print(f"error: {where}: {err['msg']}", file=sys.stderr)
        return 2
    # no default model: this process only trains the one asked for
    settings = Settings.from_env(
        models=args.models, rules_dir=args.rules_dir, default_levels="none"
    )
    world = load_world(report.world)
    if world not in map(load_world, settings.worlds):  # served for this training
        settings = settings.model_copy(update={"worlds": (*settings.worlds, spec_of(world))})
    # the checks and the training of POST /models, with no server: no default model, no
    # HTTP, the store and the Advisor of the settings
    advisor = advisor_from(settings)
    context = ServiceContext(settings, advisor)
    training = TrainingService(context)

    def say(message: str) -> None:
        tqdm.write(message, file=sys.stderr)

    def bar(demos: Any, what: str) -> Any:
        return tqdm(demos, desc=what, unit="demo", disable=args.quiet, file=sys.stderr)

    try:
        single_threaded_blas()
        context.open()
        # every served world's Advisor (the data's world may be another than the first's)
        for each in context.advisors.values():
            each.start()
        for each in context.advisors.values():
            each.wait(ADVISOR_WAIT)  # the checks read the objects' O-PrO classes
        levels = training.prepare(request, remedy="--replace replaces it")
        say(
            f"training model {args.name!r} ({', '.join(levels)}) from "
            f"{len(request.demonstrations)} demonstrations in {args.data}"
        )
        result = training.train(
            request,
            levels,
            say,
            track=bar if not args.quiet else None,
            evaluate=args.evaluate,
        )
    except Problem as exc:
        print(f"error ({exc.status}): {exc.detail}", file=sys.stderr)
        for err in exc.extensions.get("errors") or []:
            print(f"  {err['field']}: {err['reason']}", file=sys.stderr)
        return 1
    finally:
        context.close()
        for each in context.advisors.values():
            each.close()
    print(
        f"stored model {result['model']} ({', '.join(result['levels'])}; intents "
        f"{', '.join(result['intents'])}) in {settings.models}"
    )
    for level, ev in result.get("evaluation", {}).items():
        if ev["protocol"] is None:
            print(f"  {level}: not cross-validated: {ev['error']}")
            continue
        fallback = (
            f"; {ev['requested']} requested, {ev['protocol']} used: DATA has a single subject"
            if ev["protocol"] != ev["requested"]
            else ""
        )
        print(
            f"  {level}: {ev['accuracy']:.1%} of {ev['n']} correct under {ev['protocol']} "
            f"({ev['method']}; baseline {ev['baseline']['accuracy']:.1%}{fallback})"
        )
    # a world read from a folder is served only by a service given that folder: without it,
    # the service would list the model as refused (unknown world)
    spec = spec_of(world)
    served = "" if spec in bundled_worlds() else f"AFFIRL_WORLDS=cad120,{spec} "
    print(
        f"serve it: {served}affirl serve --models {settings.models}, then POST /recognize with "
        f'"model": "{result["model"]}"'
    )
    return 0


def add_learn_mln(sub: Any) -> None:
    lm = sub.add_parser(
        "learn-mln",
        help="learn the MLN weights from labelled segments",
        description="Learn action.learned.mln and affordance.learned.mln with "
        "pracmln from demonstrations that carry both segments and "
        "relations.",
    )
    add_data_argument(lm)
    lm.add_argument(
        "--out",
        type=Path,
        required=True,
        help="output folder (required, and never a bundled world's rules/, whose weights the "
        "service uses); then AFFIRL_RULES_DIR=DIR affirl serve (or --rules-dir DIR) uses "
        "them, or a world of your own keeps them in its rules/ (docs/worlds.md)",
    )
    lm.add_argument(
        "--owl",
        type=Path,
        action="append",
        default=[],
        help="an extra OWL file with more object types (repeatable)",
    )
    lm.set_defaults(func=cmd_learn_mln)


def cmd_learn_mln(args: argparse.Namespace) -> int:
    from functools import partial

    from service.advisor.mln.evidence import object_properties
    from service.advisor.mln.from_demonstrations import learn
    from service.advisor.ontology import OntologyKB
    from service.advisor.reasoner import unoffered_labels

    shipped = {load_world(w).rules_dir.resolve() for w in bundled_worlds()}
    if args.out.resolve() in shipped:
        raise ValueError(
            f"--out {args.out} is a bundled world's rules/, whose weights the service uses: "
            "write to another folder (AFFIRL_RULES_DIR or affirl serve --rules-dir use it)"
        )
    report = load_data(args.data, args.strict, args.world)
    world = load_world(report.world)
    ontology = OntologyKB.load(args.owl, world=world)
    for problem in unoffered_labels(report.demonstrations, ontology):
        print(f"warning: {problem}", file=sys.stderr)
    written = learn(
        report.demonstrations, partial(object_properties, ontology), args.out, world=world
    )
    for name, path in written.items():
        print(f"wrote {name} network: {path}")
    return 0

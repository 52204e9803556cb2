"""The service's commands of the ``affirl`` CLI: ``serve``, ``recognize``, ``train``,
``openapi``.

``service/cli.py`` calls :func:`register` on its subparsers; this module also runs on its
own (``python -m service.api.cli_commands serve ...``), which the integration tests use.
Every option falls back to its ``AFFIRL_*`` environment variable, then to the default.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import re
import sys
from pathlib import Path
from typing import Any

from service.cli.replay import add_replay_parser, certainty
from service.domain import LEVELS, METHODS, MODEL_ID_PATTERN

LOG_LEVELS = ("critical", "error", "warning", "info", "debug")


def register(subparsers: Any) -> None:
    """Add ``serve``, ``recognize``, ``replay``, ``train`` and ``openapi`` to an argparse
    subparsers object."""
    sv = subparsers.add_parser(
        "serve",
        help="run the HTTP service (FastAPI on uvicorn)",
        description="Serve the affirl API. The default model is trained from the bundled "
        "sample on first start and loaded from the model store afterwards; "
        "/health answers at once, /ready when the Advisor and the default model "
        "are there. Interactive docs at /docs.",
    )
    sv.add_argument("--host", help="interface (AFFIRL_HOST; default 127.0.0.1)")
    sv.add_argument("--port", type=int, help="port (AFFIRL_PORT; default 8000)")
    sv.add_argument(
        "--workers",
        type=int,
        help="uvicorn worker processes sharing the store (AFFIRL_WORKERS; default 1)",
    )
    sv.add_argument(
        "--models",
        type=Path,
        metavar="DIR",
        help="model store directory (AFFIRL_MODELS; default ~/.local/share/affordance-irl/models)",
    )
    sv.add_argument(
        "--advisor-url",
        metavar="URL",
        help="use the Advisor of another affirl service (AFFIRL_ADVISOR_URL; default: in-process)",
    )
    sv.add_argument(
        "--default-levels",
        metavar="LEVELS",
        help="comma-separated levels of the default model, or 'none' "
        "(AFFIRL_DEFAULT_LEVELS; default symbolic,qualitative)",
    )
    sv.add_argument(
        "--rules-dir",
        type=Path,
        metavar="DIR",
        help="folder of the learned MLNs (AFFIRL_RULES_DIR; default mln_rules/)",
    )
    sv.add_argument(
        "--log-level", choices=LOG_LEVELS, default="info", help="uvicorn's (default: info)"
    )
    sv.set_defaults(func=cmd_serve)

    rc = subparsers.add_parser(
        "recognize",
        help="recognise the intent of a demonstration/v1 file",
        description="Rank the intents of a demonstration, in this process or through a "
        "running service (--server).",
    )
    rc.add_argument("file", type=Path, help="a demonstration/v1 JSON file")
    rc.add_argument(
        "--server",
        metavar="URL",
        help="base URL of an affirl service (AFFIRL_SERVER); default: in-process",
    )
    rc.add_argument("--model", help="intent model id (default: default)")
    rc.add_argument("--method", choices=METHODS, help="default: the model's")
    rc.add_argument("--level", choices=LEVELS, help="default: the most abstract present")
    rc.add_argument(
        "--models", type=Path, metavar="DIR", help="in-process: the model store (AFFIRL_MODELS)"
    )
    rc.add_argument("--api-key", help="X-API-Key for a keyed server (AFFIRL_READ_KEY)")
    rc.add_argument("--timeout", type=float, default=120.0, help="HTTP timeout in seconds")
    rc.add_argument("--json", action="store_true", help="print the whole answer as JSON")
    rc.set_defaults(func=cmd_recognize)

    tn = subparsers.add_parser(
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
        help="folder of the learned MLNs (AFFIRL_RULES_DIR; default mln_rules/): "
        "the one the service will serve with",
    )
    tn.add_argument(
        "--strict",
        action="store_true",
        help="stop at the first malformed file instead of reporting and skipping",
    )
    tn.add_argument("--quiet", action="store_true", help="no progress bars")
    tn.set_defaults(func=cmd_train)

    add_replay_parser(subparsers)

    oa = subparsers.add_parser(
        "openapi",
        help="print the OpenAPI document of the service",
        description="The OpenAPI 3 document the clients are generated from.",
    )
    oa.add_argument("--out", type=Path, metavar="FILE", help="write it here (default: stdout)")
    oa.add_argument(
        "--demonstration-schema",
        action="store_true",
        help="print the JSON Schema of demonstration/v1 instead (served at "
        "/schemas/demonstration-v1.json)",
    )
    oa.set_defaults(func=cmd_openapi)


# --------------------------------------------------------------------------------------------
# serve


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from service.api.settings import Settings

    settings = Settings.from_env(
        host=args.host,
        port=args.port,
        workers=args.workers,
        models=args.models,
        advisor_url=args.advisor_url,
        default_levels=args.default_levels,
        rules_dir=args.rules_dir,
    )
    logging.basicConfig(
        level=args.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s"
    )
    print(
        f"affirl: serving on http://{settings.host}:{settings.port} (docs at /docs), "
        f"models in {settings.models}, Advisor {settings.advisor_url or 'in-process'}",
        file=sys.stderr,
        flush=True,
    )
    from service.api.connections import protocol

    # uvicorn's own keep-alive timeout (5 s) closes idle connections between requests; the
    # protocol adds the deadline for headers it does not have.
    server = {
        "host": settings.host,
        "port": settings.port,
        "log_level": args.log_level,
        "http": protocol(settings.header_timeout),
    }
    if settings.workers == 1:
        from service.api.app import create_app

        uvicorn.run(create_app(settings), **server)
    else:
        # Worker processes import the app themselves and rebuild the settings from the
        # environment, so the command-line values travel there.
        os.environ.update(settings.to_env())
        uvicorn.run(
            "service.api.app:create_app_from_env", factory=True, workers=settings.workers, **server
        )
    return 0


# --------------------------------------------------------------------------------------------
# recognize


def cmd_recognize(args: argparse.Namespace) -> int:
    try:
        document = json.loads(args.file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        print(f"error: cannot read {args.file}: {exc}", file=sys.stderr)
        return 2
    options = {
        k: v
        for k, v in (("model", args.model), ("method", args.method), ("level", args.level))
        if v
    }
    server = args.server or os.environ.get("AFFIRL_SERVER")
    status, answer = (
        _recognize_remote(server, document, options, args)
        if server
        else _recognize_local(document, options, args)
    )
    if status != 200:
        print(f"error ({status}): {answer.get('detail', answer)}", file=sys.stderr)
        for err in answer.get("errors") or []:
            print(f"  {err['field']}: {err['reason']}", file=sys.stderr)
        return 1
    for warning in answer.get("warnings") or []:  # what the service repaired in the input
        print(f"warning: {args.file}: {warning}", file=sys.stderr)
    print(json.dumps(answer, indent=2) if args.json else _table(answer))
    return 0


def _recognize_remote(
    server: str, document: Any, options: dict[str, str], args: argparse.Namespace
) -> tuple[int, dict]:
    """The file sent as it is (the bare form, options in the query), so the service's faults
    are at the file's paths."""
    import httpx

    key = args.api_key or os.environ.get("AFFIRL_READ_KEY")
    headers = {"X-API-Key": key} if key else {}
    try:
        response = httpx.post(
            server.rstrip("/") + "/recognize",
            json=document,
            params=options,
            headers=headers,
            timeout=args.timeout,
        )
    except httpx.HTTPError as exc:
        return 503, {"detail": f"cannot reach {server}: {exc}"}
    try:
        return response.status_code, response.json()
    except ValueError:
        return response.status_code, {"detail": response.text[:500]}


def _recognize_local(
    document: Any, options: dict[str, str], args: argparse.Namespace
) -> tuple[int, dict]:
    from pydantic import ValidationError

    from service.api import schemas
    from service.api.backend import DEFAULT_MODEL, Backend
    from service.api.problems import Problem, field_errors
    from service.api.settings import Settings
    from service.faults import suggest

    try:
        request = schemas.RecognizeRequest.model_validate({"demonstration": document, **options})
    except ValidationError as exc:
        return 422, {
            "detail": "the demonstration is not valid demonstration/v1",
            # at the file's paths, as the service tells them for the file sent as it is
            "errors": field_errors(
                suggest(exc.errors(include_url=False), schemas.RecognizeRequest),
                ("body",),
                move=(("body", "demonstration"), ("body",)),
            ),
        }
    settings = Settings.from_env(models=args.models)
    backend = Backend(settings)
    needs_default = (request.model or DEFAULT_MODEL) == DEFAULT_MODEL
    if needs_default and not (settings.models / "manifest.json").exists():
        print(
            f"training the default model from the bundled sample into {settings.models} "
            "(first use only; --models or AFFIRL_MODELS choose another store)...",
            file=sys.stderr,
            flush=True,
        )
    try:
        # Synchronous start: waits for the Advisor and (only if missing) trains the default.
        backend.start(background=False)
        return 200, backend.recognition.recognize(request).model_dump(mode="json")
    except Problem as exc:
        return exc.status, {"detail": exc.detail, **exc.extensions}
    except (ValueError, KeyError) as exc:
        return 422, {"detail": str(exc)}
    finally:
        backend.close()


def _table(answer: dict) -> str:
    lines = [
        f"{answer['demonstration_id']}: {answer['intent']} "
        f"({answer['method']}, {answer['level']} level, model {answer['model']})"
    ]
    lines.append(f"  {certainty(answer)}")
    for item in answer["ranking"]:
        lines.append(f"  {item['rank']:>2}. {item['intent']:<20} {item['score']:.4f}")
    if answer["drivers"]:
        drivers = ", ".join(f"{d['feature']} ({d['contribution']:+.3f})" for d in answer["drivers"])
        lines.append(f"  drivers: {drivers}")
    if answer.get("key_object"):
        key = answer["key_object"]
        lines.append(
            f"  key object (key:* features): {key} "
            f"({answer['trajectory']['objects'].get(key, '?')})"
        )
    lines.append(
        f"  {len(answer['trajectory']['steps'])} steps, {answer['timing']['total_ms']:.0f} ms"
    )
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# train


def load_data(path: Path, strict: bool) -> Any:
    """The demonstrations under ``path`` (a LoadReport), its problems printed as warnings."""
    from service.data.loaders import detect_and_load

    report = detect_and_load(path, strict=strict)
    for issue in report.issues:
        print(f"warning: {issue}", file=sys.stderr)
    if not report.demonstrations:
        raise SystemExit(f"error: no demonstration could be loaded from {path}")
    return report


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
    from service.api.backend import Backend
    from service.api.problems import Problem
    from service.api.services.context import ADVISOR_WAIT
    from service.api.settings import Settings

    if not re.match(MODEL_ID_PATTERN, args.name):
        print(
            f"error: --name {args.name!r} is not a model id: 1 to 64 letters, digits, "
            "'_', '.' or '-', starting with a letter or digit",
            file=sys.stderr,
        )
        return 2
    report = load_data(args.data, args.strict)
    try:
        request = schemas.TrainRequest(
            id=args.name,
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
    backend = Backend(settings)

    def say(message: str) -> None:
        tqdm.write(message, file=sys.stderr)

    def bar(demos: Any, what: str) -> Any:
        return tqdm(demos, desc=what, unit="demo", disable=args.quiet, file=sys.stderr)

    try:
        backend.start(background=False)
        backend.advisor.wait(ADVISOR_WAIT)  # the checks read the objects' O-PrO classes
        levels = backend.training.prepare(request, remedy="--replace replaces it")
        say(
            f"training model {args.name!r} ({', '.join(levels)}) from "
            f"{len(request.demonstrations)} demonstrations in {args.data}"
        )
        result = backend.training.train(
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
        backend.close()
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
    print(
        f"serve it: affirl serve --models {settings.models}, then POST /recognize with "
        f'"model": "{result["model"]}"'
    )
    return 0


# --------------------------------------------------------------------------------------------
# openapi


def cmd_openapi(args: argparse.Namespace) -> int:
    from service.api.app import create_app
    from service.api.settings import Settings
    from service.demonstration import json_schema

    # Building the app does no I/O (the backend starts in the lifespan), so this is fast.
    document = (
        json_schema() if args.demonstration_schema else create_app(Settings.from_env()).openapi()
    )
    text = json.dumps(document, indent=2, ensure_ascii=False) + "\n"
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text, encoding="utf-8")
        print(f"wrote {args.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0

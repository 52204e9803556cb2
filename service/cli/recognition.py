"""``affirl recognize``: the intents of a demonstration/v1 file, ranked in this process or by
a running service."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from service.cli.data import add_world_argument
from service.cli.replay import certainty
from service.domain import LEVELS, METHODS
from service.worlds import WorldError, load_world, spec_of


def add_recognize(sub: Any) -> None:
    rc = sub.add_parser(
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
    add_world_argument(
        rc,
        "in-process: a world to serve besides the bundled ones, that of a model learned in a "
        "world of your own (default: AFFIRL_WORLDS)",
    )
    rc.add_argument("--api-key", help="X-API-Key for a keyed server (AFFIRL_READ_KEY)")
    rc.add_argument("--timeout", type=float, default=120.0, help="HTTP timeout in seconds")
    rc.add_argument("--json", action="store_true", help="print the whole answer as JSON")
    rc.set_defaults(func=cmd_recognize)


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
    if args.world:
        try:
            spec = spec_of(load_world(args.world))
        except WorldError as exc:
            return 422, {"detail": f"--world: {exc}"}
        if spec not in settings.worlds:
            settings = settings.model_copy(update={"worlds": (*settings.worlds, spec)})
    # the sample models of the other worlds only when one is asked for (each costs a training)
    sample = request.model in {load_world(w).name for w in settings.worlds[1:]}
    settings = settings.model_copy(update={"sample_models": sample})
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

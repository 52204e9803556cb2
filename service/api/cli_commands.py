"""The service's commands of the ``affirl`` CLI: ``serve``, ``recognize``, ``openapi``.

``service/cli.py`` calls :func:`register` on its subparsers; this module also runs on its
own (``python -m service.api.cli_commands serve ...``), which the integration tests use.
Every option falls back to its ``AFFIRL_*`` environment variable, then to the default.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from pathlib import Path
from typing import Any

from service.domain import LEVELS, METHODS

LOG_LEVELS = ("critical", "error", "warning", "info", "debug")


def register(subparsers: Any) -> None:
    """Add ``serve``, ``recognize`` and ``openapi`` to an argparse subparsers object."""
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
    sv.add_argument("--log-level", choices=LOG_LEVELS, default="info")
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
    body: dict[str, Any] = {"demonstration": document}
    body.update(
        {
            k: v
            for k, v in (("model", args.model), ("method", args.method), ("level", args.level))
            if v
        }
    )
    server = args.server or os.environ.get("AFFIRL_SERVER")
    status, answer = (
        _recognize_remote(server, body, args) if server else _recognize_local(body, args)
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


def _recognize_remote(server: str, body: dict, args: argparse.Namespace) -> tuple[int, dict]:
    import httpx

    key = args.api_key or os.environ.get("AFFIRL_READ_KEY")
    headers = {"X-API-Key": key} if key else {}
    try:
        response = httpx.post(
            server.rstrip("/") + "/recognize", json=body, headers=headers, timeout=args.timeout
        )
    except httpx.HTTPError as exc:
        return 503, {"detail": f"cannot reach {server}: {exc}"}
    try:
        return response.status_code, response.json()
    except ValueError:
        return response.status_code, {"detail": response.text[:500]}


def _recognize_local(body: dict, args: argparse.Namespace) -> tuple[int, dict]:
    from pydantic import ValidationError

    from service.api import schemas
    from service.api.backend import DEFAULT_MODEL, Backend
    from service.api.problems import Problem, field_errors
    from service.api.settings import Settings

    try:
        request = schemas.RecognizeRequest.model_validate(body)
    except ValidationError as exc:
        return 422, {
            "detail": "the demonstration is not valid demonstration/v1",
            "errors": field_errors(exc.errors(include_url=False)),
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
    if not answer["decided"]:
        lines.append(f"  undecided: {', '.join(answer['best'])} tie for first place")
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

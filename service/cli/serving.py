"""``affirl serve`` (the HTTP service) and ``affirl openapi`` (its OpenAPI document).

Every option of ``serve`` falls back to its ``AFFIRL_*`` environment variable, then to the
default.
"""

from __future__ import annotations

import argparse
import json
import logging
import logging.config
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

LOG_LEVELS = ("critical", "error", "warning", "info", "debug")


def add_serve(sub: Any) -> None:
    sv = sub.add_parser(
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
        "--store",
        metavar="URL",
        help="a PostgreSQL URL for a store that replicas share (AFFIRL_STORE; "
        "default: the folder --models)",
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
        help="folder of the learned MLNs (AFFIRL_RULES_DIR; default: the first world's rules/)",
    )
    sv.add_argument(
        "--world",
        action="append",
        metavar="NAME|DIR",
        help="a world to serve: a bundled world's name or a folder with a world.toml "
        "(docs/worlds.md); repeat for several, the first the default model's (AFFIRL_WORLDS, "
        "comma separated; default cad120 and breakfast)",
    )
    sv.add_argument(
        "--log-level", choices=LOG_LEVELS, default="info", help="uvicorn's (default: info)"
    )
    sv.add_argument(
        "--log-format",
        choices=("json", "text"),
        default="json",
        help="json: one JSON object a line, with the request id (default); text: for a terminal",
    )
    sv.set_defaults(func=cmd_serve)


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from service.api.settings import Settings

    settings = Settings.from_env(
        host=args.host,
        port=args.port,
        workers=args.workers,
        models=args.models,
        store=args.store,
        advisor_url=args.advisor_url,
        default_levels=args.default_levels,
        rules_dir=args.rules_dir,
        worlds=",".join(args.world) if args.world else None,
    )
    _metrics_folder()  # before prometheus_client is imported, here and in the workers
    log_config = _log_config(args.log_level, args.log_format)
    logging.config.dictConfig(log_config)
    where = f"store {_where(settings.store)}" if settings.store else f"models in {settings.models}"
    print(
        f"affirl: serving on http://{settings.host}:{settings.port} (docs at /docs), "
        f"{where}, Advisor {settings.advisor_url or 'in-process'}, worlds "
        f"{', '.join(settings.worlds)}",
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
        "log_config": log_config,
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


def _metrics_folder() -> None:
    """``PROMETHEUS_MULTIPROC_DIR`` for prometheus-client's multiprocess mode, so /metrics
    adds up every worker: the one given, emptied (files of an earlier run would be counted
    again), or ``<tmp>/affirl-metrics-<uid>/<pid>``, made anew, the folders of servers no
    longer running removed (uvicorn ends on SIGTERM by raising it again, so no exit hook of
    this process runs). prometheus-client reads the variable when it is imported, so this
    runs before anything imports it."""
    given = os.environ.get("PROMETHEUS_MULTIPROC_DIR")
    if given:
        Path(given).mkdir(parents=True, exist_ok=True)
        for stale in Path(given).glob("*.db"):
            stale.unlink()
        return
    parent = Path(tempfile.gettempdir()) / f"affirl-metrics-{os.getuid()}"
    parent.mkdir(mode=0o700, exist_ok=True)
    for folder in parent.iterdir():
        if folder.name.isdigit() and (
            folder.name == str(os.getpid()) or not _alive(int(folder.name))
        ):
            shutil.rmtree(folder, ignore_errors=True)
    mine = parent / str(os.getpid())
    mine.mkdir()
    os.environ["PROMETHEUS_MULTIPROC_DIR"] = str(mine)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's
        return True
    return True


def _log_config(level: str, form: str) -> dict[str, Any]:
    """The logging of the service and of uvicorn: every line through one handler on
    stderr, as JSON (:class:`service.api.observability.JsonLogs`) or as text."""
    formatter = (
        {"()": "service.api.observability.JsonLogs"}
        if form == "json"
        else {"format": "%(asctime)s %(levelname)s %(name)s: %(message)s"}
    )
    handler = {"class": "logging.StreamHandler", "formatter": "line", "stream": "ext://sys.stderr"}
    quiet = {"handlers": [], "propagate": True}
    return {
        "version": 1,
        "disable_existing_loggers": False,
        "formatters": {"line": formatter},
        "handlers": {"line": handler},
        "root": {"handlers": ["line"], "level": level.upper()},
        "loggers": {name: quiet for name in ("uvicorn", "uvicorn.error", "uvicorn.access")},
    }


def _where(url: str) -> str:
    """A store URL without its password."""
    from urllib.parse import urlsplit

    parts = urlsplit(url)
    host = parts.hostname or ""
    return f"{parts.scheme}://{host}{f':{parts.port}' if parts.port else ''}{parts.path}"


def add_openapi(sub: Any) -> None:
    oa = sub.add_parser(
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

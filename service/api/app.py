"""The FastAPI application factory.

``create_app`` only wires things together (no I/O): the backend starts in the app's
lifespan, so building the app for ``affirl openapi`` or a test costs nothing, and
``/health`` answers as soon as uvicorn listens while the Advisor and the default model load
in the background (``/ready`` says when they are there).
"""

from __future__ import annotations

import base64
import hashlib
import logging
import re
from collections.abc import AsyncIterator, Callable, Iterable, Sequence
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_html
from fastapi.responses import FileResponse, HTMLResponse, RedirectResponse
from fastapi.staticfiles import StaticFiles

from service.api import bodies, observability, problems
from service.api.admission import Admission
from service.api.backend import Backend
from service.api.deps import READ_SCHEME
from service.api.routers import (
    advice,
    formats,
    health,
    jobs,
    models,
    ontology,
    recognize,
    samples,
    streams,
    worlds,
)
from service.api.routers.health import VERSION
from service.api.settings import Settings
from service.worlds import World, load_world

DESCRIPTION = """\
Recognise the intent behind a human-object demonstration (demonstration/v1) and ask the
Advisor (O-PrO reasoned by HermiT, Markov logic with pracmln) for state, action, reward and
intent advice.

Request bodies are JSON: `Content-Type: application/json` (or `+json`), or no content type
at all; any other type is refused with 415. Every error is `application/problem+json`
(RFC 9457) with field paths. Writes
(`POST`/`DELETE /models`) need the `X-API-Key` header equal to the server's
`AFFIRL_API_KEY`; reads are open unless `AFFIRL_READ_KEY` is set.
"""

TAGS = [
    {"name": "recognition", "description": "Intents of demonstrations"},
    {"name": "streams", "description": "Recognition that follows frames as they arrive"},
    {"name": "advice", "description": "The Advisor's state, action, reward and intent advice"},
    {"name": "ontology", "description": "O-PrO object knowledge"},
    {"name": "samples", "description": "The bundled sample's demonstrations, to try"},
    {"name": "formats", "description": "The demonstration/v1 format as JSON Schema"},
    {"name": "models", "description": "Intent models and their training jobs"},
    {"name": "health", "description": "Liveness and readiness"},
]


def create_app(settings: Settings | None = None, *, backend: Backend | None = None) -> FastAPI:
    """The affirl API for ``settings`` (default: from the environment)."""
    settings = settings or (backend.settings if backend else Settings.from_env())
    backend = backend or Backend(settings)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        backend.start()
        try:
            yield
        finally:
            backend.close()

    app = FastAPI(
        title="affordance-irl",
        version=VERSION,
        description=DESCRIPTION,
        openapi_tags=TAGS,
        lifespan=lifespan,
        docs_url=None,  # served below from the package: no page of the service uses a CDN
        redoc_url=None,
    )
    app.router.route_class = bodies.ProblemRoute
    redact_access_log()
    app.state.settings = settings
    app.state.backend = backend
    problems.install(app)
    app.add_middleware(
        bodies.RequestGuard,
        max_body=settings.max_body,
        body_timeout=settings.body_timeout,
        stall_timeout=settings.body_stall_timeout,
    )
    # Added last, so it is outside the guard: it decides before the body is read.
    app.add_middleware(
        Admission,
        max_concurrent=settings.max_concurrent,
        max_bytes=settings.concurrent_bytes,
        max_body=settings.max_body,
    )
    # Outermost: every answer, the admission's 503s included, is counted and has its id.
    app.add_middleware(observability.Observe)
    routers = (recognize, streams, advice, ontology, models, jobs, health, formats, samples, worlds)
    for module in routers:
        app.include_router(module.router)
    app.include_router(observability.router)
    app.include_router(streams.sockets)
    _document(app, settings)
    _offline_docs(app)
    _recognition_page(app)
    return app


STATIC = Path(__file__).resolve().parent / "static"


def _offline_docs(app: FastAPI) -> None:
    """``/docs`` (Swagger UI 5, vendored under static/swagger-ui: the one on PyPI is 4, which
    cannot render OpenAPI 3.1) and ``/redoc`` (ReDoc, vendored under static/redoc) with every
    asset served by the service itself, so the pages work on a network without internet
    access."""
    app.mount("/static/swagger-ui", StaticFiles(directory=STATIC / "swagger-ui"), name="swagger-ui")
    app.mount("/static/redoc", StaticFiles(directory=STATIC / "redoc"), name="redoc")

    @app.get("/docs", include_in_schema=False)
    def swagger_ui() -> HTMLResponse:
        return _docs_policy(
            get_swagger_ui_html(
                openapi_url=app.openapi_url or "/openapi.json",
                title=f"{app.title} - API docs",
                swagger_js_url="/static/swagger-ui/swagger-ui-bundle.js",
                swagger_css_url="/static/swagger-ui/swagger-ui.css",
                swagger_favicon_url="/static/swagger-ui/favicon-32x32.png",
                # Swagger UI would ask validator.swagger.io to check the document
                swagger_ui_parameters={"validatorUrl": None},
            )
        )

    @app.get("/redoc", include_in_schema=False)
    def redoc() -> HTMLResponse:
        return _docs_policy(
            get_redoc_html(
                openapi_url=app.openapi_url or "/openapi.json",
                title=f"{app.title} - API reference",
                redoc_js_url="/static/redoc/redoc.standalone.js",
                redoc_favicon_url="/static/swagger-ui/favicon-32x32.png",
                with_google_fonts=False,
            )
        )


def _docs_policy(page: HTMLResponse) -> HTMLResponse:
    """``page`` with a Content-Security-Policy: its own origin only, and of inline scripts
    only those FastAPI wrote into it (by their hashes); the two UIs style inline, and ReDoc
    runs a worker from a blob."""
    inline = re.findall(rb"<script>(.*?)</script>", bytes(page.body), re.S)
    hashes = " ".join(
        f"'sha256-{base64.b64encode(hashlib.sha256(script).digest()).decode()}'"
        for script in inline
    )
    page.headers["Content-Security-Policy"] = (
        f"default-src 'none'; script-src 'self' {hashes}; style-src 'self' 'unsafe-inline'; "
        "img-src 'self' data:; connect-src 'self'; font-src 'self'; worker-src blob:; "
        "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
    )
    return page


# The page may reach its own origin only, whatever a sample or a dropped file contains; inline
# SVG is drawn by the script, so no inline script or style is needed either. Images: the
# empty favicon (data:) and the reward plots, fetched with the API key and shown as blob:.
PAGE_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


def _recognition_page(app: FastAPI) -> None:
    """``/ui``: a page that recognises a sample or a dropped demonstration through the public
    API and draws the answer (plain files under static/ui: no build step, no other host)."""
    page = STATIC / "ui"
    app.mount("/static/ui", StaticFiles(directory=page), name="ui")

    @app.get("/ui", include_in_schema=False)
    def recognition_page() -> FileResponse:
        return FileResponse(page / "index.html", headers={"Content-Security-Policy": PAGE_POLICY})

    @app.get("/", include_in_schema=False)
    def home() -> RedirectResponse:
        return RedirectResponse("/ui")


def _document(app: FastAPI, settings: Settings) -> None:
    """Four corrections to the document FastAPI writes. Errors are documented as
    ``application/problem+json`` only: FastAPI also lists ``application/json`` for a response
    declared with a model, which would be untrue. The read key is optional (``{}`` among
    the requirements, OpenAPI's "no key will do"): FastAPI declares every security dependency
    required, but reads need a key only on a server that sets AFFIRL_READ_KEY. The
    server's limits are stated (:func:`_limits`). And the names a demonstration gives are
    the served worlds' (:func:`_world_names`)."""
    generate = app.openapi

    def openapi() -> dict[str, Any]:
        schema = app.openapi_schema
        if schema is None:
            schema = generate()  # the document FastAPI keeps as app.openapi_schema
            _limits(schema, settings)
            _world_names(schema, [load_world(w) for w in settings.worlds])
            for operations in schema.get("paths", {}).values():
                for operation in operations.values():
                    for response in operation.get("responses", {}).values():
                        content = response.get("content", {})
                        if problems.PROBLEM_JSON in content:
                            content.pop("application/json", None)
                    if operation.get("security") == [{READ_SCHEME: []}]:
                        operation["security"] = [{}, {READ_SCHEME: []}]
        return schema

    # replacing the method is how FastAPI documents customising the OpenAPI document
    app.openapi = openapi  # type: ignore[method-assign]


def _limits(document: dict[str, Any], settings: Settings) -> None:
    """``maxItems`` (``maxProperties`` for the map form of objects) on the parts of request
    bodies the server refuses past its limits (413): objects past AFFIRL_MAX_OBJECTS,
    frames or relations past AFFIRL_MAX_FRAMES, segments past AFFIRL_MAX_SEGMENTS, a stream
    chunk's frames past AFFIRL_MAX_STREAM_FRAMES. Only schemas requests use: answers are not
    bound by them."""
    schemas = document.get("components", {}).get("schemas", {})
    frames = {"frames": settings.max_frames, "relations": settings.max_frames}
    limits = {"objects": settings.max_objects, "segments": settings.max_segments}
    for name in _request_schemas(document):
        stream = {k: settings.max_stream_frames for k in frames} if name == "StreamChunk" else {}
        for field, part in schemas[name].get("properties", {}).items():
            limit = {**limits, **frames, **stream}.get(field)
            for form in (part, *part.get("anyOf", ())):
                if limit is not None and form.get("type") == "array":
                    form["maxItems"] = limit
                elif limit is not None and form.get("type") == "object":
                    form["maxProperties"] = limit


def _world_names(document: dict[str, Any], worlds: Sequence[World]) -> None:
    """The enums of what a demonstration names, the served worlds' names: an object's type,
    a segment's action and affordances (one of the model's world, which the service checks:
    another is a 422 naming that world's); and the Advisor's own world's, for what the
    Advisor is asked (the previous action of /advice/action, the object types of
    /ontology). Here rather than on the models: the demonstration/v1 format leaves the names
    to the world it is read in."""
    schemas = document.get("components", {}).get("schemas", {})

    def union(names: Callable[[World], Iterable[str]]) -> list[str]:
        return list(dict.fromkeys(n for w in worlds for n in names(w)))

    own = worlds[0]
    enums = {
        ("DemoObject", "type"): union(lambda w: w.object_types),
        ("Segment", "action"): union(lambda w: w.action_names),
        ("ActionAdviceRequest", "previous_action"): [*own.action_names, None],
        ("TrainRequest", "world"): [*(w.name for w in worlds), None],
    }
    for (name, field), enum in enums.items():
        if name in schemas:
            schemas[name]["properties"][field]["enum"] = enum
    if "Segment" in schemas:
        affordances = schemas["Segment"]["properties"]["affordances"]
        affordances["additionalProperties"] = {
            **affordances.get("additionalProperties", {}),
            "enum": union(lambda w: w.affordance_names),
        }
    # a request's objects in their map form, of the served worlds' types as in the list form
    # (which world's a request may name: x-affirl-rules, WORLD_RULE)
    for name in ("StreamOpenRequest", "StateRequest", "ActionAdviceRequest"):
        for form in schemas.get(name, {}).get("properties", {}).get("objects", {}).get("anyOf", []):
            if form.get("type") == "object":
                types = enums[("DemoObject", "type")]
                form["additionalProperties"] = {**form["additionalProperties"], "enum": types}


def _request_schemas(document: dict[str, Any]) -> set[str]:
    """The component schemas request bodies refer to, directly or through others."""
    schemas = document.get("components", {}).get("schemas", {})
    found: set[str] = set()

    def refs(node: Any) -> None:
        if isinstance(node, dict):
            ref = node.get("$ref", "")
            name = ref.removeprefix("#/components/schemas/")
            if ref.startswith("#/components/schemas/") and name not in found:
                found.add(name)
                refs(schemas.get(name))
            for value in node.values():
                refs(value)
        elif isinstance(node, list):
            for value in node:
                refs(value)

    for operations in document.get("paths", {}).values():
        for operation in operations.values():
            refs(operation.get("requestBody"))
    return found


class _RedactKeys(logging.Filter):
    """Writes the ``key`` query parameter (the WebSocket's API key, for browsers) of an access
    log line as ``key=***``: a log is no place for a secret."""

    _KEY = re.compile(r"([?&]key=)[^&\s]*")

    def filter(self, record: logging.LogRecord) -> bool:
        if isinstance(record.args, tuple):
            record.args = tuple(
                self._KEY.sub(r"\1***", arg) if isinstance(arg, str) else arg for arg in record.args
            )
        return True


def redact_access_log() -> None:
    """Install :class:`_RedactKeys` on uvicorn's access log (once)."""
    access = logging.getLogger("uvicorn.access")
    if not any(isinstance(f, _RedactKeys) for f in access.filters):
        access.addFilter(_RedactKeys())


def create_app_from_env() -> FastAPI:
    """For ``uvicorn --factory`` (several workers rebuild the settings from the environment)."""
    logging.basicConfig(level=logging.INFO)
    return create_app(Settings.from_env())

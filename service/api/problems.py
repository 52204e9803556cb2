"""The service's error boundary: every failure leaves as RFC 9457 ``application/problem+json``.

The rendering of the :class:`Problem` types the service raises (:mod:`service.errors`), the
field paths of validation errors, and :func:`install`, which registers one handler per
exception family: our problem types, HTTP errors, request and pydantic validation errors
(with the field path of every fault), unknown object types and levels a model lacks (404
naming the known ones), MLN time-outs (503 + ``Retry-After``), the store's errors
(:func:`store_problem`), ``ValueError`` from the domain code (422) and, as a last resort that
tests check is never reached, anything else (500, logged with an incident id). Bodies are
checked before they reach a route by :mod:`service.api.bodies`.
"""

from __future__ import annotations

import http
import json
import logging
import math
import re
import uuid
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.responses import JSONResponse, Response

from service.api.observability import count_store_error
from service.errors import (
    DISK_FULL,
    Conflict,
    Forbidden,
    InferenceTimeout,
    InsufficientStorage,
    InvalidInput,
    ModelLevelUnavailable,
    NotFound,
    OutsideWorld,
    PayloadTooLarge,
    Problem,
    StoreError,
    StoreUnavailable,
    StreamCorrupt,
    StreamExpired,
    StreamRefused,
    TooManyStreams,
    Unauthorized,
    Unavailable,
    UnknownObjectType,
    UnknownStream,
    WriteFailed,
    unknown,
)
from service.faults import Loc, faults, format_loc, moved

__all__ = [  # the problem types, raised below the HTTP layer too, are rendered here
    "Conflict",
    "Forbidden",
    "InsufficientStorage",
    "InvalidInput",
    "NotFound",
    "PayloadTooLarge",
    "Problem",
    "Unauthorized",
    "Unavailable",
    "install",
    "problem_response",
    "unknown",
]

log = logging.getLogger("affirl.api")

PROBLEM_JSON = "application/problem+json"
PROBLEM_BASE = "https://affordance-irl.org/problems/"
MAX_ERRORS = 50  # per response: a body with 10 000 bad frames should not become a 10 MB answer


# --------------------------------------------------------------------------------------------
# the store's errors (service.store raises the domain's, never a Problem)


def store_problem(exc: StoreError) -> Problem:
    """The problem a store error answers."""
    if isinstance(exc, WriteFailed):
        strerror = exc.error.strerror
        if exc.error.errno in DISK_FULL:
            return InsufficientStorage(
                f"{exc.what} could not be written: the model store's disk is full ({strerror}); "
                "nothing of it was kept: free space, then send it again"
            )
        return Unavailable(
            f"{exc.what} could not be written ({strerror}); nothing of it was kept: send it again",
            retry_after=1,
        )
    if isinstance(exc, StoreUnavailable):
        return Unavailable(
            f"the service's store (its database) is unreachable for {exc.what} ({exc.reason}); "
            "nothing was changed: send the request again shortly",
            retry_after=1,
        )
    if isinstance(exc, TooManyStreams):
        if exc.per_client:
            detail = (
                f"this client (its API key, or its address when it sends none) has "
                f"{exc.open} streams open, the most one client may have "
                f"(AFFIRL_MAX_STREAMS_PER_CLIENT={exc.limit}): close one with "
                f"DELETE /streams/{{id}}, or wait for idle ones to expire"
            )
        else:
            detail = (
                f"{exc.open} streams are open, the most this service takes "
                f"(AFFIRL_MAX_STREAMS={exc.limit}): close one with DELETE "
                f"/streams/{{id}}, or wait for idle ones to expire ({exc.idle:g} s "
                "without a chunk, AFFIRL_STREAM_IDLE)"
            )
        return Problem(
            detail, status=429, title="Too many streams", slug="too-many-streams", limit=exc.limit
        )
    if isinstance(exc, UnknownStream):
        return NotFound(
            f"unknown stream {exc.stream_id!r}: it was never opened, was closed, or expired "
            f"({exc.idle:g} s without a chunk, AFFIRL_STREAM_IDLE) and was removed; open "
            "one with POST /streams"
        )
    if isinstance(exc, StreamRefused):
        return NotFound(
            f"stream {exc.stream_id!r} is refused: {exc.reason}, not a file of the model store "
            "(nothing outside the store is read or written)",
        )
    if isinstance(exc, StreamExpired):
        return Problem(
            f"stream {exc.stream_id!r} expired: no chunk came for {exc.idle:g} s "
            "(AFFIRL_STREAM_IDLE); open a new one with POST /streams",
            status=410,
            title="Stream expired",
            slug="stream-expired",
        )
    if isinstance(exc, StreamCorrupt):
        return Conflict(
            f"stream {exc.stream_id!r} cannot be trusted: its journal {exc.journal} "
            f"{exc.reason}; frames may be missing, so it is not recognised: close it (DELETE) "
            "and open a new one",
            title="Stream journal corrupt",
            slug="stream-corrupt",
            stream=exc.stream_id,
        )
    return Problem(str(exc))


def as_problem(exc: Problem | StoreError) -> Problem:
    """``exc`` as the problem it answers."""
    return exc if isinstance(exc, Problem) else store_problem(exc)


def is_refusal(exc: BaseException) -> bool:
    """Whether ``exc`` refused a request as a client error (a problem below 500), which
    leaves what the request would have changed as it was (a stream's follower: see
    :class:`service.store.StreamJournal`)."""
    return isinstance(exc, Problem) and exc.status < 500


# --------------------------------------------------------------------------------------------
# rendering


def _finite(value: Any) -> Any:
    """JSON has no NaN or infinity: non-finite floats become null (recursively)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


class SafeJSONResponse(JSONResponse):
    """A JSON response that never fails on a non-finite float (it would otherwise be a 500)."""

    def render(self, content: Any) -> bytes:
        return json.dumps(
            _finite(content), ensure_ascii=False, allow_nan=False, separators=(",", ":")
        ).encode("utf-8")


def problem_response(
    status: int,
    detail: str,
    *,
    title: str | None = None,
    slug: str | None = None,
    instance: str | None = None,
    headers: dict[str, str] | None = None,
    **extensions: Any,
) -> Response:
    body = {
        "type": PROBLEM_BASE + slug if slug else "about:blank",
        "title": title or _phrase(status),
        "status": status,
        "detail": detail,
    }
    if instance:
        body["instance"] = instance
    body.update({k: v for k, v in extensions.items() if v is not None})
    return SafeJSONResponse(body, status_code=status, headers=headers, media_type=PROBLEM_JSON)


def _phrase(status: int) -> str:
    try:
        return http.HTTPStatus(status).phrase
    except ValueError:
        return "Error"


# --------------------------------------------------------------------------------------------
# validation errors -> field paths


def json_pointer(loc: Sequence[str | int]) -> str:
    """RFC 6901 pointer into the request body (the leading ``body`` is dropped)."""
    parts = list(loc[1:] if loc and loc[0] == "body" else loc)
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def _scalar_input(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return str(value).replace("nan", "NaN").replace("inf", "Infinity")
    if isinstance(value, bool | int | float) or value is None:
        return value
    if isinstance(value, str) and len(value) <= 80:
        return value
    return None  # large or structured inputs are not echoed back


def field_errors(
    errors: Iterable[Mapping[str, Any]],
    prefix: Sequence[str | int] = (),
    move: tuple[Loc, Loc] | None = None,
) -> list[dict[str, Any]]:
    """pydantic error dicts -> ``{field, pointer, reason, type[, input]}`` (at most MAX_ERRORS),
    one per fault (:func:`service.faults.faults`). ``move`` (from, to) puts the faults under
    ``from`` at ``to`` instead: where a part of the request was checked as a part of another
    model."""
    out: list[dict[str, Any]] = []
    for fault in faults(errors, prefix):
        where = moved(fault.loc, move)
        entry = {
            "field": format_loc(where) or "body",
            "pointer": json_pointer(where),
            "reason": fault.reason,
            "type": fault.kind,
        }
        scalar = _scalar_input(fault.input)
        if scalar is not None:
            entry["input"] = scalar
        out.append(entry)
        if len(out) >= MAX_ERRORS:
            break
    return out


def validation_problem(errors: list[dict[str, Any]], instance: str | None = None) -> Response:
    shown = "; ".join(f"{e['field']}: {e['reason']}" for e in errors[:3])
    more = f" (and {len(errors) - 3} more)" if len(errors) > 3 else ""
    count = f"{len(errors)} problem{'s' if len(errors) != 1 else ''}"
    return problem_response(
        422,
        f"{count} in the request: {shown}{more}",
        title="Invalid request",
        slug="validation",
        instance=instance,
        errors=errors,
    )


def invalid_from(
    exc: ValidationError,
    prefix: Sequence[str | int] = ("body",),
    move: tuple[Loc, Loc] | None = None,
) -> InvalidInput:
    """A pydantic error raised while building domain objects from a request, as a 422
    (``move`` as in :func:`field_errors`)."""
    errors = field_errors(exc.errors(include_url=False), prefix, move)
    shown = "; ".join(f"{e['field']}: {e['reason']}" for e in errors[:3])
    return InvalidInput(f"{len(errors)} problem(s) in the request: {shown}", errors=errors)


def outside_world(exc: OutsideWorld, prefix: Sequence[str | int] = ()) -> InvalidInput:
    """A demonstration that names what its model's world lacks, as a 422 with one error per
    name by its field (``prefix``: where the request has the demonstration), each naming the
    world's names and the nearest one."""
    errors = field_errors(exc.faults, prefix)
    shown = "; ".join(f"{e['field']}: {e['reason']}" for e in errors[:3])
    return InvalidInput(
        f"{len(errors)} problem(s) in the request: {shown}", errors=errors, world=exc.world
    )


# --------------------------------------------------------------------------------------------
# exception handlers

#: Where :class:`service.api.bodies.ProblemRoute` leaves the errors of a body it validated.
BODY_ERRORS = "affirl.body_errors"


def _request_errors(request: Request, exc: RequestValidationError) -> list[dict[str, Any]]:
    """The errors of a request: those FastAPI found, with the body's found off the loop (by
    :class:`service.api.bodies.ProblemRoute`) in place of its report on the placeholder."""
    errors = list(exc.errors())
    found = request.scope.get(BODY_ERRORS)
    if found is not None:
        errors = [e for e in errors if tuple(e.get("loc", ()))[:1] != ("body",)] + found
    return errors


_HTTP_METHODS = {"get", "put", "post", "delete", "options", "head", "patch", "trace"}


def allowed_methods(request: Request) -> list[str]:
    """The methods the OpenAPI document lists for the request's path, sorted (empty when no
    documented path matches). Read from the document because FastAPI keeps included routers
    in private wrappers; the document is what clients (and schemathesis) hold us to."""
    app = request.app
    table = getattr(app.state, "allowed_methods", None)
    if table is None:
        table = []
        for template, operations in app.openapi().get("paths", {}).items():
            pattern = "".join(
                "[^/]+" if part.startswith("{") else re.escape(part)
                for part in re.split(r"(\{[^/}]+\})", template)
            )
            table.append(
                (
                    re.compile(pattern + r"\Z"),
                    sorted(m.upper() for m in operations if m in _HTTP_METHODS),
                )
            )
        app.state.allowed_methods = table
    path = request.url.path
    return next((methods for regex, methods in table if regex.match(path)), [])


def install(app: FastAPI) -> None:
    """Register the handlers that turn every exception into a problem response."""

    @app.exception_handler(Problem)
    async def _problem(request: Request, exc: Problem) -> Response:
        return problem_response(
            exc.status,
            exc.detail,
            title=exc.title,
            slug=exc.slug,
            instance=request.url.path,
            headers=exc.headers,
            **exc.extensions,
        )

    @app.exception_handler(StoreError)
    async def _store(request: Request, exc: StoreError) -> Response:
        count_store_error(exc)
        return await _problem(request, store_problem(exc))

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> Response:
        detail = exc.detail if isinstance(exc.detail, str) else json.dumps(exc.detail)
        if exc.status_code == 404 and detail == "Not Found":
            detail = f"no endpoint at {request.url.path}; see /docs for the API"
        headers = dict(exc.headers or {})
        if exc.status_code == 405:
            detail = f"{request.method} is not allowed on {request.url.path}"
            # Starlette names only the methods of the first route on the path; Allow must
            # list every method the resource supports (RFC 9110), e.g. GET and POST /models.
            allowed = allowed_methods(request)
            if allowed:
                headers["Allow"] = ", ".join(allowed)
        return problem_response(exc.status_code, detail, instance=request.url.path, headers=headers)

    @app.exception_handler(RequestValidationError)
    async def _request_validation(request: Request, exc: RequestValidationError) -> Response:
        return validation_problem(field_errors(_request_errors(request, exc)), request.url.path)

    @app.exception_handler(ValidationError)
    async def _validation(request: Request, exc: ValidationError) -> Response:
        return validation_problem(
            field_errors(exc.errors(include_url=False), ("body",)), request.url.path
        )

    async def _unknown_name(request: Request, exc: Exception) -> Response:
        """A name the request gives that does not exist: 404 naming the known ones."""
        assert isinstance(exc, UnknownObjectType | ModelLevelUnavailable)
        return problem_response(
            404,
            str(exc),
            title="Not found",
            slug="not-found",
            instance=request.url.path,
            known=exc.known,
        )

    @app.exception_handler(OutsideWorld)
    async def _outside_world(request: Request, exc: OutsideWorld) -> Response:
        # where a service did not say where the demonstration is in the request
        return await _problem(request, outside_world(exc))

    app.add_exception_handler(UnknownObjectType, _unknown_name)
    app.add_exception_handler(ModelLevelUnavailable, _unknown_name)

    @app.exception_handler(InferenceTimeout)
    async def _timeout(request: Request, exc: InferenceTimeout) -> Response:
        retry = max(1, math.ceil(exc.limit_s))
        return problem_response(
            503,
            str(exc),
            title="Inference time limit exceeded",
            slug="inference-timeout",
            instance=request.url.path,
            headers={"Retry-After": str(retry)},
            retry_after=retry,
        )

    @app.exception_handler(ValueError)
    async def _value(request: Request, exc: ValueError) -> Response:
        return problem_response(
            422,
            str(exc) or type(exc).__name__,
            title="Invalid request",
            slug="validation",
            instance=request.url.path,
        )

    @app.exception_handler(RecursionError)
    async def _recursion(request: Request, exc: RecursionError) -> Response:
        return problem_response(
            422,
            "the input is nested too deeply",
            title="Invalid request",
            slug="validation",
            instance=request.url.path,
        )

    @app.exception_handler(OSError)
    async def _os_error(request: Request, exc: OSError) -> Response:
        if exc.errno not in DISK_FULL:
            return await _unexpected(request, exc)
        return problem_response(
            507,
            f"the service's disk is full ({exc.strerror}); nothing of the request was kept: "
            "free space, then send it again",
            title=InsufficientStorage.title,
            slug=InsufficientStorage.slug,
            instance=request.url.path,
        )

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> Response:
        incident = uuid.uuid4().hex[:12]
        log.exception(
            "unexpected error (incident %s) on %s %s", incident, request.method, request.url.path
        )
        return problem_response(
            500,
            f"an unexpected error occurred (incident {incident}); it is logged with "
            "that id for the operators",
            slug="internal",
            instance=request.url.path,
            incident=incident,
        )

"""Request bodies on their way in: :class:`RequestGuard`, an ASGI middleware, refuses
bodies over the size limit, bodies that are not JSON and bodies that arrive too slowly;
:class:`ProblemRoute` parses and validates JSON bodies in a worker thread, turning every
input Python's parser rejects into a 422. Both answer with problem documents
(:mod:`service.api.problems`)."""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

import anyio
from fastapi import Request
from fastapi.routing import APIRoute
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.api import admission
from service.api.problems import BODY_ERRORS, problem_response
from service.api.schemas.base import Request as RequestBody
from service.demonstration import Demonstration
from service.faults import moved, suggest

if TYPE_CHECKING:
    from fastapi._compat import ModelField


# --------------------------------------------------------------------------------------------
# JSON parsing


def _switch_point(obj: dict) -> dict:
    # json's C parser holds the GIL for a whole document; this hook runs Python code once per
    # JSON object, where the interpreter can switch threads, so the event loop goes on
    # answering /health while a large body is parsed.
    return obj


def decode_json(body: bytes) -> Any:
    """Parse a request body; every parse failure is a ``JSONDecodeError`` (which FastAPI
    turns into a 422 validation error)."""
    try:
        return json.loads(body, object_hook=_switch_point)
    except json.JSONDecodeError:
        raise
    except RecursionError:
        raise json.JSONDecodeError(
            "the JSON is nested too deeply for this service", _text(body), 0
        ) from None
    except ValueError as exc:  # invalid UTF-8, integers over 4300 digits
        raise json.JSONDecodeError(str(exc), _text(body), 0) from None


def _decoded(body: bytes) -> Any:
    try:
        return decode_json(body)
    except json.JSONDecodeError as exc:
        return exc


class _ProblemRequest(Request):
    """Parses the body with :func:`decode_json` in a worker thread, not on the event loop."""

    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            # The outcome is kept, a parse failure too: the body is parsed once.
            self._json = await anyio.to_thread.run_sync(_decoded, await self.body())
        if isinstance(self._json, json.JSONDecodeError):
            raise self._json
        return self._json

    async def validate_body(self, field: ModelField) -> None:
        """Parse and validate the body as ``field`` in a worker thread (FastAPI would
        validate it on the event loop, where no other request is answered meanwhile).

        Valid, the validated model stands in for the JSON, and FastAPI's own validation
        passes the instance through. Invalid, a placeholder that fails at once stands in, and
        the errors found here wait in the scope for the handler of the validation error that
        FastAPI raises then: raising them here would answer 422 before the API key is
        checked. An empty or unparsable body is left to FastAPI, which reports it."""
        body = await self.body()
        if not body:
            return
        try:
            data = await self.json()
        except json.JSONDecodeError:
            return
        value, errors = await anyio.to_thread.run_sync(
            functools.partial(field.validate, data, {}, loc=("body",))
        )
        if errors:
            self.scope[BODY_ERRORS] = _as_sent(errors, field.field_info.annotation, data)
            value = _INVALID_BODY
        else:
            # labelled segments cost far more memory than their bytes (docs/reliability.md)
            admission.charge(self.scope, _segments(value))
        self._json = value


def _as_sent(errors: Iterable[Mapping[str, Any]], model: Any, data: Any) -> list[dict[str, Any]]:
    """The errors of validating the body ``data`` as ``model``, each near miss of a field
    name told the name it may have meant, at the paths the user sent (a bare demonstration's
    ``relation``, not ``demonstration.relation``)."""
    inner = (
        model.sent_at(data) if isinstance(model, type) and issubclass(model, RequestBody) else ()
    )
    move = (("body", *inner), ("body",))
    return [
        {**err, "loc": moved(tuple(err.get("loc", ())), move)}
        for err in suggest(errors, model, root=("body",))
    ]


_INVALID_BODY = object()


def _segments(value: Any) -> int:
    """The labelled segments of the demonstrations a request carries."""
    demos = [getattr(value, "demonstration", None), *(getattr(value, "demonstrations", None) or [])]
    return sum(len(d.segments or []) for d in demos if isinstance(d, Demonstration))


def _text(body: bytes) -> str:
    return body[:200].decode("utf-8", errors="replace")


class ProblemRoute(APIRoute):
    """The route class of every router: bodies are parsed and validated by
    :class:`_ProblemRequest`, off the event loop."""

    def get_route_handler(self) -> Callable:
        handler = super().get_route_handler()
        # One body model, not embedded: FastAPI validates the body as that field at "body",
        # which validate_body can do in its place.
        field = (
            self.body_field
            if (
                len(self.dependant.body_params) == 1
                and not getattr(self, "_embed_body_fields", True)
            )
            else None
        )

        async def route_handler(request: Request) -> Response:
            request = _ProblemRequest(request.scope, request.receive)
            if field is not None:
                await request.validate_body(field)
            return await handler(request)

        return route_handler


# --------------------------------------------------------------------------------------------
# request guard (size, media type)


class RequestGuard:
    """Pure ASGI middleware: 413 for bodies over ``max_body`` bytes, 415 for non-JSON bodies,
    408 for a body that has not all arrived ``body_timeout`` seconds after its headers or
    that went ``stall_timeout`` seconds without a byte, 503 for one that does not fit the
    worker's admission (:class:`service.api.admission.Admission`, which counts a body from
    its first byte).

    The whole body is buffered (it is parsed whole anyway) so the limit holds for chunked
    uploads without a ``Content-Length``, and the app only ever sees complete bodies. A body
    without a content type is read as JSON (the API takes nothing else; README, "The
    service"); a form (``application/x-www-form-urlencoded``, what ``curl -d`` sends unless
    told otherwise) is refused like any other type that is not JSON.
    """

    def __init__(
        self, app: ASGIApp, max_body: int, body_timeout: float, stall_timeout: float | None = None
    ) -> None:
        self.app = app
        self.max_body = max_body
        self.body_timeout = body_timeout
        self.stall_timeout = stall_timeout or body_timeout

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        instance = scope.get("path")
        declared = headers.get(b"content-length")
        if declared is not None:
            try:
                size = int(declared)
            except ValueError:
                await problem_response(400, "Content-Length is not a number", instance=instance)(
                    scope, receive, send
                )
                return
            if size > self.max_body:
                await self._too_large(size, instance)(scope, receive, send)
                return
        chunks: list[bytes] = []
        total, complete, late = 0, False, None
        admitted = admission.ticket(scope)
        deadline = anyio.current_time() + self.body_timeout
        while total <= self.max_body and not complete:
            left = deadline - anyio.current_time()
            with anyio.move_on_after(min(left, self.stall_timeout)) as waiting:
                message = await receive()
            if waiting.cancelled_caught:
                late = (
                    f"did not arrive within {self.body_timeout:g} s of its headers "
                    "(AFFIRL_BODY_TIMEOUT)"
                    if left <= self.stall_timeout
                    else f"stopped arriving: no byte of it came for {self.stall_timeout:g} s "
                    "(AFFIRL_BODY_STALL_TIMEOUT)"
                )
                break
            if message["type"] == "http.disconnect":
                return
            chunks.append(message.get("body", b""))
            total += len(chunks[-1])
            complete = not message.get("more_body", False)
            if admitted is not None and not admitted.grow(len(chunks[-1])):
                # the rest is not read: the connection goes, and the bytes with it
                await admission.busy(admitted.owner, instance, Connection="close")(
                    scope, receive, send
                )
                return
        if total > self.max_body:
            await self._too_large(None, instance)(scope, receive, send)
            return
        if late is not None:
            # A client this slow holds a connection and this worker's admission; closing the
            # connection also stops the rest of the body arriving.
            await problem_response(
                408,
                f"the request body {late}",
                title="Request timeout",
                slug="body-timeout",
                instance=instance,
                headers={"Connection": "close"},
            )(scope, receive, send)
            return
        body = b"".join(chunks)
        if body:
            kind = headers.get(b"content-type", b"").split(b";")[0].strip().lower()
            if kind == b"":
                scope = dict(scope)
                scope["headers"] = [
                    (k, v) for k, v in scope.get("headers", []) if k != b"content-type"
                ] + [(b"content-type", b"application/json")]
            elif not (kind == b"application/json" or kind.endswith(b"+json")):
                await problem_response(
                    415,
                    f"request bodies must be JSON (application/json), not {kind.decode('latin-1')}",
                    title="Unsupported media type",
                    slug="media-type",
                    instance=instance,
                )(scope, receive, send)
                return
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)

    def _too_large(self, size: int | None, instance: str | None) -> Response:
        what = f"is {size} bytes" if size is not None else "(sent without Content-Length) ran over"
        extensions: dict[str, Any] = {"size": size} if size is not None else {}
        return problem_response(
            413,
            f"the request body {what}; the limit is {self.max_body} bytes (AFFIRL_MAX_BODY)",
            title="Content too large",
            slug="too-large",
            instance=instance,
            limit=self.max_body,
            **extensions,
        )

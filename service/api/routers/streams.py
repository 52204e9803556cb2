"""``/streams``: recognition that follows a demonstration as its frames arrive.

Open a stream with the objects, then send the frames (or, at the symbolic level, the labelled
segments) in chunks (``POST /streams/{id}/frames`` or, over one connection, the WebSocket
``/streams/{id}/ws``); every chunk is answered with the ranking of what the stream has so far.
"""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi import APIRouter, Path, Request, Response, WebSocket, WebSocketDisconnect
from starlette.concurrency import run_in_threadpool

from service.api import admission
from service.api.bodies import ProblemRoute, decode_json
from service.api.deps import API_KEY_HEADER, ReadKey, StreamsDep, client_of, require_read_key
from service.api.problems import InvalidInput, PayloadTooLarge, Problem, as_problem
from service.api.routers import problems
from service.api.schemas import StreamChunk, StreamOpenRequest, StreamOut
from service.api.services.streams import StreamService
from service.errors import StoreError

router = APIRouter(
    prefix="/streams",
    tags=["streams"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401, 408, 413, 415, 422),
)

StreamId = Annotated[str, Path(description="the id POST /streams answered")]


@router.post(
    "",
    response_model=StreamOut,
    status_code=201,
    responses=problems(404, 429, 503, 507),
    summary="Open a stream",
)
def open_stream(
    body: StreamOpenRequest, streams: StreamsDep, response: Response, request: Request
) -> StreamOut:
    """Open a stream of frames (or segments) about ``objects``, recognised with ``model``
    and ``method`` at ``level``.
    Streams are shared by the service's workers; one expires after AFFIRL_STREAM_IDLE
    seconds without a chunk. One client (its API key, else its address) may have
    AFFIRL_MAX_STREAMS_PER_CLIENT open at once."""
    client = client_of(
        request.app.state.settings,
        request.headers.get(API_KEY_HEADER),
        request.client.host if request.client else None,
    )
    opened = streams.open(body, client)
    response.headers["Location"] = f"/streams/{opened.id}"
    return opened


@router.post(
    "/{stream_id}/frames",
    response_model=StreamOut,
    responses=problems(404, 409, 410, 503, 507),
    summary="Append frames to a stream and rank its intents",
)
def append_frames(stream_id: StreamId, body: StreamChunk, streams: StreamsDep) -> StreamOut:
    """Append the next chunk (``segments`` for a symbolic stream, ``relations`` for a
    qualitative one, ``frames`` for a metric one, after the stream's last frame) and answer
    the ranking of all the stream has so far. A refused chunk leaves the stream as it was;
    a chunk is answered 200 once it is on disk (507 when the disk is full: send it again).
    A stream whose journal does not verify is a 409 until it is closed."""
    return streams.append(stream_id, body)


@router.get(
    "/{stream_id}",
    response_model=StreamOut,
    responses=problems(404, 409, 410, 503),
    summary="A stream and its current ranking",
)
def get_stream(stream_id: StreamId, streams: StreamsDep) -> StreamOut:
    return streams.get(stream_id)


@router.delete(
    "/{stream_id}",
    status_code=204,
    responses=problems(404, 410),
    summary="Close a stream",
)
def close_stream(stream_id: StreamId, streams: StreamsDep) -> Response:
    streams.close(stream_id)
    return Response(status_code=204)


# A router of its own: the key check of the others reads an HTTP request's headers.
sockets = APIRouter(prefix="/streams")


@sockets.websocket("/{stream_id}/ws")
async def stream_socket(websocket: WebSocket, stream_id: str) -> None:
    """Each text message is a chunk as ``POST /streams/{id}/frames`` takes it; each answer is
    the stream (as that endpoint answers) or a problem document (RFC 9457) for a refused
    chunk, after which the connection stays open. Reads keyed: the key goes in the
    X-API-Key header or, for browsers, the ``key`` query parameter. Closed with code 4404
    when the stream does not exist, 4401 when the key is wrong."""
    streams: StreamService = websocket.app.state.backend.streams
    await websocket.accept()
    try:
        key = websocket.headers.get(API_KEY_HEADER) or websocket.query_params.get("key")
        await require_read_key(websocket.app.state.settings, key)
        await run_in_threadpool(streams.get, stream_id)
    except (Problem, StoreError) as exc:
        problem = as_problem(exc)
        await websocket.send_json(await _problem(websocket, problem))
        await websocket.close(code=4000 + problem.status)
        return
    max_body = websocket.app.state.settings.max_body
    while True:
        message = await websocket.receive()
        if message["type"] == "websocket.disconnect":
            return
        # a binary message is read as the UTF-8 of a text one
        data: bytes = message.get("bytes") or (message.get("text") or "").encode()
        try:
            if len(data) > max_body:
                raise PayloadTooLarge(
                    f"the message is {len(data)} bytes; the limit is {max_body} bytes "
                    "(AFFIRL_MAX_BODY)",
                    limit=max_body,
                    size=len(data),
                )
            # admitted as a request's body, and parsed and validated off the event loop
            release = admission.message(websocket.scope, len(data))
            try:
                chunk = await run_in_threadpool(_chunk, data)
                answer = await run_in_threadpool(streams.append, stream_id, chunk)
            finally:
                release()
            await websocket.send_text(answer.model_dump_json())
        except WebSocketDisconnect:
            return
        except Exception as exc:  # noqa: BLE001 - answered as the HTTP API would
            await websocket.send_json(await _problem(websocket, exc))


def _chunk(data: bytes) -> StreamChunk:
    return StreamChunk.model_validate(decode_json(data))


async def _problem(websocket: WebSocket, exc: Exception) -> dict[str, Any]:
    """The problem document the HTTP API answers ``exc`` with (its exception handlers)."""
    if isinstance(exc, json.JSONDecodeError):
        exc = InvalidInput(f"the message is not JSON: {exc}")
    handlers = websocket.app.exception_handlers
    for cls in type(exc).__mro__:
        handler = handlers.get(cls)
        if handler is not None:
            response = await handler(websocket, exc)
            return json.loads(response.body)
    raise exc

from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.stream_chunk import StreamChunk
from ...models.stream_out import StreamOut
from ...types import Response


def _get_kwargs(
    stream_id: str,
    *,
    body: StreamChunk,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/streams/{stream_id}/frames".format(
            stream_id=quote(str(stream_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | StreamOut | None:
    if response.status_code == 200:
        response_200 = StreamOut.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = ProblemDetails.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

    if response.status_code == 408:
        response_408 = ProblemDetails.from_dict(response.json())

        return response_408

    if response.status_code == 409:
        response_409 = ProblemDetails.from_dict(response.json())

        return response_409

    if response.status_code == 410:
        response_410 = ProblemDetails.from_dict(response.json())

        return response_410

    if response.status_code == 413:
        response_413 = ProblemDetails.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = ProblemDetails.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = ProblemDetails.from_dict(response.json())

        return response_503

    if response.status_code == 507:
        response_507 = ProblemDetails.from_dict(response.json())

        return response_507

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ProblemDetails | StreamOut]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    stream_id: str,
    *,
    client: AuthenticatedClient | Client,
    body: StreamChunk,
) -> Response[ProblemDetails | StreamOut]:
    """Append frames to a stream and rank its intents

     Append the next chunk (``segments`` for a symbolic stream, ``relations`` for a
    qualitative one, ``frames`` for a metric one, after the stream's last frame) and answer
    the ranking of all the stream has so far. A refused chunk leaves the stream as it was;
    a chunk is answered 200 once it is on disk (507 when the disk is full: send it again).
    A stream whose journal does not verify is a 409 until it is closed.

    Args:
        stream_id (str): the id POST /streams answered
        body (StreamChunk): The next part of a stream: labelled segments (level symbolic), per-
            frame relations
            (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
            stream's last frame.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | StreamOut]
    """

    kwargs = _get_kwargs(
        stream_id=stream_id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    stream_id: str,
    *,
    client: AuthenticatedClient | Client,
    body: StreamChunk,
) -> ProblemDetails | StreamOut | None:
    """Append frames to a stream and rank its intents

     Append the next chunk (``segments`` for a symbolic stream, ``relations`` for a
    qualitative one, ``frames`` for a metric one, after the stream's last frame) and answer
    the ranking of all the stream has so far. A refused chunk leaves the stream as it was;
    a chunk is answered 200 once it is on disk (507 when the disk is full: send it again).
    A stream whose journal does not verify is a 409 until it is closed.

    Args:
        stream_id (str): the id POST /streams answered
        body (StreamChunk): The next part of a stream: labelled segments (level symbolic), per-
            frame relations
            (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
            stream's last frame.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | StreamOut
    """

    return sync_detailed(
        stream_id=stream_id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    stream_id: str,
    *,
    client: AuthenticatedClient | Client,
    body: StreamChunk,
) -> Response[ProblemDetails | StreamOut]:
    """Append frames to a stream and rank its intents

     Append the next chunk (``segments`` for a symbolic stream, ``relations`` for a
    qualitative one, ``frames`` for a metric one, after the stream's last frame) and answer
    the ranking of all the stream has so far. A refused chunk leaves the stream as it was;
    a chunk is answered 200 once it is on disk (507 when the disk is full: send it again).
    A stream whose journal does not verify is a 409 until it is closed.

    Args:
        stream_id (str): the id POST /streams answered
        body (StreamChunk): The next part of a stream: labelled segments (level symbolic), per-
            frame relations
            (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
            stream's last frame.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | StreamOut]
    """

    kwargs = _get_kwargs(
        stream_id=stream_id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    stream_id: str,
    *,
    client: AuthenticatedClient | Client,
    body: StreamChunk,
) -> ProblemDetails | StreamOut | None:
    """Append frames to a stream and rank its intents

     Append the next chunk (``segments`` for a symbolic stream, ``relations`` for a
    qualitative one, ``frames`` for a metric one, after the stream's last frame) and answer
    the ranking of all the stream has so far. A refused chunk leaves the stream as it was;
    a chunk is answered 200 once it is on disk (507 when the disk is full: send it again).
    A stream whose journal does not verify is a 409 until it is closed.

    Args:
        stream_id (str): the id POST /streams answered
        body (StreamChunk): The next part of a stream: labelled segments (level symbolic), per-
            frame relations
            (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
            stream's last frame.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | StreamOut
    """

    return (
        await asyncio_detailed(
            stream_id=stream_id,
            client=client,
            body=body,
        )
    ).parsed

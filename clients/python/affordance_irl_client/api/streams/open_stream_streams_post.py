from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.stream_open_request import StreamOpenRequest
from ...models.stream_out import StreamOut
from ...types import Response


def _get_kwargs(
    *,
    body: StreamOpenRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/streams",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | StreamOut | None:
    if response.status_code == 201:
        response_201 = StreamOut.from_dict(response.json())

        return response_201

    if response.status_code == 401:
        response_401 = ProblemDetails.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

    if response.status_code == 408:
        response_408 = ProblemDetails.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = ProblemDetails.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = ProblemDetails.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if response.status_code == 429:
        response_429 = ProblemDetails.from_dict(response.json())

        return response_429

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
    *,
    client: AuthenticatedClient | Client,
    body: StreamOpenRequest,
) -> Response[ProblemDetails | StreamOut]:
    """Open a stream

     Open a stream of frames (or segments) about ``objects``, recognised with ``model``
    and ``method`` at ``level``.
    Streams are shared by the service's workers; one expires after AFFIRL_STREAM_IDLE
    seconds without a chunk. One client (its API key, else its address) may have
    AFFIRL_MAX_STREAMS_PER_CLIENT open at once.

    Args:
        body (StreamOpenRequest): What a stream follows: the objects (as in a demonstration/v1)
            and what its chunks
            carry (its level); the model, method and level it is recognised with.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | StreamOut]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    body: StreamOpenRequest,
) -> ProblemDetails | StreamOut | None:
    """Open a stream

     Open a stream of frames (or segments) about ``objects``, recognised with ``model``
    and ``method`` at ``level``.
    Streams are shared by the service's workers; one expires after AFFIRL_STREAM_IDLE
    seconds without a chunk. One client (its API key, else its address) may have
    AFFIRL_MAX_STREAMS_PER_CLIENT open at once.

    Args:
        body (StreamOpenRequest): What a stream follows: the objects (as in a demonstration/v1)
            and what its chunks
            carry (its level); the model, method and level it is recognised with.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | StreamOut
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: StreamOpenRequest,
) -> Response[ProblemDetails | StreamOut]:
    """Open a stream

     Open a stream of frames (or segments) about ``objects``, recognised with ``model``
    and ``method`` at ``level``.
    Streams are shared by the service's workers; one expires after AFFIRL_STREAM_IDLE
    seconds without a chunk. One client (its API key, else its address) may have
    AFFIRL_MAX_STREAMS_PER_CLIENT open at once.

    Args:
        body (StreamOpenRequest): What a stream follows: the objects (as in a demonstration/v1)
            and what its chunks
            carry (its level); the model, method and level it is recognised with.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | StreamOut]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: StreamOpenRequest,
) -> ProblemDetails | StreamOut | None:
    """Open a stream

     Open a stream of frames (or segments) about ``objects``, recognised with ``model``
    and ``method`` at ``level``.
    Streams are shared by the service's workers; one expires after AFFIRL_STREAM_IDLE
    seconds without a chunk. One client (its API key, else its address) may have
    AFFIRL_MAX_STREAMS_PER_CLIENT open at once.

    Args:
        body (StreamOpenRequest): What a stream follows: the objects (as in a demonstration/v1)
            and what its chunks
            carry (its level); the model, method and level it is recognised with.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | StreamOut
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed

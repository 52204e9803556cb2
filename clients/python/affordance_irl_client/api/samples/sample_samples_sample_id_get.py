from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.demonstration import Demonstration
from ...models.problem_details import ProblemDetails
from ...types import Response


def _get_kwargs(
    sample_id: str,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/samples/{sample_id}".format(
            sample_id=quote(str(sample_id), safe=""),
        ),
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Demonstration | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = Demonstration.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = ProblemDetails.from_dict(response.json())

        return response_401

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Demonstration | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    sample_id: str,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Demonstration | ProblemDetails]:
    """One demonstration of the bundled sample

     The file as bundled, ready to send to ``/recognize``.

    Args:
        sample_id (str): the demonstration's id

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Demonstration | ProblemDetails]
    """

    kwargs = _get_kwargs(
        sample_id=sample_id,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    sample_id: str,
    *,
    client: AuthenticatedClient | Client,
) -> Demonstration | ProblemDetails | None:
    """One demonstration of the bundled sample

     The file as bundled, ready to send to ``/recognize``.

    Args:
        sample_id (str): the demonstration's id

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Demonstration | ProblemDetails
    """

    return sync_detailed(
        sample_id=sample_id,
        client=client,
    ).parsed


async def asyncio_detailed(
    sample_id: str,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Demonstration | ProblemDetails]:
    """One demonstration of the bundled sample

     The file as bundled, ready to send to ``/recognize``.

    Args:
        sample_id (str): the demonstration's id

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Demonstration | ProblemDetails]
    """

    kwargs = _get_kwargs(
        sample_id=sample_id,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    sample_id: str,
    *,
    client: AuthenticatedClient | Client,
) -> Demonstration | ProblemDetails | None:
    """One demonstration of the bundled sample

     The file as bundled, ready to send to ``/recognize``.

    Args:
        sample_id (str): the demonstration's id

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Demonstration | ProblemDetails
    """

    return (
        await asyncio_detailed(
            sample_id=sample_id,
            client=client,
        )
    ).parsed

from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.object_knowledge_out import ObjectKnowledgeOut
from ...models.problem_details import ProblemDetails
from ...types import Response


def _get_kwargs(
    object_type: str,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/ontology/objects/{object_type}".format(
            object_type=quote(str(object_type), safe=""),
        ),
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ObjectKnowledgeOut | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = ObjectKnowledgeOut.from_dict(response.json())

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

    if response.status_code == 503:
        response_503 = ProblemDetails.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ObjectKnowledgeOut | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    object_type: str,
    *,
    client: AuthenticatedClient | Client,
) -> Response[ObjectKnowledgeOut | ProblemDetails]:
    """Properties and classes of an object type

     O-PrO's values, parts, told and inferred classes, and the affordances they offer.

    Args:
        object_type (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ObjectKnowledgeOut | ProblemDetails]
    """

    kwargs = _get_kwargs(
        object_type=object_type,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    object_type: str,
    *,
    client: AuthenticatedClient | Client,
) -> ObjectKnowledgeOut | ProblemDetails | None:
    """Properties and classes of an object type

     O-PrO's values, parts, told and inferred classes, and the affordances they offer.

    Args:
        object_type (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ObjectKnowledgeOut | ProblemDetails
    """

    return sync_detailed(
        object_type=object_type,
        client=client,
    ).parsed


async def asyncio_detailed(
    object_type: str,
    *,
    client: AuthenticatedClient | Client,
) -> Response[ObjectKnowledgeOut | ProblemDetails]:
    """Properties and classes of an object type

     O-PrO's values, parts, told and inferred classes, and the affordances they offer.

    Args:
        object_type (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ObjectKnowledgeOut | ProblemDetails]
    """

    kwargs = _get_kwargs(
        object_type=object_type,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    object_type: str,
    *,
    client: AuthenticatedClient | Client,
) -> ObjectKnowledgeOut | ProblemDetails | None:
    """Properties and classes of an object type

     O-PrO's values, parts, told and inferred classes, and the affordances they offer.

    Args:
        object_type (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ObjectKnowledgeOut | ProblemDetails
    """

    return (
        await asyncio_detailed(
            object_type=object_type,
            client=client,
        )
    ).parsed

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.demonstration_schema_schemas_demonstration_v1_json_get_response_demonstration_schema_schemas_demonstration_v1_json_get import (
    DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet,
)
from ...types import Response


def _get_kwargs() -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/schemas/demonstration-v1.json",
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet | None:
    if response.status_code == 200:
        response_200 = DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet.from_dict(
            response.json()
        )

        return response_200

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
) -> Response[DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet]:
    """The demonstration/v1 format as JSON Schema

     The JSON Schema of demonstration/v1 (draft 2020-12), generated from the model the
    service validates with; docs/demonstration-v1.md in the repository explains every field.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet]
    """

    kwargs = _get_kwargs()

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
) -> DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet | None:
    """The demonstration/v1 format as JSON Schema

     The JSON Schema of demonstration/v1 (draft 2020-12), generated from the model the
    service validates with; docs/demonstration-v1.md in the repository explains every field.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet
    """

    return sync_detailed(
        client=client,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
) -> Response[DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet]:
    """The demonstration/v1 format as JSON Schema

     The JSON Schema of demonstration/v1 (draft 2020-12), generated from the model the
    service validates with; docs/demonstration-v1.md in the repository explains every field.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet]
    """

    kwargs = _get_kwargs()

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
) -> DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet | None:
    """The demonstration/v1 format as JSON Schema

     The JSON Schema of demonstration/v1 (draft 2020-12), generated from the model the
    service validates with; docs/demonstration-v1.md in the repository explains every field.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet
    """

    return (
        await asyncio_detailed(
            client=client,
        )
    ).parsed

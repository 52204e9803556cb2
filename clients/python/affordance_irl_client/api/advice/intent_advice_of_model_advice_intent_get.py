from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.intent_advice_of_model_advice_intent_get_level_type_0 import IntentAdviceOfModelAdviceIntentGetLevelType0
from ...models.intent_advice_response import IntentAdviceResponse
from ...models.problem_details import ProblemDetails
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    model: str | Unset = "default",
    level: IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["model"] = model

    json_level: None | str | Unset
    if isinstance(level, Unset):
        json_level = UNSET
    elif isinstance(level, IntentAdviceOfModelAdviceIntentGetLevelType0):
        json_level = level.value
    else:
        json_level = level
    params["level"] = json_level

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/advice/intent",
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> IntentAdviceResponse | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = IntentAdviceResponse.from_dict(response.json())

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

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[IntentAdviceResponse | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    model: str | Unset = "default",
    level: IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset = UNSET,
) -> Response[IntentAdviceResponse | ProblemDetails]:
    """Intent advice of a model: AHP matrices, priorities, consistency

    Args:
        model (str | Unset): model id Default: 'default'.
        level (IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset): one level (default:
            all)

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[IntentAdviceResponse | ProblemDetails]
    """

    kwargs = _get_kwargs(
        model=model,
        level=level,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    model: str | Unset = "default",
    level: IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset = UNSET,
) -> IntentAdviceResponse | ProblemDetails | None:
    """Intent advice of a model: AHP matrices, priorities, consistency

    Args:
        model (str | Unset): model id Default: 'default'.
        level (IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset): one level (default:
            all)

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        IntentAdviceResponse | ProblemDetails
    """

    return sync_detailed(
        client=client,
        model=model,
        level=level,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    model: str | Unset = "default",
    level: IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset = UNSET,
) -> Response[IntentAdviceResponse | ProblemDetails]:
    """Intent advice of a model: AHP matrices, priorities, consistency

    Args:
        model (str | Unset): model id Default: 'default'.
        level (IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset): one level (default:
            all)

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[IntentAdviceResponse | ProblemDetails]
    """

    kwargs = _get_kwargs(
        model=model,
        level=level,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    model: str | Unset = "default",
    level: IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset = UNSET,
) -> IntentAdviceResponse | ProblemDetails | None:
    """Intent advice of a model: AHP matrices, priorities, consistency

    Args:
        model (str | Unset): model id Default: 'default'.
        level (IntentAdviceOfModelAdviceIntentGetLevelType0 | None | Unset): one level (default:
            all)

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        IntentAdviceResponse | ProblemDetails
    """

    return (
        await asyncio_detailed(
            client=client,
            model=model,
            level=level,
        )
    ).parsed

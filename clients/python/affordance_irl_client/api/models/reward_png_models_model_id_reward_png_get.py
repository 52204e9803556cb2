from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.reward_png_models_model_id_reward_png_get_level_type_0 import (
    RewardPngModelsModelIdRewardPngGetLevelType0,
)
from ...types import UNSET, Response, Unset


def _get_kwargs(
    model_id: str,
    *,
    level: None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_level: None | str | Unset
    if isinstance(level, Unset):
        json_level = UNSET
    elif isinstance(level, RewardPngModelsModelIdRewardPngGetLevelType0):
        json_level = level.value
    else:
        json_level = level
    params["level"] = json_level

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/models/{model_id}/reward.png".format(
            model_id=quote(str(model_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ProblemDetails | None:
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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    model_id: str,
    *,
    client: AuthenticatedClient | Client,
    level: None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset = UNSET,
) -> Response[ProblemDetails]:
    """Plot of the model's reward weights

    Args:
        model_id (str): model id
        level (None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset): default: the most
            abstract

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails]
    """

    kwargs = _get_kwargs(
        model_id=model_id,
        level=level,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    model_id: str,
    *,
    client: AuthenticatedClient | Client,
    level: None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset = UNSET,
) -> ProblemDetails | None:
    """Plot of the model's reward weights

    Args:
        model_id (str): model id
        level (None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset): default: the most
            abstract

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails
    """

    return sync_detailed(
        model_id=model_id,
        client=client,
        level=level,
    ).parsed


async def asyncio_detailed(
    model_id: str,
    *,
    client: AuthenticatedClient | Client,
    level: None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset = UNSET,
) -> Response[ProblemDetails]:
    """Plot of the model's reward weights

    Args:
        model_id (str): model id
        level (None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset): default: the most
            abstract

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails]
    """

    kwargs = _get_kwargs(
        model_id=model_id,
        level=level,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    model_id: str,
    *,
    client: AuthenticatedClient | Client,
    level: None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset = UNSET,
) -> ProblemDetails | None:
    """Plot of the model's reward weights

    Args:
        model_id (str): model id
        level (None | RewardPngModelsModelIdRewardPngGetLevelType0 | Unset): default: the most
            abstract

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails
    """

    return (
        await asyncio_detailed(
            model_id=model_id,
            client=client,
            level=level,
        )
    ).parsed

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.recognize_recognize_post_level_type_0 import RecognizeRecognizePostLevelType0
from ...models.recognize_recognize_post_method_type_0 import RecognizeRecognizePostMethodType0
from ...models.recognize_request import RecognizeRequest
from ...models.recognize_response import RecognizeResponse
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: RecognizeRequest,
    model: None | str | Unset = UNSET,
    method: None | RecognizeRecognizePostMethodType0 | Unset = UNSET,
    level: None | RecognizeRecognizePostLevelType0 | Unset = UNSET,
    explain: bool | Unset = False,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    params: dict[str, Any] = {}

    json_model: None | str | Unset
    if isinstance(model, Unset):
        json_model = UNSET
    else:
        json_model = model
    params["model"] = json_model

    json_method: None | str | Unset
    if isinstance(method, Unset):
        json_method = UNSET
    elif isinstance(method, RecognizeRecognizePostMethodType0):
        json_method = method.value
    else:
        json_method = method
    params["method"] = json_method

    json_level: None | str | Unset
    if isinstance(level, Unset):
        json_level = UNSET
    elif isinstance(level, RecognizeRecognizePostLevelType0):
        json_level = level.value
    else:
        json_level = level
    params["level"] = json_level

    params["explain"] = explain

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/recognize",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | RecognizeResponse | None:
    if response.status_code == 200:
        response_200 = RecognizeResponse.from_dict(response.json())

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
) -> Response[ProblemDetails | RecognizeResponse]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RecognizeRequest,
    model: None | str | Unset = UNSET,
    method: None | RecognizeRecognizePostMethodType0 | Unset = UNSET,
    level: None | RecognizeRecognizePostLevelType0 | Unset = UNSET,
    explain: bool | Unset = False,
) -> Response[ProblemDetails | RecognizeResponse]:
    """Recognise the intent of a demonstration

     Rank the intents of a model for a demonstration/v1 (any level).

    The body is ``{"demonstration": {...}, "model": ..., "method": ..., "level": ...}`` or a
    bare demonstration/v1 document (``curl --json @demo.json``), options then in the query
    string. The demonstration's own ``intent`` label is echoed, never used.

    Args:
        model (None | str | Unset): used when the body has none
        method (None | RecognizeRecognizePostMethodType0 | Unset): used when the body has none
        level (None | RecognizeRecognizePostLevelType0 | Unset): used when the body has none
        explain (bool | Unset): also the demonstration's own reward weights (see the body's)
            Default: False.
        body (RecognizeRequest): A demonstration to recognise, with options. A bare
            ``demonstration/v1`` document is
            accepted as the whole body too (options then come from the query string).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RecognizeResponse]
    """

    kwargs = _get_kwargs(
        body=body,
        model=model,
        method=method,
        level=level,
        explain=explain,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    body: RecognizeRequest,
    model: None | str | Unset = UNSET,
    method: None | RecognizeRecognizePostMethodType0 | Unset = UNSET,
    level: None | RecognizeRecognizePostLevelType0 | Unset = UNSET,
    explain: bool | Unset = False,
) -> ProblemDetails | RecognizeResponse | None:
    """Recognise the intent of a demonstration

     Rank the intents of a model for a demonstration/v1 (any level).

    The body is ``{"demonstration": {...}, "model": ..., "method": ..., "level": ...}`` or a
    bare demonstration/v1 document (``curl --json @demo.json``), options then in the query
    string. The demonstration's own ``intent`` label is echoed, never used.

    Args:
        model (None | str | Unset): used when the body has none
        method (None | RecognizeRecognizePostMethodType0 | Unset): used when the body has none
        level (None | RecognizeRecognizePostLevelType0 | Unset): used when the body has none
        explain (bool | Unset): also the demonstration's own reward weights (see the body's)
            Default: False.
        body (RecognizeRequest): A demonstration to recognise, with options. A bare
            ``demonstration/v1`` document is
            accepted as the whole body too (options then come from the query string).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RecognizeResponse
    """

    return sync_detailed(
        client=client,
        body=body,
        model=model,
        method=method,
        level=level,
        explain=explain,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RecognizeRequest,
    model: None | str | Unset = UNSET,
    method: None | RecognizeRecognizePostMethodType0 | Unset = UNSET,
    level: None | RecognizeRecognizePostLevelType0 | Unset = UNSET,
    explain: bool | Unset = False,
) -> Response[ProblemDetails | RecognizeResponse]:
    """Recognise the intent of a demonstration

     Rank the intents of a model for a demonstration/v1 (any level).

    The body is ``{"demonstration": {...}, "model": ..., "method": ..., "level": ...}`` or a
    bare demonstration/v1 document (``curl --json @demo.json``), options then in the query
    string. The demonstration's own ``intent`` label is echoed, never used.

    Args:
        model (None | str | Unset): used when the body has none
        method (None | RecognizeRecognizePostMethodType0 | Unset): used when the body has none
        level (None | RecognizeRecognizePostLevelType0 | Unset): used when the body has none
        explain (bool | Unset): also the demonstration's own reward weights (see the body's)
            Default: False.
        body (RecognizeRequest): A demonstration to recognise, with options. A bare
            ``demonstration/v1`` document is
            accepted as the whole body too (options then come from the query string).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RecognizeResponse]
    """

    kwargs = _get_kwargs(
        body=body,
        model=model,
        method=method,
        level=level,
        explain=explain,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: RecognizeRequest,
    model: None | str | Unset = UNSET,
    method: None | RecognizeRecognizePostMethodType0 | Unset = UNSET,
    level: None | RecognizeRecognizePostLevelType0 | Unset = UNSET,
    explain: bool | Unset = False,
) -> ProblemDetails | RecognizeResponse | None:
    """Recognise the intent of a demonstration

     Rank the intents of a model for a demonstration/v1 (any level).

    The body is ``{"demonstration": {...}, "model": ..., "method": ..., "level": ...}`` or a
    bare demonstration/v1 document (``curl --json @demo.json``), options then in the query
    string. The demonstration's own ``intent`` label is echoed, never used.

    Args:
        model (None | str | Unset): used when the body has none
        method (None | RecognizeRecognizePostMethodType0 | Unset): used when the body has none
        level (None | RecognizeRecognizePostLevelType0 | Unset): used when the body has none
        explain (bool | Unset): also the demonstration's own reward weights (see the body's)
            Default: False.
        body (RecognizeRequest): A demonstration to recognise, with options. A bare
            ``demonstration/v1`` document is
            accepted as the whole body too (options then come from the query string).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RecognizeResponse
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            model=model,
            method=method,
            level=level,
            explain=explain,
        )
    ).parsed

from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.action_advice_request import ActionAdviceRequest
from ...models.action_advice_response import ActionAdviceResponse
from ...models.problem_details import ProblemDetails
from ...types import Response


def _get_kwargs(
    *,
    body: ActionAdviceRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/advice/action",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ActionAdviceResponse | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = ActionAdviceResponse.from_dict(response.json())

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
) -> Response[ActionAdviceResponse | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: ActionAdviceRequest,
) -> Response[ActionAdviceResponse | ProblemDetails]:
    """Action advice: MLN marginals of a segment's action and affordances

     The base action of one segment and each object's affordance, as MLN marginals.

    Give the segment's objects (a demonstration's list of ``{id, type}``, or a map id ->
    type) and exactly one of: its per-frame QDC ``relations``, its metric ``frames``
    (+ ``units``), or an SCAE ``summary``.

    A segment is read as ``/recognize`` reads each state of a trajectory: its summary reads
    its own frames and the frame before it (``previous_relations``, ``previous_frame``) for
    the contacts made or broken, the approach and the retreat, and the MLN is given the
    action of the state before (``previous_action``). With a step of a trajectory's frames,
    the frame before it, the previous step's action and the trajectory's objects (those the
    activity handles), the answer is that step's. Without them, the segment is read as a
    first state; ``context`` says which context the answer assumed.

    Args:
        body (ActionAdviceRequest): One segment: its objects and exactly one of its per-frame
            relations, its metric frames
            (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
            context the recogniser reads it in: the frame before it and the action of the state
            before.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ActionAdviceResponse | ProblemDetails]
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
    body: ActionAdviceRequest,
) -> ActionAdviceResponse | ProblemDetails | None:
    """Action advice: MLN marginals of a segment's action and affordances

     The base action of one segment and each object's affordance, as MLN marginals.

    Give the segment's objects (a demonstration's list of ``{id, type}``, or a map id ->
    type) and exactly one of: its per-frame QDC ``relations``, its metric ``frames``
    (+ ``units``), or an SCAE ``summary``.

    A segment is read as ``/recognize`` reads each state of a trajectory: its summary reads
    its own frames and the frame before it (``previous_relations``, ``previous_frame``) for
    the contacts made or broken, the approach and the retreat, and the MLN is given the
    action of the state before (``previous_action``). With a step of a trajectory's frames,
    the frame before it, the previous step's action and the trajectory's objects (those the
    activity handles), the answer is that step's. Without them, the segment is read as a
    first state; ``context`` says which context the answer assumed.

    Args:
        body (ActionAdviceRequest): One segment: its objects and exactly one of its per-frame
            relations, its metric frames
            (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
            context the recogniser reads it in: the frame before it and the action of the state
            before.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ActionAdviceResponse | ProblemDetails
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: ActionAdviceRequest,
) -> Response[ActionAdviceResponse | ProblemDetails]:
    """Action advice: MLN marginals of a segment's action and affordances

     The base action of one segment and each object's affordance, as MLN marginals.

    Give the segment's objects (a demonstration's list of ``{id, type}``, or a map id ->
    type) and exactly one of: its per-frame QDC ``relations``, its metric ``frames``
    (+ ``units``), or an SCAE ``summary``.

    A segment is read as ``/recognize`` reads each state of a trajectory: its summary reads
    its own frames and the frame before it (``previous_relations``, ``previous_frame``) for
    the contacts made or broken, the approach and the retreat, and the MLN is given the
    action of the state before (``previous_action``). With a step of a trajectory's frames,
    the frame before it, the previous step's action and the trajectory's objects (those the
    activity handles), the answer is that step's. Without them, the segment is read as a
    first state; ``context`` says which context the answer assumed.

    Args:
        body (ActionAdviceRequest): One segment: its objects and exactly one of its per-frame
            relations, its metric frames
            (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
            context the recogniser reads it in: the frame before it and the action of the state
            before.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ActionAdviceResponse | ProblemDetails]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: ActionAdviceRequest,
) -> ActionAdviceResponse | ProblemDetails | None:
    """Action advice: MLN marginals of a segment's action and affordances

     The base action of one segment and each object's affordance, as MLN marginals.

    Give the segment's objects (a demonstration's list of ``{id, type}``, or a map id ->
    type) and exactly one of: its per-frame QDC ``relations``, its metric ``frames``
    (+ ``units``), or an SCAE ``summary``.

    A segment is read as ``/recognize`` reads each state of a trajectory: its summary reads
    its own frames and the frame before it (``previous_relations``, ``previous_frame``) for
    the contacts made or broken, the approach and the retreat, and the MLN is given the
    action of the state before (``previous_action``). With a step of a trajectory's frames,
    the frame before it, the previous step's action and the trajectory's objects (those the
    activity handles), the answer is that step's. Without them, the segment is read as a
    first state; ``context`` says which context the answer assumed.

    Args:
        body (ActionAdviceRequest): One segment: its objects and exactly one of its per-frame
            relations, its metric frames
            (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
            context the recogniser reads it in: the frame before it and the action of the state
            before.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ActionAdviceResponse | ProblemDetails
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed

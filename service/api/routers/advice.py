"""``/advice/*``: the Advisor's four advices (state, action, reward, intent)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query

from service.api.bodies import ProblemRoute
from service.api.deps import AdviceDep, ReadKey
from service.api.routers import problems
from service.api.schemas import (
    ActionAdviceRequest,
    ActionAdviceResponse,
    IntentAdviceOut,
    IntentAdviceRequest,
    IntentAdviceResponse,
    Level,
    ModelId,
    RewardAdviceRequest,
    RewardAdviceResponse,
    StateAdviceResponse,
    StateRequest,
    StateResponse,
)

router = APIRouter(
    prefix="/advice",
    tags=["advice"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401, 408, 413, 415, 422, 503),
)


@router.post(
    "/action",
    response_model=ActionAdviceResponse,
    responses=problems(404),
    summary="Action advice: MLN marginals of a segment's action and affordances",
)
def action_advice(body: ActionAdviceRequest, advice: AdviceDep) -> ActionAdviceResponse:
    """The base action of one segment and each object's affordance, as MLN marginals.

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
    """
    return advice.action_advice(body)


@router.get(
    "/state",
    response_model=StateAdviceResponse,
    summary="State advice: the QDC vocabulary and region boundaries",
)
def state_advice(advice: AdviceDep) -> StateAdviceResponse:
    """The QDC relations, nearest first, and their upper bounds for every unit."""
    return advice.state_advice()


@router.post(
    "/state",
    response_model=StateResponse,
    responses=problems(404),
    summary="Metric frames -> per-frame relations and symbolic segmentation",
)
def state(body: StateRequest, advice: AdviceDep) -> StateResponse:
    """Abstract metric frames into QDC relations and segment them into symbolic states."""
    return advice.state(body)


@router.post(
    "/reward",
    response_model=RewardAdviceResponse,
    responses=problems(404),
    summary="Reward advice: one-shot initial reward weights",
)
def reward_advice(body: RewardAdviceRequest, advice: AdviceDep) -> RewardAdviceResponse:
    """Initial reward weights for demonstrations of one intent, from the first trajectory.

    The learner's form sends an ``episode`` (the CA-MDP features along a trajectory).
    """
    return advice.reward_advice(body)


@router.get(
    "/intent",
    response_model=IntentAdviceResponse,
    responses=problems(404),
    summary="Intent advice of a model: AHP matrices, priorities, consistency",
)
def intent_advice_of_model(
    advice: AdviceDep,
    model: Annotated[ModelId, Query(description="model id")] = "default",
    level: Annotated[Level | None, Query(description="one level (default: all)")] = None,
) -> IntentAdviceResponse:
    return advice.intent_advice_for(model, level)


@router.post(
    "/intent", response_model=IntentAdviceOut, summary="Intent advice for given reward weights"
)
def intent_advice(body: IntentAdviceRequest, advice: AdviceDep) -> IntentAdviceOut:
    """Saaty pairwise comparisons of intents under each criterion, from their weights."""
    return advice.intent_advice(body)

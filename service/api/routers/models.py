"""``/models``: stored intent models; training runs as a background job (``/jobs``)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Query, Request, Response, status

from service.api import admission
from service.api.bodies import ProblemRoute
from service.api.deps import ModelsDep, ReadKey, TrainingDep, WriteKey
from service.api.routers import problems
from service.api.schemas import JobOut, Level, ModelDetail, ModelList, TrainRequest

router = APIRouter(
    prefix="/models", tags=["models"], route_class=ProblemRoute, responses=problems(401, 503)
)

ModelPath = Annotated[str, Path(max_length=64, description="model id")]


@router.post(
    "",
    response_model=JobOut,
    status_code=status.HTTP_202_ACCEPTED,
    dependencies=[WriteKey],
    responses=problems(403, 404, 408, 409, 413, 415, 422),
    summary="Train a model from demonstrations (background job)",
)
def train(
    body: TrainRequest, training: TrainingDep, response: Response, request: Request
) -> JobOut:
    """Start training; poll the returned job (``Location``) until it succeeds or fails.

    The model is stored (atomically) only when training succeeds. The id ``default`` is
    reserved; an existing id needs ``"replace": true``.
    """
    # The job holds the uploaded demonstrations until it ends, so their admission does too.
    release = admission.keep(request.scope)
    try:
        job = training.submit(body, done=release)
    except BaseException:
        release()
        raise
    response.headers["Location"] = f"/jobs/{job.id}"
    return job


@router.get("", response_model=ModelList, dependencies=[ReadKey], summary="Stored models")
def list_models(models: ModelsDep) -> ModelList:
    """Every model in the store's manifest; refused ones (corrupt files) with the reason."""
    return models.list_models()


@router.get(
    "/{model_id}",
    response_model=ModelDetail,
    dependencies=[ReadKey],
    responses=problems(404, 422),
    summary="A model's intents, weights and training data",
)
def model_detail(model_id: ModelPath, models: ModelsDep) -> ModelDetail:
    return models.detail(model_id)


@router.get(
    "/{model_id}/reward.png",
    dependencies=[ReadKey],
    response_class=Response,
    responses={
        200: {"content": {"image/png": {}}, "description": "PNG bar charts"},
        **problems(404, 422),
    },
    summary="Plot of the model's reward weights",
)
def reward_png(
    model_id: ModelPath,
    models: ModelsDep,
    level: Annotated[Level | None, Query(description="default: the most abstract")] = None,
) -> Response:
    return Response(models.reward_png(model_id, level), media_type="image/png")


@router.delete(
    "/{model_id}",
    status_code=status.HTTP_204_NO_CONTENT,
    response_class=Response,
    dependencies=[WriteKey],
    responses=problems(403, 404, 409, 422),
    summary="Delete a stored model (not the default one)",
)
def delete_model(model_id: ModelPath, models: ModelsDep) -> Response:
    models.delete(model_id)
    return Response(status_code=status.HTTP_204_NO_CONTENT)

"""``/jobs/{id}``: the state of a training job."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path

from service.api.bodies import ProblemRoute
from service.api.deps import ReadKey, TrainingDep
from service.api.routers import problems
from service.api.schemas import JobOut

router = APIRouter(
    prefix="/jobs",
    tags=["models"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401, 404, 422, 503),
)


@router.get("/{job_id}", response_model=JobOut, summary="State, progress and error of a job")
def job(job_id: Annotated[str, Path(max_length=64)], training: TrainingDep) -> JobOut:
    """``queued`` -> ``running`` -> ``succeeded`` (``result`` links the model) or ``failed``
    (``error`` is a problem document)."""
    return training.job(job_id)

"""``/health`` (liveness: the process answers) and ``/ready`` (it can do its work)."""

from __future__ import annotations

import anyio
from fastapi import APIRouter
from fastapi.responses import Response

from service.api.bodies import ProblemRoute
from service.api.deps import BackendDep
from service.api.problems import problem_response
from service.api.routers import problems
from service.api.schemas import Health, Ready

router = APIRouter(tags=["health"], route_class=ProblemRoute)


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("affordance-irl")
    except PackageNotFoundError:
        return "0.0.0"


VERSION = _version()


@router.get("/health", response_model=Health, summary="Liveness")
async def health() -> Health:
    # async and dependency-free: answers even while every worker thread is busy.
    return Health(version=VERSION)


@router.get("/ready", response_model=Ready, responses=problems(503), summary="Readiness")
async def ready(backend: BackendDep) -> Ready | Response:
    """Ready when the ontology is reasoned, the MLNs are loaded and the default model is
    present; otherwise 503 with the same checks."""
    # The checks may read the store or ask a remote Advisor, so they run in a thread; the
    # rest runs on the event loop (a sync endpoint would cross to the thread pool and back
    # twice, once more to validate the answer, each crossing a wait for the GIL under load).
    result = await anyio.to_thread.run_sync(backend.readiness)
    if result.ready:
        return result
    return problem_response(
        503,
        "not ready yet: see checks",
        title="Not ready",
        slug="not-ready",
        instance="/ready",
        checks=result.checks,
        ready=False,
        headers={"Retry-After": "2"},
        retry_after=2,
    )

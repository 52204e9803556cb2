"""``POST /recognize``: the intent behind a demonstration."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query

from service.api.bodies import ProblemRoute
from service.api.deps import ReadKey, RecognitionDep
from service.api.routers import problems
from service.api.schemas import Level, Method, ModelId, RecognizeRequest, RecognizeResponse

router = APIRouter(
    tags=["recognition"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401, 408, 413, 415, 422),
)


@router.post(
    "/recognize",
    response_model=RecognizeResponse,
    responses=problems(404, 503),
    summary="Recognise the intent of a demonstration",
)
def recognize(
    body: RecognizeRequest,
    recognition: RecognitionDep,
    model: Annotated[ModelId | None, Query(description="used when the body has none")] = None,
    method: Annotated[Method | None, Query(description="used when the body has none")] = None,
    level: Annotated[Level | None, Query(description="used when the body has none")] = None,
    explain: Annotated[
        bool, Query(description="also the demonstration's own reward weights (see the body's)")
    ] = False,
) -> RecognizeResponse:
    """Rank the intents of a model for a demonstration/v1 (any level).

    The body is ``{"demonstration": {...}, "model": ..., "method": ..., "level": ...}`` or a
    bare demonstration/v1 document (``curl --json @demo.json``), options then in the query
    string. The demonstration's own ``intent`` label is echoed, never used.
    """
    options: dict[str, str | bool | None] = {"model": model, "method": method, "level": level}
    missing = {k: v for k, v in options.items() if v is not None and getattr(body, k) is None}
    if explain:
        missing["explain"] = True
    # Sync handler on purpose: the work is CPU-bound and runs in FastAPI's thread pool.
    return recognition.recognize(body.model_copy(update=missing) if missing else body)

"""``/ontology/*``: O-PrO object types, their properties and reasoned classes."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path

from service.api.bodies import ProblemRoute
from service.api.deps import AdviceDep, ReadKey
from service.api.routers import problems
from service.api.schemas import ObjectKnowledgeOut, ObjectTypes

router = APIRouter(
    prefix="/ontology",
    tags=["ontology"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401, 503),
)


@router.get("/objects", response_model=ObjectTypes, summary="Known object types")
def object_types(advice: AdviceDep) -> ObjectTypes:
    return advice.object_types()


@router.get(
    "/objects/{object_type}",
    response_model=ObjectKnowledgeOut,
    responses=problems(404, 422),
    summary="Properties and classes of an object type",
)
def object_knowledge(
    object_type: Annotated[str, Path(max_length=64)], advice: AdviceDep
) -> ObjectKnowledgeOut:
    """O-PrO's values, parts, told and inferred classes, and the affordances they offer."""
    return advice.object_knowledge(object_type)

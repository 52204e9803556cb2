"""``/worlds``: the worlds the service serves, with their vocabularies."""

from __future__ import annotations

from fastapi import APIRouter

from service.api.bodies import ProblemRoute
from service.api.deps import BackendDep, ReadKey
from service.api.routers import problems
from service.api.schemas import WorldList, WorldOut

router = APIRouter(
    prefix="/worlds",
    tags=["worlds"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401),
)


@router.get("", response_model=WorldList, summary="The served worlds and their vocabularies")
def worlds(backend: BackendDep) -> WorldList:
    """Each world's intents, object types, actions and affordances (with their aliases): what
    a demonstration for a model of that world may name."""
    context = backend.context
    return WorldList(
        worlds=[
            WorldOut(**w.vocabulary(), default=w == context.world) for w in context.worlds.values()
        ]
    )

"""``/samples``: the bundled sample's demonstrations, to try the service with."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Response

from service.api.bodies import ProblemRoute
from service.api.deps import ReadKey, SamplesDep
from service.api.routers import problems
from service.api.schemas import SampleList

router = APIRouter(
    prefix="/samples",
    tags=["samples"],
    route_class=ProblemRoute,
    dependencies=[ReadKey],
    responses=problems(401),
)


@router.get("", response_model=SampleList, summary="The bundled sample's demonstrations")
def list_samples(samples: SamplesDep) -> SampleList:
    """Each demonstration of the bundled CAD-120 sample: its intent label, subject, levels,
    objects and frames."""
    return samples.list_samples()


@router.get(
    "/{sample_id}",
    response_class=Response,
    responses={
        200: {
            "description": "the demonstration/v1 document, as bundled",
            "content": {
                "application/json": {"schema": {"$ref": "#/components/schemas/Demonstration"}}
            },
        },
        **problems(404, 422),
    },
    summary="One demonstration of the bundled sample",
)
def sample(
    sample_id: Annotated[str, Path(max_length=64, description="the demonstration's id")],
    samples: SamplesDep,
) -> Response:
    """The file as bundled, ready to send to ``/recognize``."""
    return Response(samples.document(sample_id), media_type="application/json")

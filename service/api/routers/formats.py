"""``/schemas/demonstration-v1.json``: the JSON Schema of the interchange format."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from service.api.bodies import ProblemRoute
from service.demonstration import json_schema

router = APIRouter(tags=["formats"], route_class=ProblemRoute)


@router.get(
    "/schemas/demonstration-v1.json",
    summary="The demonstration/v1 format as JSON Schema",
    response_model=dict[str, Any],
)
async def demonstration_schema() -> dict[str, Any]:
    """The JSON Schema of demonstration/v1 (draft 2020-12), generated from the model the
    service validates with; docs/demonstration-v1.md in the repository explains every field."""
    return json_schema()

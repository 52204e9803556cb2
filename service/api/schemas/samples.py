"""``/samples``: the bundled demonstrations."""

from __future__ import annotations

from pydantic import Field

from service.api.schemas.base import Response
from service.demonstration import DemoObject
from service.domain import Level


class SampleSummary(Response):
    """One demonstration of a served world's bundled sample (``GET /samples/{id}`` gives
    it)."""

    id: str = Field(description="the demonstration's id")
    intent: str | None = Field(description="its intent label (echoed by /recognize, never read)")
    subject: str | None
    levels: list[Level] = Field(description="the levels it carries, most concrete first")
    objects: list[DemoObject]
    first_frame: int
    last_frame: int
    bytes: int = Field(description="size of the demonstration/v1 document")
    world: str = Field(description="the world it is of (GET /worlds)")
    model: str = Field(description="the model the service trained from this world's sample")


class SampleList(Response):
    samples: list[SampleSummary]

"""``/worlds``: the served worlds and their vocabularies."""

from __future__ import annotations

from pydantic import Field

from service.api.schemas.base import Response


class WorldOut(Response):
    """One served world: the names a demonstration of it may give (a model of the world
    refuses any other, 422 naming these) and what its labels and affordances are."""

    name: str = Field(description="the world's name (a model records it; POST /models takes it)")
    title: str
    default: bool = Field(description="whether it is the default model's and the Advisor's")
    intents: list[str]
    object_types: list[str] = Field(description="the object types its O-PrO module describes")
    actions: list[str] = Field(description="its base actions")
    action_aliases: dict[str, str] = Field(description="alias -> the action it stands for")
    idle_action: str = Field(description="the action of a segment where nothing is done")
    affordances: list[str]
    affordance_aliases: dict[str, str]
    reward_affordances: list[str] = Field(description="the affordances the reward counts")
    labels: list[str] = Field(
        description="the dataset labels its conventions read (e.g. Breakfast's put_egg2plate)"
    )


class WorldList(Response):
    worlds: list[WorldOut]

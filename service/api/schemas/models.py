"""``/models`` and ``/jobs``: training and the stored models."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field

from service.api.schemas.base import WORLD_RULE, ModelId, Request, Response
from service.demonstration import Demonstration
from service.domain import Level, Method


class TrainRequest(Request):
    model_config = ConfigDict(
        json_schema_extra={
            "x-affirl-rules": [
                "something to train: a demonstration with an intent label carries a level "
                "asked for (levels; all when none are named)",
                "learnable: learn_mln needs demonstrations with labelled segments and "
                "per-frame relations, unless only the symbolic level is trained",
                WORLD_RULE,
            ]
        }
    )

    id: ModelId
    demonstrations: list[Demonstration] = Field(
        min_length=1,
        description="the training demonstrations; at least one has an intent label",
        # what JSON Schema can say of something to train: one demonstration is labelled
        json_schema_extra={
            "contains": {
                "required": ["intent"],
                "properties": {"intent": {"type": "string", "minLength": 1}},
            }
        },
    )
    levels: list[Level] | None = Field(
        None, description="levels to train (default: every level the demonstrations carry)"
    )
    description: Annotated[str, Field(max_length=500)] = ""
    method: Method = Field("ahp", description="the model's default ranking method")
    contact_events: bool = Field(
        True,
        description="below the symbolic level, also reward the events SCAE observes: "
        "contacts between objects made, broken and holding at the end, a hand's grasp and "
        "release, an object raised to the head",
    )
    replace: bool = Field(False, description="replace a stored model with the same id")
    world: str | None = Field(
        None,
        min_length=1,
        max_length=32,
        description="the world the demonstrations are of, one the service serves (GET "
        "/worlds); default: its first",
        examples=["cad120"],
    )
    learn_mln: bool = Field(
        False,
        description="below the symbolic level, first learn the MLN weights from the "
        "demonstrations' labelled segments (with per-frame relations), infer the training "
        "trajectories with them and store them in the model, which is then recognised with "
        "them (training.mln says from how many); default: the service's MLNs",
    )


class StoredInfo(Response):
    file: str
    sha256: str
    bytes: int
    stored: str


class ModelSummary(Response):
    id: str
    available: bool
    error: str | None = Field(None, description="why a stored model is refused")
    description: str = ""
    created: str = ""
    intents: list[str] = []
    levels: list[str] = []
    world: str | None = Field(None, description="the world it was learned in (GET /worlds)")
    stored: StoredInfo | None = None


class ModelList(Response):
    models: list[ModelSummary]
    default: str = "default"


class LevelDetail(Response):
    method: str
    beta: float
    gamma: float
    feature_names: list[str]
    weights: dict[str, dict[str, float]] = Field(description="intent -> feature -> weight")
    training: dict[str, Any]


class ModelDetail(Response):
    id: str
    description: str
    created: str
    intents: list[str]
    world: str = Field(description="the world it was learned in (GET /worlds)")
    levels: dict[str, LevelDetail]
    training: dict[str, Any]
    stored: StoredInfo | None = None


class JobOut(Response):
    id: str
    kind: Literal["train"]
    model: str
    state: Literal["queued", "running", "succeeded", "failed"]
    progress: list[str]
    created: str
    started: str | None = None
    finished: str | None = None
    error: dict[str, Any] | None = Field(None, description="a problem document when failed")
    result: dict[str, Any] | None = None
    replica: str | None = Field(
        None, description="the replica that runs it, or ran it last (AFFIRL_REPLICA)"
    )
    attempts: int = Field(
        0,
        description="times a replica started it: more than 1 when another replica took it "
        "over from one that stopped",
    )

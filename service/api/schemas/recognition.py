"""``/recognize``: a demonstration in, the ranking of its intents out."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field, ModelWrapValidatorHandler, PrivateAttr, model_validator

from service.api.schemas.base import WORLD_RULE, ModelId, Request, Response
from service.demonstration import Demonstration, carries_level
from service.domain import Level, Method


class RecognizeRequest(Request):
    """A demonstration to recognise, with options. A bare ``demonstration/v1`` document is
    accepted as the whole body too (options then come from the query string)."""

    # a level named here is one the demonstration carries (the query's level, which JSON
    # Schema cannot relate to the body, likewise: x-affirl-rules)
    model_config = ConfigDict(
        json_schema_extra={
            **carries_level("level", "demonstration"),
            "x-affirl-rules": [
                "carried level: the level asked for, in the body or the query, is one the "
                "demonstration carries (symbolic: segments, qualitative: relations, metric: "
                "frames)",
                WORLD_RULE,
            ],
        }
    )

    demonstration: Demonstration
    model: ModelId | None = Field(None, description="intent model id (default: default)")
    method: Method | None = Field(None, description="ranking method (default: the model's)")
    level: Level | None = Field(
        None,
        description="abstraction level to recognise at, one the demonstration carries "
        "(default: the most abstract it carries). Labels are read only at the symbolic level.",
    )
    explain: bool = Field(
        False,
        description="also fit the demonstration's own MLIRL reward weights (reward_weights), "
        "to set beside the intents': most of a recognition's cost, so off unless asked for",
    )

    @classmethod
    def sent_at(cls, data: Any) -> tuple[str, ...]:
        # A body with the demonstration's own keys and no "demonstration" is the bare form.
        bare = (
            isinstance(data, dict)
            and "demonstration" not in data
            and ("objects" in data or data.get("schema") == "demonstration/v1")
        )
        return ("demonstration",) if bare else ()

    # whether the body was the bare demonstration, so that what is found wrong with it later
    # (a name its model's world lacks) is told at the path the user sent
    _sent_bare: bool = PrivateAttr(False)

    @model_validator(mode="wrap")
    @classmethod
    def _bare(cls, data: Any, handler: ModelWrapValidatorHandler[RecognizeRequest]) -> Any:
        if isinstance(data, RecognizeRequest):  # validated already (FastAPI passes it on)
            return handler(data)
        bare = bool(cls.sent_at(data))
        request = handler({"demonstration": data} if bare else data)
        request._sent_bare = bare
        return request

    @property
    def demonstration_at(self) -> tuple[str, ...]:
        """Where the request has its demonstration, as its faults are told."""
        return ("body",) if self._sent_bare else ("body", "demonstration")


class RankedIntent(Response):
    intent: str
    score: float
    rank: int = Field(description="1 = best; tied intents share a rank")


class Driver(Response):
    feature: str = Field(description="reward feature, e.g. key:movable|after")
    affordance: str
    contribution: float


class StepOut(Response):
    start: int
    end: int
    action: str
    affordances: dict[str, str]
    source: Literal["label", "inference"]
    action_marginals: dict[str, float] | None = None
    affordance_marginals: dict[str, dict[str, float]] | None = None
    summary: dict[str, dict[str, Any]] | None = Field(
        None, description="inferred steps: the SCAE summary of each object's relations"
    )
    provisional: bool = Field(
        False,
        description="streams: the last state, still open (later frames may extend it, cut "
        "it or change its action); always false for a whole demonstration, and at the "
        "symbolic level, whose segments come whole",
    )


class TrajectoryOut(Response):
    demonstration_id: str
    level: Level
    objects: dict[str, str] = Field(description="the objects the trajectory is about")
    untouched: list[str] = Field(
        description="objects of the demonstration the activity does not handle (below the "
        "symbolic level: no hand touches them, nor do they touch an object a hand "
        "touches, for SCAE's minimum duration): left out of the states and the "
        "features"
    )
    steps: list[StepOut]


class Timing(Response):
    total_ms: float
    abstraction_ms: float = Field(description="SCAE and the Advisor's action advice")
    ranking_ms: float = Field(description="MLIRL on the demonstration and the ranking")


class RecognizeResponse(Response):
    demonstration_id: str
    model: str
    method: Method
    level: Level = Field(description="level of the demonstration the trajectory was built at")
    model_level: Level = Field(description="level of the model's recognizer that ranked it")
    intent: str = Field(description="the intent ranked first")
    best: list[str] = Field(description="every intent tied for first place")
    confidence: float | None = Field(
        description="the probability that the top intent is right, calibrated on rankings of "
        "the model's training demonstrations by models that did not learn from them (on parts "
        "of them for a demonstration still going on, a stream before its end); null when the "
        "model has no calibration (too few training demonstrations)",
        ge=0,
        le=1,
    )
    decided: bool = Field(
        description="true when the confidence is at least the service's AFFIRL_DECIDE_AT "
        "(default 0.9) and nothing else stands in the way (see undecided)"
    )
    undecided: str | None = Field(
        None,
        description="why it is not decided: intents tie for first place, no hand handles any "
        "object, no step activates an affordance or an event, the demonstration fits none of "
        "the model's intents (none_of_these), the model has no calibrated confidence, or the "
        "confidence is under AFFIRL_DECIDE_AT",
    )
    none_of_these: bool = Field(
        description="the demonstration fits none of the model's intents: its actions' best "
        "log-likelihood per step under the intents' policies is below what held-out "
        "demonstrations of intents left out of training reached"
    )
    ranking: list[RankedIntent]
    ties: list[list[str]]
    drivers: list[Driver] = Field(description="the features that drove the decision")
    key_object: str | None = Field(
        description="the object the key:* features are about: of the demonstration's objects, "
        "the one whose type the model's training demonstrations list first "
        "(ties: the first listed), so the order of the objects does not matter"
    )
    reward_weights: dict[str, float] | None = Field(
        description="the demonstration's own MLIRL reward weights, by feature, when the "
        "request asked to explain (explain: true); null otherwise"
    )
    trajectory: TrajectoryOut
    details: dict[str, Any] = Field(
        description="likelihood: log-likelihoods; ahp: criteria weights, consistency ratios"
    )
    labelled_intent: str | None = Field(
        None, description="the demonstration's own intent label, echoed; never used"
    )
    warnings: list[str] = Field(
        description="what was changed in the demonstration to resolve a known glitch of real "
        "data instead of refusing it, each naming the field and the change, e.g. "
        "'segments[3].start: 120 moved to 121: the segment started on the frame "
        "segments[2] ends on (a CAD-120 labelling glitch); that frame stays with "
        "segments[2]'; empty when nothing was",
        examples=[[]],
    )
    timing: Timing

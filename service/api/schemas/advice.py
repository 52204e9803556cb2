"""``/advice/*`` and ``/ontology/*``: the Advisor's answers."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import ConfigDict, Field, model_validator

from service.api.schemas.base import (
    WORLD_RULE,
    FiniteFloat,
    Objects,
    QDCLabel,
    Request,
    Response,
    Units,
)
from service.demonstration import (
    NOT_A_BOOLEAN,
    Demonstration,
    FrameNumber,
    Identifier,
    MetricFrame,
    RelationFrame,
    carries_level,
    given,
    keys_matching,
)
from service.domain import Level


class ObjectSummaryIn(Request):
    """One object's relations across a segment, as SCAE summarises them."""

    hand_nearest: QDCLabel
    hand_start: QDCLabel
    hand_end: QDCLabel
    head_nearest: QDCLabel
    hand_contact_made: bool
    hand_contact_broken: bool
    approached: bool
    retreated: bool
    touches_object: bool
    object_contact_made: bool
    object_contact_broken: bool


class SegmentSummaryIn(Request):
    model_config = ConfigDict(
        json_schema_extra={"x-affirl-rules": ["ordered: end is not before start"]}
    )

    start: FrameNumber
    end: FrameNumber
    objects: dict[Identifier, ObjectSummaryIn] = Field(
        min_length=1, json_schema_extra=keys_matching
    )


CONTEXT = (
    "A segment's summary reads its frames (relations, or metric frames: from the first to "
    'the last given) and the frame before it, as the "before" of the contacts made or '
    "broken, the approach and the retreat; /recognize summarises each of its states so."
)


class ActionAdviceRequest(Request):
    """One segment: its objects and exactly one of its per-frame relations, its metric frames
    (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
    context the recogniser reads it in: the frame before it and the action of the state
    before."""

    model_config = ConfigDict(
        json_schema_extra={
            **given(
                ("relations", "frames", "summary"),
                exactly_one=True,
                requires={"previous_relations": "relations", "previous_frame": "frames"},
            ),
            "x-affirl-rules": [
                "as a demonstration's: relations, frames and the frame before name only the "
                "objects' ids (and joints), and their frame numbers increase",
                "the frame before: previous_relations' (previous_frame's) frame number is "
                "before the segment's first frame",
                "a summary's objects: summary.objects summarises exactly the objects",
                WORLD_RULE,
            ],
        }
    )

    objects: Objects
    relations: list[RelationFrame] | None = Field(None, min_length=1)
    frames: list[MetricFrame] | None = Field(None, min_length=1)
    units: Units = "m"
    summary: SegmentSummaryIn | None = None
    previous_relations: RelationFrame | None = Field(
        None,
        description=f"{CONTEXT} With relations: the relations of the frame before the "
        "segment. Without it (the first state of a demonstration), the segment's first frame "
        "is its own before (the answer's context says which was assumed).",
    )
    previous_frame: MetricFrame | None = Field(
        None,
        description=f"{CONTEXT} With frames: the metric frame before the segment. Without it, "
        "the segment's first frame is its own before.",
    )
    previous_action: str | None = Field(
        None,
        description="base action of the state before, as the recogniser gives it the MLN "
        "(none: the segment is read as the first state of its activity)",
    )

    @model_validator(mode="after")
    def _one_source(self) -> ActionAdviceRequest:
        given = [n for n in ("relations", "frames", "summary") if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of relations, frames or summary"
                + (f" (got {', '.join(given)})" if given else "")
            )
        for context, source in (("previous_relations", "relations"), ("previous_frame", "frames")):
            if getattr(self, context) is not None and given[0] != source:
                raise ValueError(f"{context}: the frame before the segment goes with {source}")
        return self


class AdviceContext(Response):
    """The context the segment was read in, given or assumed."""

    previous_frame: int | None = Field(
        description="the frame read as the segment's before (previous_relations or "
        "previous_frame); null: none was given, so the segment's first frame is its own "
        "before, as for a demonstration's first state (or a summary was given, which carries "
        "its changes)"
    )
    previous_action: str | None = Field(
        description="the action of the state before, as given to the MLN; null: none was "
        "given, the segment was read as the first state of its activity"
    )


class ActionAdviceResponse(Response):
    action: str = Field(description="the most probable base action")
    action_marginals: dict[str, float]
    affordances: dict[str, str] = Field(description="each object's most probable affordance")
    affordance_marginals: dict[str, dict[str, float]]
    segment: dict[str, int] = Field(description="start and end frame of the segment")
    context: AdviceContext
    summary: dict[str, dict[str, Any]]
    seconds: float
    cached: bool


class Boundaries(Response):
    unit: str
    touch: float
    near: float
    medium: float


class StateAdviceResponse(Response):
    vocabulary: list[str] = Field(description="QDC relations, nearest first")
    units: dict[str, Boundaries] = Field(description="region upper bounds per unit")


class StateRequest(Request):
    model_config = ConfigDict(
        json_schema_extra={
            "x-affirl-rules": [
                "as a demonstration's: the frames name only the objects' ids, and their frame "
                "numbers increase",
                WORLD_RULE,
            ]
        }
    )

    objects: Objects
    frames: list[MetricFrame] = Field(min_length=1)
    units: Units = "m"
    min_duration: Annotated[int, Field(ge=1, le=10_000), NOT_A_BOOLEAN] = Field(
        10, description="shortest symbolic state, in frames"
    )


class Span(Response):
    start: int
    end: int


class StateResponse(Response):
    units: str
    boundaries: Boundaries
    relations: list[RelationFrame]
    segments: list[Span]


class EpisodeStep(Request):
    action: Annotated[int, Field(ge=0), NOT_A_BOOLEAN] = Field(
        description="index of the action taken"
    )
    features: list[list[FiniteFloat]] = Field(
        min_length=1, description="phi(s, a) of every action in the step's state"
    )


class Episode(Request):
    """A trajectory of a CA-MDP: the features along it (what the learner sends)."""

    model_config = ConfigDict(
        json_schema_extra={
            "x-affirl-rules": [
                "one shape: every step has as many actions (rows of features) as the first, "
                "each row one value per feature name, and a step's action is the index of "
                "one of its rows"
            ]
        }
    )

    feature_names: list[str] = Field(min_length=1, json_schema_extra={"uniqueItems": True})
    steps: list[EpisodeStep] = Field(min_length=1)


class RewardAdviceRequest(Request):
    """Demonstrations of one intent, or (the learner's form) one episode of a CA-MDP."""

    model_config = ConfigDict(
        json_schema_extra={
            # one not of what either rule refuses (not A and not B)
            "not": {
                "anyOf": [
                    *given(("demonstrations", "episode"), exactly_one=True)["not"]["anyOf"],
                    *carries_level("level", "demonstrations", every=True)["not"]["anyOf"],
                ]
            },
            "x-affirl-rules": [
                "one intent: the demonstrations are labelled with one intent at most",
                "a trajectory: at least one demonstration, read at its level, handles an "
                "object (gives a trajectory with steps)",
            ],
        }
    )

    demonstrations: list[Demonstration] | None = Field(None, min_length=1)
    level: Level | None = Field(
        None,
        description="a level every demonstration carries (default: each demonstration's "
        "most abstract)",
    )
    episode: Episode | None = None
    unsought: FiniteFloat = Field(-0.5, description="weight of features never activated")

    @model_validator(mode="after")
    def _one_source(self) -> RewardAdviceRequest:
        if (self.demonstrations is None) == (self.episode is None):
            raise ValueError("give exactly one of demonstrations or episode")
        return self


class RewardAdviceResponse(Response):
    weights: dict[str, float] = Field(description="initial reward weight per feature")
    demonstrations: int
    steps: int = Field(description="steps of the first trajectory the advice comes from")


class IntentAdviceRequest(Request):
    model_config = ConfigDict(
        json_schema_extra={
            "x-affirl-rules": [
                "one weight per criterion: every weights list is as long as criteria"
            ]
        }
    )

    criteria: list[str] = Field(
        min_length=1, description="feature names", json_schema_extra={"uniqueItems": True}
    )
    weights: dict[str, list[FiniteFloat]] = Field(
        min_length=1,
        description="intent -> reward weights in criteria order, one per criterion",
    )

    @model_validator(mode="after")
    def _lengths(self) -> IntentAdviceRequest:
        bad = [i for i, w in self.weights.items() if len(w) != len(self.criteria)]
        if bad:
            raise ValueError(
                f"weights of {bad} do not have one value per criterion ({len(self.criteria)})"
            )
        return self


class IntentAdviceOut(Response):
    intents: list[str]
    criteria: list[str]
    pairwise: dict[str, list[list[float]]] = Field(description="criterion -> Saaty matrix")
    priorities: dict[str, dict[str, float]] = Field(description="intent -> criterion -> a_ij")
    consistency_ratios: dict[str, float]
    inconsistent: list[str]


class IntentAdviceResponse(Response):
    model: str
    levels: dict[str, IntentAdviceOut]


# --------------------------------------------------------------------------------------------
# /ontology


class ObjectTypes(Response):
    types: list[str]
    reasoned: bool = Field(description="whether HermiT reasoned the ontology")


class ObjectKnowledgeOut(Response):
    type: str
    owl_class: str
    volume: str
    weight: str
    shape: str
    concavity: str
    base_concavity: str
    parts: dict[str, str]
    asserted_classes: list[str]
    inferred_classes: list[str]
    mln_properties: list[str] = Field(description="the inferred classes as MLN evidence")
    affordances: list[str] = Field(
        description="what the type offers (opro:affords of its classes): the Action advice "
        "gives its objects no other affordance"
    )

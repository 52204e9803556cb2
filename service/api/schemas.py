"""Request and response models of the HTTP API (pydantic v2), kept apart from the logic.

Requests reuse the ``demonstration/v1`` model and its parts, so a demonstration is validated
the same way over HTTP as from a file. Every request model forbids unknown fields: a
misspelt option is an error, not silently ignored. The OpenAPI document (``/openapi.json``,
``affirl openapi``) is generated from these models and is the contract of the clients.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from service.demonstration import (
    Demonstration,
    DemoObject,
    Identifier,
    MetricFrame,
    RelationFrame,
)
from service.domain import MODEL_ID_PATTERN, Level, Method

QDCLabel = Literal["touch", "near", "medium", "far"]
Units = Literal["m", "mm", "px"]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
ModelId = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        pattern=MODEL_ID_PATTERN,
        examples=["default"],
    ),
]
ObjectType = Annotated[str, Field(min_length=1, max_length=64, examples=["bowl"])]
Objects = Annotated[
    dict[Identifier, ObjectType],
    Field(min_length=1, description="object id -> O-PrO object type", examples=[{"o1": "bowl"}]),
]


class Request(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Response(BaseModel):
    model_config = ConfigDict(frozen=True)


# --------------------------------------------------------------------------------------------
# errors


class FieldError(Response):
    field: str = Field(
        description="readable path of the faulty field, e.g. "
        "body.demonstration.frames[0].joints.head[0]"
    )
    pointer: str = Field(description="RFC 6901 JSON pointer into the request body")
    reason: str
    type: str = Field(description="pydantic error type, e.g. finite_number, extra_forbidden")
    input: Any | None = Field(None, description="the offending value, when it is short")


class ProblemDetails(Response):
    """RFC 9457 problem details; every error the service returns has this shape."""

    model_config = ConfigDict(frozen=True, extra="allow")

    type: str = "about:blank"
    title: str
    status: int
    detail: str
    instance: str | None = None
    errors: list[FieldError] | None = Field(None, description="422: one entry per fault")
    known: list[str] | None = Field(None, description="404: the names that do exist")
    retry_after: int | None = Field(None, description="503: seconds to wait (as Retry-After)")
    limit: int | None = Field(None, description="413: the limit that was exceeded")


# --------------------------------------------------------------------------------------------
# /recognize


class RecognizeRequest(Request):
    """A demonstration to recognise, with options. A bare ``demonstration/v1`` document is
    accepted as the whole body too (options then come from the query string)."""

    demonstration: Demonstration
    model: ModelId | None = Field(None, description="intent model id (default: default)")
    method: Method | None = Field(None, description="ranking method (default: the model's)")
    level: Level | None = Field(
        None,
        description="abstraction level to recognise at (default: the most abstract the "
        "demonstration carries). Labels are read only at the symbolic level.",
    )

    @model_validator(mode="before")
    @classmethod
    def _bare(cls, data: Any) -> Any:
        # A body with the demonstration's own keys and no "demonstration" is the bare form.
        if (
            isinstance(data, dict)
            and "demonstration" not in data
            and ("objects" in data or data.get("schema") == "demonstration/v1")
        ):
            return {"demonstration": data}
        return data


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
    decided: bool = Field(
        description="false when the evidence does not decide the intent (see undecided)"
    )
    undecided: str | None = Field(
        None,
        description="why it is not decided: intents tie for first place, no hand handles any "
        "object, no step activates an affordance or an event, or (likelihood) the top intent is "
        "less than 10^0.5 times as probable as the next (Jeffreys: a bare mention)",
    )
    ranking: list[RankedIntent]
    ties: list[list[str]]
    drivers: list[Driver] = Field(description="the features that drove the decision")
    key_object: str | None = Field(
        description="the object the key:* features are about: of the demonstration's objects, "
        "the one whose type the model's training demonstrations list first "
        "(ties: the first listed), so the order of the objects does not matter"
    )
    reward_weights: dict[str, float] = Field(
        description="the demonstration's own MLIRL reward weights, by feature"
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


# --------------------------------------------------------------------------------------------
# /advice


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
    start: Annotated[int, Field(ge=0)]
    end: Annotated[int, Field(ge=0)]
    objects: dict[Identifier, ObjectSummaryIn] = Field(min_length=1)


class ActionAdviceRequest(Request):
    """One segment: its objects and exactly one of its per-frame relations, its metric frames
    (abstracted with the State advice for ``units``) or an SCAE summary of it."""

    objects: Objects
    relations: list[RelationFrame] | None = Field(None, min_length=1)
    frames: list[MetricFrame] | None = Field(None, min_length=1)
    units: Units = "m"
    summary: SegmentSummaryIn | None = None
    previous_action: str | None = Field(
        None, description="base action of the segment before (none for the first)"
    )

    @model_validator(mode="after")
    def _one_source(self) -> ActionAdviceRequest:
        given = [n for n in ("relations", "frames", "summary") if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of relations, frames or summary"
                + (f" (got {', '.join(given)})" if given else "")
            )
        return self


class ActionAdviceResponse(Response):
    action: str = Field(description="the most probable base action")
    action_marginals: dict[str, float]
    affordances: dict[str, str] = Field(description="each object's most probable affordance")
    affordance_marginals: dict[str, dict[str, float]]
    segment: dict[str, int] = Field(description="start and end frame of the segment")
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
    objects: Objects
    frames: list[MetricFrame] = Field(min_length=1)
    units: Units = "m"
    min_duration: Annotated[int, Field(ge=1, le=10_000)] = Field(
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
    action: Annotated[int, Field(ge=0)] = Field(description="index of the action taken")
    features: list[list[FiniteFloat]] = Field(
        min_length=1, description="phi(s, a) of every action in the step's state"
    )


class Episode(Request):
    """A trajectory of a CA-MDP: the features along it (what the learner sends)."""

    feature_names: list[str] = Field(min_length=1)
    steps: list[EpisodeStep] = Field(min_length=1)


class RewardAdviceRequest(Request):
    """Demonstrations of one intent, or (the learner's form) one episode of a CA-MDP."""

    demonstrations: list[Demonstration] | None = Field(None, min_length=1)
    level: Level | None = Field(None, description="default: each demonstration's best level")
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
    criteria: list[str] = Field(min_length=1, description="feature names")
    weights: dict[str, list[FiniteFloat]] = Field(
        min_length=1, description="intent -> reward weights in criteria order"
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


# --------------------------------------------------------------------------------------------
# /models and /jobs


class TrainRequest(Request):
    id: ModelId
    demonstrations: list[Demonstration] = Field(min_length=1)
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


# --------------------------------------------------------------------------------------------
# /samples


class SampleSummary(Response):
    """One demonstration of the bundled CAD-120 sample (``GET /samples/{id}`` gives it)."""

    id: str = Field(description="the demonstration's id")
    intent: str | None = Field(description="its intent label (echoed by /recognize, never read)")
    subject: str | None
    levels: list[Level] = Field(description="the levels it carries, most concrete first")
    objects: list[DemoObject]
    first_frame: int
    last_frame: int
    bytes: int = Field(description="size of the demonstration/v1 document")


class SampleList(Response):
    samples: list[SampleSummary]


# --------------------------------------------------------------------------------------------
# /health, /ready


class Health(Response):
    status: Literal["ok"] = "ok"
    version: str


class Ready(Response):
    ready: bool
    checks: dict[str, Any]

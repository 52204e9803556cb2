"""Request and response models of the HTTP API (pydantic v2), kept apart from the logic.

Requests reuse the ``demonstration/v1`` model and its parts, so a demonstration is validated
the same way over HTTP as from a file. Every request model forbids unknown fields: a
misspelt option is an error, not silently ignored. The OpenAPI document (``/openapi.json``,
``affirl openapi``) is generated from these models and is the contract of the clients.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    GetCoreSchemaHandler,
    TypeAdapter,
    ValidationError,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError, core_schema

from service.demonstration import (
    Demonstration,
    DemoObject,
    Identifier,
    MetricFrame,
    RelationFrame,
    object_id_faults,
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
_ObjectList = Annotated[
    list[DemoObject],
    Field(
        min_length=1,
        description="a demonstration's form: a list of {id, type}, the ids unique",
        examples=[[{"id": "o1", "type": "bowl"}]],
    ),
]
_ObjectMap = Annotated[
    dict[Identifier, ObjectType],
    Field(
        min_length=1,
        description="the short form: object id -> O-PrO object type",
        examples=[{"o1": "bowl"}],
    ),
]
_OBJECT_FORMS: dict[type, TypeAdapter[Any]] = {
    list: TypeAdapter(_ObjectList),
    dict: TypeAdapter(_ObjectMap),
}


class RequestObjects(dict[str, str]):
    """A request's objects, id -> type, normalised from either form they may come in: a
    demonstration's list of ``{id, type}`` (so its objects can be sent as they are) or the
    map ``{id: type}``. Every endpoint that takes objects takes this type, so both forms
    are read and refused the same way everywhere.

    ``locs`` locates each object's type in the request, relative to the field, for the
    problems about it (an unknown type), in the form the request used.
    """

    locs: tuple[tuple[str | int, ...], ...]

    @classmethod
    def __get_pydantic_core_schema__(
        cls, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        # The union gives the OpenAPI document both forms; the validation is the function's,
        # which picks the form by the input's shape, so a fault is reported at its path
        # (objects[1].id) rather than once per form under the union's labels.
        return core_schema.no_info_wrap_validator_function(
            cls._validate, handler.generate_schema(_ObjectList | _ObjectMap)
        )

    @classmethod
    def _validate(cls, value: Any, _: core_schema.ValidatorFunctionWrapHandler) -> RequestObjects:
        if isinstance(value, RequestObjects):
            return value
        form = next((f for f in _OBJECT_FORMS if isinstance(value, f)), None)
        if form is None:
            raise PydanticCustomError(
                "objects_form",
                "give the objects as a demonstration does, a list of {id, type}, or as a map "
                "id -> type",
            )
        valid = _OBJECT_FORMS[form].validate_python(value)
        if isinstance(valid, list):
            ids = [o.id for o in valid]
            out = cls((o.id, o.type) for o in valid)
            id_locs: list[tuple[str | int, ...]] = [(i, "id") for i in range(len(ids))]
            out.locs = tuple((i, "type") for i in range(len(ids)))
        else:
            ids = list(valid)
            out = cls(valid)
            id_locs = [(o,) for o in ids]
            out.locs = tuple(id_locs)
        faults = [
            InitErrorDetails(
                type=PydanticCustomError("object_id", reason),
                loc=id_locs[i],
                input=ids[i],
            )
            for i, reason in object_id_faults(ids)
        ]
        if faults:
            raise ValidationError.from_exception_data(cls.__name__, faults)
        return out


Objects = Annotated[
    RequestObjects,
    Field(
        description="the objects, in a demonstration's form (a list of {id, type}) or as a map "
        "id -> type; an id is not a joint name, a type is one the ontology knows "
        "(GET /ontology/objects)"
    ),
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
    provisional: bool = Field(
        False,
        description="streams: the last state, still open (later frames may extend it, cut "
        "it or change its action); always false for a whole demonstration",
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
# /streams

StreamLevel = Literal["qualitative", "metric"]


class StreamOpenRequest(Request):
    """What a stream follows: the objects (as in a demonstration/v1) and the kind of frames
    its chunks carry; the model, method and level it is recognised with."""

    objects: Annotated[list[DemoObject], Field(min_length=1)] = Field(
        description="the objects of the demonstration, as in demonstration/v1",
        examples=[[{"id": "o1", "type": "bowl"}, {"id": "o2", "type": "milk"}]],
    )
    level: StreamLevel = Field(
        "qualitative",
        description="qualitative: chunks carry per-frame relations (`relations`); metric: "
        "skeleton and object positions (`frames`, in `units`)",
    )
    units: Units = Field("m", description="units of metric frames")
    model: ModelId = Field("default", description="intent model id")
    method: Method | None = Field(None, description="ranking method (default: the model's)")
    id: Identifier | None = Field(
        None, description="a name for the demonstration, echoed as demonstration_id"
    )


class StreamChunk(Request):
    """The next frames of a stream: per-frame relations (level qualitative) or metric frames
    (level metric), as in demonstration/v1, numbered after the stream's last frame."""

    relations: list[RelationFrame] | None = None
    frames: list[MetricFrame] | None = None
    end: bool = Field(
        False,
        description="the demonstration ends with this chunk (which may then carry no "
        "frames): the ranking weighs its end as the demonstrator's stopping, as /recognize "
        "does, and the stream takes no more frames. Until then its end is only where "
        "observing has got to",
    )


class StreamOut(Response):
    id: str = Field(description="the stream's id, in its URLs")
    model: str
    method: Method
    level: StreamLevel
    objects: list[DemoObject]
    units: Units
    frames_seen: int = Field(description="frames received so far")
    ended: bool = Field(description="a chunk said the demonstration ended (end: true)")
    last_frame: int | None = Field(description="number of the last frame received")
    max_frames: int = Field(description="most frames the stream takes (AFFIRL_MAX_STREAM_FRAMES)")
    idle_timeout: float = Field(
        description="seconds without a chunk after which the stream expires (AFFIRL_STREAM_IDLE)"
    )
    recognition: RecognizeResponse | None = Field(
        description="the ranking of the frames so far, as /recognize answers it (its last "
        "state marked provisional until the stream has ended; once ended, /recognize's "
        "answer on the whole demonstration); null before the first frame"
    )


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

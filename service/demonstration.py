"""The ``demonstration/v1`` interchange format (pydantic v2).

A demonstration carries up to three levels of the same video: metric ``frames`` (joint and
object positions), per-frame qualitative ``relations`` (QDC labels between entity pairs) and
labelled ``segments`` (sub-activity and object affordances). At least one is present. Every
fault is reported with the path of the field and the reason; a valid demonstration is kept
whole (aliases such as ``cleaning`` are normalised, nothing is dropped).

One glitch of real annotations is resolved instead of refused (:func:`resolve_boundary`): a
segment that starts on the frame the previous one ends on (CAD-120's ``labeling.txt`` has
them) gives that frame to the previous segment and starts one frame later. Validation records
each such change as a :class:`Repair` (``Demonstration.repairs``), so every entry point (the
loaders, the CLI, ``POST /recognize``) can report it as a warning naming the field.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ModelWrapValidatorHandler,
    PrivateAttr,
    TypeAdapter,
    ValidationError,
    field_validator,
    model_validator,
)

from service.vocabulary import JOINTS, QDC

SCHEMA: Literal["demonstration/v1"] = "demonstration/v1"
# What joins the faults the model-level check finds, each starting with its field's path: a
# character no fault's reason contains, so a reason may have "; " in it and stay whole.
FAULT_SEPARATOR = "\n"

# Each use gives its own example: without one, documentation tools show the pattern itself
# (ReDoc's sample for an id was "^A$").
Identifier = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.\-]+$")]


def _not_a_boolean(value: Any) -> Any:
    # JSON's true would pass pydantic's lax int as 1: a frame number that is not one
    if isinstance(value, bool):
        raise ValueError("a frame number is an integer, not a boolean")
    return value


def _a_number(value: Any) -> Any:
    # likewise for any number: pydantic's lax float and int read JSON's true as 1, JSON Schema's
    # number and integer do not
    if isinstance(value, bool):
        raise ValueError("a number, not a boolean")
    return value


NOT_A_BOOLEAN = BeforeValidator(_a_number)
# The last frame number: a video's frames fit numpy's int64 arithmetic with room to spare
# (2**31 - 1 is over two years of a 30 fps camera).
MAX_FRAME = 2**31 - 1
FrameNumber = Annotated[int, Field(ge=0, le=MAX_FRAME), BeforeValidator(_not_a_boolean)]
Coordinate = Annotated[float, Field(allow_inf_nan=False), NOT_A_BOOLEAN]
Point = Annotated[list[Coordinate], Field(min_length=2, max_length=3)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def keys_matching(schema: dict[str, Any]) -> None:
    """A map keyed by a constrained string as JSON Schema has it: pydantic writes the key's
    pattern as patternProperties, which leaves every key that does not match it free; the
    pattern belongs in propertyNames, the values' schema in additionalProperties."""
    patterns = schema.pop("patternProperties", None)
    if patterns:
        ((pattern, values),) = patterns.items()
        schema["propertyNames"] = {**schema.get("propertyNames", {}), "pattern": pattern}
        schema["additionalProperties"] = values


# A field not given, in JSON Schema: absent (then no keyword applies), null or an empty list.
ABSENT: dict[str, Any] = {"anyOf": [{"type": "null"}, {"type": "array", "maxItems": 0}]}
PRESENT: dict[str, Any] = {"not": ABSENT}


def given(
    names: Sequence[str], *, exactly_one: bool = False, requires: Mapping[str, str] | None = None
) -> dict[str, Any]:
    """JSON Schema for a rule across fields that a model validator checks: at least one (or
    exactly one) of ``names`` is given, that is present, not null and not an empty list, so
    that a client generated from the document knows it too. Written as the ``not`` of what
    is refused (none given; two given), which generators leave out of the types they make,
    rather than as ``anyOf``/``oneOf`` alternatives, which they turn into one type each.
    ``requires`` maps a field to one it may only come with."""
    absent, present = ABSENT, PRESENT
    refused: list[dict[str, Any]] = [{"properties": dict.fromkeys(names, absent)}]
    if exactly_one:
        refused += [
            {"required": [a, b], "properties": {a: present, b: present}}
            for a, b in itertools.combinations(names, 2)
        ]
    refused += [
        {"required": [field], "properties": {field: present, other: absent}}
        for field, other in (requires or {}).items()
    ]
    return {"not": {"anyOf": refused}}


# What JSON Schema can say of an object id: not a joint name (pair keys name both).
NOT_A_JOINT: dict[str, Any] = {"not": {"enum": list(JOINTS)}}

# The rules across a demonstration's fields that JSON Schema cannot state (they compare values
# of different fields), as the OpenAPI document and the JSON Schema carry them beside the
# descriptions (x-affirl-rules): a client learns them from the document, and the schemathesis
# run of the test suite generates data that keeps them (tests/integration/schemathesis_hooks.py).
DEMONSTRATION_RULES: tuple[str, ...] = (
    "known ids: every object id a relation's pair key, a metric frame's objects or a "
    "segment's affordances names is the id of one of objects (a pair key's entities may "
    "also be joints), and a pair key's two entities differ",
    "unique ids: no two objects have the same id (uniqueItems only refuses the same object "
    "twice, not one id with two types)",
    "increasing frames: the frame numbers of relations, and of frames, increase",
    "ordered segments: segments are in time order and do not overlap (one may start on the "
    "frame the previous one ends on: that frame stays with the previous one), each within "
    "the frames relations and frames record",
)


# The part of a demonstration each level reads.
LEVEL_PARTS: dict[str, str] = {
    "symbolic": "segments",
    "qualitative": "relations",
    "metric": "frames",
}


def carries_level(level: str, demonstration: str, *, every: bool = False) -> dict[str, Any]:
    """JSON Schema for "a demonstration read at the level ``level`` names carries that level's
    part": the ``not`` of a body that names a level (in its field ``level``) and whose
    ``demonstration`` (one of its list ``demonstration`` with ``every``) lacks the part, in
    :func:`given`'s style."""
    refused = []
    for name, part in LEVEL_PARTS.items():
        lacking: dict[str, Any] = {"properties": {part: ABSENT}}
        refused.append(
            {
                "required": [level, demonstration],
                "properties": {
                    level: {"const": name},
                    demonstration: {"type": "array", "contains": lacking} if every else lacking,
                },
            }
        )
    return {"not": {"anyOf": refused}}


class DemoObject(_Strict):
    id: Identifier = Field(
        description="the object's id in pair keys and frames; not a joint name",
        examples=["o1"],
        json_schema_extra=NOT_A_JOINT,
    )
    type: Annotated[str, Field(min_length=1, max_length=64)] = Field(
        description="an object type the ontology knows (GET /ontology/objects), e.g. bowl, cup"
    )


# An action or affordance name: the format leaves the vocabulary to the world a demonstration
# is read in (service.worlds.World.admit checks it and names the world's); the OpenAPI
# document states the served worlds' names as enums.
_NAME = r"^[A-Za-z][A-Za-z0-9_]*$"
ActionName = Annotated[
    str, Field(min_length=1, max_length=64, pattern=_NAME, examples=["reaching"])
]
AffordanceName = Annotated[
    str, Field(min_length=1, max_length=64, pattern=_NAME, examples=["movable"])
]


class Segment(_Strict):
    start: FrameNumber = Field(description="first frame, inclusive")
    end: FrameNumber = Field(description="last frame, inclusive; >= start")
    action: ActionName = Field(
        description="the base action done in the segment, one of the world's (GET /worlds)"
    )
    affordances: dict[str, AffordanceName] = Field(
        default_factory=dict,
        description="object id -> its affordance in the segment, one of the world's",
    )

    @model_validator(mode="after")
    def _ordered(self) -> Segment:
        if self.end < self.start:
            raise ValueError(f"end ({self.end}) is before start ({self.start})")
        return self


class RelationFrame(_Strict):
    frame: FrameNumber = Field(description="frame number; frames increase")
    pairs: dict[str, str] = Field(
        description="'A|B' (two entities: object ids or joint names) -> their QDC relation",
        json_schema_extra={
            "propertyNames": {"pattern": r"^[^|]+\|[^|]+$"},
            "additionalProperties": {"enum": list(QDC)},
        },
    )

    @field_validator("pairs")
    @classmethod
    def _qdc_labels(cls, value: dict[str, str]) -> dict[str, str]:
        for key, label in value.items():
            if label not in QDC:
                raise ValueError(
                    f"pair {key!r} has relation {label!r}, outside the QDC vocabulary "
                    f"({', '.join(QDC)})"
                )
        return value


class MetricFrame(_Strict):
    frame: FrameNumber = Field(description="frame number; frames increase")
    joints: dict[str, Point] = Field(
        default_factory=dict,
        description="joint name -> its position, [x, y] or [x, y, z] in the demonstration's units",
        json_schema_extra={"propertyNames": {"enum": list(JOINTS)}},
    )
    objects: dict[str, Point] = Field(
        default_factory=dict, description="object id -> its position (a box centre in pixels)"
    )

    @field_validator("joints")
    @classmethod
    def _known_joints(cls, value: dict[str, list[float]]) -> dict[str, list[float]]:
        unknown = sorted(set(value) - set(JOINTS))
        if unknown:
            raise ValueError(f"unknown joints {unknown}; CAD-120 joints are {', '.join(JOINTS)}")
        return value


@dataclass(frozen=True)
class Repair:
    """One change validation made to its input to resolve a known glitch of real data, rather
    than refusing the input: the field changed (``loc``, as pydantic locates errors), the value
    it now has and why."""

    loc: tuple[str | int, ...]
    value: Any
    message: str

    @property
    def field(self) -> str:
        """The readable path of the field, e.g. ``segments[3].start``."""
        path = str(self.loc[0]) if self.loc else ""
        for part in self.loc[1:]:
            path += f"[{part}]" if isinstance(part, int) else f".{part}"
        return path

    def __str__(self) -> str:
        return f"{self.field}: {self.message}"


def resolve_boundary(index: int, previous_end: int, start: int, end: int) -> Repair | None:
    """The one resolution of CAD-120's boundary glitch, for segment ``index`` (``start`` to
    ``end``) following a segment that ends on ``previous_end``.

    When the segment starts on the very frame the previous one ends on, that frame stays with
    the previous segment and this one starts a frame later, provided it keeps a frame of its
    own. Anything else that starts on or before ``previous_end`` (a real overlap, or a
    one-frame segment on the boundary that would be left empty) is not this glitch: ``None``,
    and the caller refuses it as before. Also ``None`` when the segments do not touch.
    """
    if start != previous_end or start + 1 > end:
        return None
    return Repair(
        ("segments", index, "start"),
        start + 1,
        f"{start} moved to {start + 1}: the segment started on the frame segments[{index - 1}] "
        "ends on (a CAD-120 labelling glitch); that frame stays with segments"
        f"[{index - 1}]",
    )


_FRAME = TypeAdapter(Annotated[int, Field(ge=0)])


def _frame_of(segment: Any, name: str) -> int | None:
    """A raw segment's start or end as the model will read it (lax, as pydantic is: ``"12"``
    is 12), or None when it is not a valid frame number (validation then says why)."""
    value = segment.get(name) if isinstance(segment, Mapping) else getattr(segment, name, None)
    try:
        return _FRAME.validate_python(value)
    except ValidationError:
        return None


def resolve_boundary_glitches(segments: list[Any]) -> tuple[list[Any], list[Repair]]:
    """Raw ``segments`` (mappings or Segment instances, in the input's order) with every
    boundary glitch resolved by :func:`resolve_boundary`, and the repairs made."""
    resolved = list(segments)
    repairs: list[Repair] = []
    for i in range(1, len(resolved)):
        previous_end = _frame_of(resolved[i - 1], "end")
        start, end = _frame_of(resolved[i], "start"), _frame_of(resolved[i], "end")
        if previous_end is None or start is None or end is None:
            continue
        repair = resolve_boundary(i, previous_end, start, end)
        if repair is None:
            continue
        seg = resolved[i]
        resolved[i] = (
            {**seg, "start": repair.value}
            if isinstance(seg, Mapping)
            else seg.model_copy(update={"start": repair.value})
        )
        repairs.append(repair)
    return resolved, repairs


def object_id_faults(ids: Sequence[str]) -> Iterator[tuple[int, str]]:
    """(index, reason) of every object id that repeats an earlier one or is a joint name."""
    seen: set[str] = set()
    for i, oid in enumerate(ids):
        if oid in seen:
            yield i, f"duplicate id {oid!r}"
        if oid in JOINTS:
            yield i, f"{oid!r} is a joint name; use another id"
        seen.add(oid)


class Demonstration(_Strict):
    """One demonstration of a high-level activity (an intent).

    A segment that starts on the very frame the previous segment ends on (a glitch of CAD-120's
    labelings) is accepted: that frame stays with the previous segment, this one starts a frame
    later, and the change is reported (by the loaders; by /recognize in its ``warnings``). A
    segment that overlaps the previous one by more is refused.
    """

    schema_: Literal["demonstration/v1"] = Field(SCHEMA, alias="schema")
    id: Identifier = Field(examples=["bowl-into-microwave-1"])
    subject: Annotated[str, Field(max_length=64)] | None = Field(
        None, description="who demonstrated (for training and evaluation; never recognised on)"
    )
    intent: Annotated[str, Field(max_length=64)] | None = Field(
        None, description="the high-level activity (a label for training; never read to recognise)"
    )
    objects: Annotated[list[DemoObject], Field(min_length=1)] = Field(
        description="the objects, with ids unique and different from the joint names",
        # what JSON Schema can say of unique ids: no object twice
        json_schema_extra={"uniqueItems": True},
    )
    units: Literal["m", "mm", "px"] = Field(
        "m", description="unit of the metric frames' coordinates (metres, millimetres, pixels)"
    )
    segments: list[Segment] | None = Field(
        None, description="labelled segments (the symbolic level), in time order, not overlapping"
    )
    relations: list[RelationFrame] | None = Field(
        None, description="per-frame qualitative relations (the qualitative level)"
    )
    frames: list[MetricFrame] | None = Field(
        None, description="per-frame joint and object positions (the metric level)"
    )

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        populate_by_name=True,
        json_schema_extra={
            **given(("segments", "relations", "frames")),
            "x-affirl-rules": list(DEMONSTRATION_RULES),
        },
    )

    # What validation changed (see resolve_boundary); private, so not part of the format, but
    # like any pydantic private attribute it takes part in ==: a repaired demonstration is not
    # equal to one validated from its already repaired values.
    _repairs: tuple[Repair, ...] = PrivateAttr(default=())

    @model_validator(mode="wrap")
    @classmethod
    def _resolve_glitches(
        cls, data: Any, handler: ModelWrapValidatorHandler[Demonstration]
    ) -> Demonstration:
        # Wrap, not before: the repairs made on the raw input must be attached to the instance
        # validation builds, and only a wrap validator sees both. A Demonstration given as the
        # input (already validated) passes through with the repairs it carries.
        repairs: list[Repair] = []
        if isinstance(data, Mapping) and isinstance(data.get("segments"), list):
            segments, repairs = resolve_boundary_glitches(data["segments"])
            if repairs:
                data = {**data, "segments": segments}
        demo = handler(data)
        if repairs:
            demo._repairs = tuple(repairs)
        return demo

    @property
    def repairs(self) -> tuple[Repair, ...]:
        """What validation changed in the input to resolve known glitches (empty if nothing)."""
        return self._repairs

    @model_validator(mode="after")
    def _consistent(self) -> Demonstration:
        faults = list(self._faults())
        if faults:
            raise ValueError(FAULT_SEPARATOR.join(faults))
        return self

    def _faults(self) -> Iterator[str]:
        if not (self.frames or self.relations or self.segments):
            yield "the demonstration is empty: give at least one of frames, relations, segments"
        ids = [o.id for o in self.objects]
        seen = set(ids)
        for i, reason in object_id_faults(ids):
            yield f"objects[{i}].id: {reason}"
        entities = set(JOINTS) | seen
        for name in ("relations", "frames"):
            frames = getattr(self, name) or []
            for i in range(1, len(frames)):
                if frames[i].frame <= frames[i - 1].frame:
                    yield (
                        f"{name}[{i}].frame: frames must increase ({frames[i].frame} follows "
                        f"{frames[i - 1].frame})"
                    )
                    break
        first_seen: dict[str, int] = {}  # the same keys recur in every frame: check each once
        for i, rel in enumerate(self.relations or []):
            for key in rel.pairs:
                first_seen.setdefault(key, i)
        for key, i in first_seen.items():
            parts = key.split("|")
            if len(parts) != 2 or parts[0] == parts[1]:
                yield f"relations[{i}].pairs[{key!r}]: a pair key is 'A|B' with A != B"
                continue
            for part in parts:
                if part not in entities:
                    yield (
                        f"relations[{i}].pairs[{key!r}]: unknown entity {part!r}; an entity "
                        f"is an object id ({', '.join(ids)}) or a joint ({', '.join(JOINTS)})"
                    )
        for i, fr in enumerate(self.frames or []):
            for oid in fr.objects:
                if oid not in seen:
                    yield f"frames[{i}].objects[{oid!r}]: unknown object id (objects: {ids})"
        yield from self._segment_faults(seen)

    def _segment_faults(self, object_ids: set[str]) -> Iterator[str]:
        segments = self.segments or []
        span = self.frame_span()
        for i, seg in enumerate(segments):
            for oid in seg.affordances:
                if oid not in object_ids:
                    yield f"segments[{i}].affordances[{oid!r}]: unknown object id"
            if i and seg.start == segments[i - 1].end == seg.end:
                # resolve_boundary leaves this one: given to segments[i-1], its only frame
                # would leave it empty.
                yield (
                    f"segments[{i}]: its only frame, {seg.start}, is the frame segments[{i - 1}] "
                    "ends on (a segment needs a frame of its own)"
                )
            elif i and seg.start <= segments[i - 1].end:
                yield (
                    f"segments[{i}]: overlaps or precedes segments[{i - 1}] "
                    f"(starts at {seg.start}, previous ends at {segments[i - 1].end})"
                )
            if span is not None and (seg.start < span[0] or seg.end > span[1]):
                yield (
                    f"segments[{i}]: frames {seg.start}-{seg.end} are outside the recorded "
                    f"frames {span[0]}-{span[1]}"
                )

    def frame_span(self) -> tuple[int, int] | None:
        """First and last recorded frame over relations and metric frames, if any."""
        numbers = [f.frame for f in (self.relations or [])] + [f.frame for f in self.frames or []]
        return (min(numbers), max(numbers)) if numbers else None

    @property
    def object_ids(self) -> list[str]:
        return [o.id for o in self.objects]

    @property
    def object_types(self) -> dict[str, str]:
        return {o.id: o.type for o in self.objects}

    @property
    def levels(self) -> list[str]:
        """The levels this demonstration carries: metric, qualitative, symbolic."""
        present = [
            ("metric", self.frames),
            ("qualitative", self.relations),
            ("symbolic", self.segments),
        ]
        return [name for name, part in present if part]

    @property
    def labelled_intent(self) -> str:
        """The intent label, for training and evaluation (ValueError when there is none)."""
        if self.intent is None:
            raise ValueError(f"demonstration {self.id!r} has no intent label")
        return self.intent

    def without_labels(self) -> Demonstration:
        """The same demonstration with its intent and segments removed (what a recogniser sees
        when it must not use ground truth)."""
        return self.model_copy(update={"intent": None, "segments": None})

    def observed_at(self, level: str) -> Demonstration:
        """What recognition at ``level`` may read of the demonstration: never its intent
        label and, below the symbolic level, none of its labels."""
        if level == "symbolic":
            return self.model_copy(update={"intent": None})
        return self.without_labels()


def json_schema() -> dict[str, Any]:
    """The JSON Schema of demonstration/v1, from the model (what the service validates; the
    checks across fields, such as known entities in pair keys, are said in the descriptions
    and in docs/demonstration-v1.md)."""
    schema = Demonstration.model_json_schema(by_alias=True)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "demonstration-v1.json",
        **schema,
        "title": "demonstration/v1",
    }

"""The ``demonstration/v1`` interchange format (pydantic v2).

A demonstration carries up to three levels of the same video: metric ``frames`` (joint and
object positions), per-frame qualitative ``relations`` (QDC labels between entity pairs) and
labelled ``segments`` (sub-activity and object affordances). At least one is present. Every
fault is reported with the path of the field and the reason; a valid demonstration is kept
whole (aliases such as ``cleaning`` are normalised, nothing is dropped).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from service.vocabulary import (
    ACTIONS,
    AFFORDANCES,
    JOINTS,
    QDC,
    normalise_action,
    normalise_affordance,
)

SCHEMA = "demonstration/v1"

Identifier = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.\-]+$")]
Coordinate = Annotated[float, Field(allow_inf_nan=False)]
Point = Annotated[list[Coordinate], Field(min_length=2, max_length=3)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class DemoObject(_Strict):
    id: Identifier
    type: Annotated[str, Field(min_length=1, max_length=64)]


class Segment(_Strict):
    start: Annotated[int, Field(ge=0)]
    end: Annotated[int, Field(ge=0)]
    action: str
    affordances: dict[str, str] = Field(default_factory=dict)

    @field_validator("action")
    @classmethod
    def _known_action(cls, value: str) -> str:
        value = normalise_action(value)
        if value not in ACTIONS:
            raise ValueError(f"unknown action {value!r}; expected one of {', '.join(ACTIONS)}")
        return value

    @field_validator("affordances")
    @classmethod
    def _known_affordances(cls, value: dict[str, str]) -> dict[str, str]:
        normalised = {}
        for obj, label in value.items():
            label = normalise_affordance(label)
            if label not in AFFORDANCES:
                raise ValueError(
                    f"affordance of {obj!r} is {label!r}; expected one of {', '.join(AFFORDANCES)}"
                )
            normalised[obj] = label
        return normalised

    @model_validator(mode="after")
    def _ordered(self) -> Segment:
        if self.end < self.start:
            raise ValueError(f"end ({self.end}) is before start ({self.start})")
        return self


class RelationFrame(_Strict):
    frame: Annotated[int, Field(ge=0)]
    pairs: dict[str, str]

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
    frame: Annotated[int, Field(ge=0)]
    joints: dict[str, Point] = Field(default_factory=dict)
    objects: dict[str, Point] = Field(default_factory=dict)

    @field_validator("joints")
    @classmethod
    def _known_joints(cls, value: dict[str, list[float]]) -> dict[str, list[float]]:
        unknown = sorted(set(value) - set(JOINTS))
        if unknown:
            raise ValueError(f"unknown joints {unknown}; CAD-120 joints are {', '.join(JOINTS)}")
        return value


class Demonstration(_Strict):
    """One demonstration of a high-level activity (an intent)."""

    schema_: Literal["demonstration/v1"] = Field(SCHEMA, alias="schema")
    id: Identifier
    subject: Annotated[str, Field(max_length=64)] | None = None
    intent: Annotated[str, Field(max_length=64)] | None = None
    objects: Annotated[list[DemoObject], Field(min_length=1)]
    units: Literal["m", "mm", "px"] = Field(
        "m", description="unit of the metric frames' coordinates (metres, millimetres, pixels)"
    )
    segments: list[Segment] | None = None
    relations: list[RelationFrame] | None = None
    frames: list[MetricFrame] | None = None

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @model_validator(mode="after")
    def _consistent(self) -> Demonstration:
        faults = list(self._faults())
        if faults:
            raise ValueError("; ".join(faults))
        return self

    def _faults(self) -> Iterator[str]:
        if not (self.frames or self.relations or self.segments):
            yield "the demonstration is empty: give at least one of frames, relations, segments"
        ids = [o.id for o in self.objects]
        seen: set[str] = set()
        for i, oid in enumerate(ids):
            if oid in seen:
                yield f"objects[{i}].id: duplicate id {oid!r}"
            if oid in JOINTS:
                yield f"objects[{i}].id: {oid!r} is a joint name; use another id"
            seen.add(oid)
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
                        f"relations[{i}].pairs[{key!r}]: unknown entity {part!r} "
                        f"(objects: {', '.join(ids)}; or a joint name)"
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
            if i and seg.start <= segments[i - 1].end:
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
        present = [("metric", self.frames), ("qualitative", self.relations),
                   ("symbolic", self.segments)]
        return [name for name, part in present if part]

    def without_labels(self) -> Demonstration:
        """The same demonstration with its intent and segments removed (what a recogniser sees
        when it must not use ground truth)."""
        return self.model_copy(update={"intent": None, "segments": None})

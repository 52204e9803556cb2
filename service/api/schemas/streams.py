"""``/streams``: a demonstration followed as its frames arrive."""

from __future__ import annotations

import itertools
from typing import Any, Literal

from pydantic import ConfigDict, Field

from service.api.schemas.base import WORLD_RULE, ModelId, Request, RequestObjects, Response, Units
from service.api.schemas.recognition import RecognizeResponse
from service.demonstration import (
    ABSENT,
    LEVEL_PARTS,
    PRESENT,
    DemoObject,
    Identifier,
    MetricFrame,
    RelationFrame,
    Segment,
)
from service.domain import Method

StreamLevel = Literal["symbolic", "qualitative", "metric"]
_PARTS = list(LEVEL_PARTS.values())  # the kinds a chunk may carry, one for each level
# what JSON Schema can say of a chunk: two kinds at once, or nothing but no end, is refused
_REFUSED: list[Any] = [
    {"required": [a, b], "properties": {a: PRESENT, b: PRESENT}}
    for a, b in itertools.combinations(_PARTS, 2)
] + [{"properties": {**dict.fromkeys(_PARTS, ABSENT), "end": {"const": False}}}]


class StreamOpenRequest(Request):
    """What a stream follows: the objects (as in a demonstration/v1) and what its chunks
    carry (its level); the model, method and level it is recognised with."""

    objects: RequestObjects = Field(
        description="the objects of the demonstration: its list of {id, type}, as in "
        "demonstration/v1, or the map id -> type",
        examples=[[{"id": "o1", "type": "bowl"}, {"id": "o2", "type": "milk"}]],
    )
    level: StreamLevel = Field(
        "qualitative",
        description="symbolic: chunks carry labelled segments (`segments`, an action "
        "segmenter's); qualitative: per-frame relations (`relations`); metric: skeleton and "
        "object positions (`frames`, in `units`)",
    )
    units: Units = Field("m", description="units of metric frames")
    model: ModelId = Field("default", description="intent model id")
    method: Method | None = Field(None, description="ranking method (default: the model's)")
    id: Identifier | None = Field(
        None,
        description="a name for the demonstration, echoed as demonstration_id",
        examples=["camera-1"],
    )


class StreamChunk(Request):
    """The next part of a stream: labelled segments (level symbolic), per-frame relations
    (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
    stream's last frame."""

    # one kind, or none in a chunk that ends the stream; which kind, and whether the stream
    # has anything to end, its state decides (x-affirl-rules)
    model_config = ConfigDict(
        json_schema_extra={
            "not": {"anyOf": _REFUSED},
            "x-affirl-rules": [
                "the stream's kind: a chunk carries what its stream's level takes (symbolic: "
                "segments, qualitative: relations, metric: frames) and neither of the others, "
                "even empty",
                "frames before the end: a chunk without frames or segments (end: true) comes "
                "after a chunk with some",
                "the stream's objects: the object ids a chunk's pair keys, frames and "
                "segments' affordances name are the stream's",
                WORLD_RULE,
                "increasing frames: a chunk's frame numbers increase and follow the stream's "
                "last frame (a 409 otherwise)",
                "ordered segments: a chunk's segments are in time order and do not overlap, "
                "as a demonstration's, and the first starts after the stream's last segment "
                "ends (a 409 otherwise); one that starts on the frame the one before it ends "
                "on, in the chunk or the stream's last, starts a frame later",
            ],
        }
    )

    segments: list[Segment] | None = None
    relations: list[RelationFrame] | None = None
    frames: list[MetricFrame] | None = None
    end: bool = Field(
        False,
        description="the demonstration ends with this chunk (which may then carry nothing "
        "else): the ranking weighs its end as the demonstrator's stopping, as /recognize "
        "does, and the stream takes no more chunks. Until then its end is only where "
        "observing has got to",
    )


class StreamOut(Response):
    id: str = Field(description="the stream's id, in its URLs")
    model: str
    method: Method
    level: StreamLevel
    objects: list[DemoObject]
    units: Units
    frames_seen: int = Field(
        description="frames received so far; for a symbolic stream, segments (each counts "
        "as a frame)"
    )
    ended: bool = Field(description="a chunk said the demonstration ended (end: true)")
    last_frame: int | None = Field(
        description="number of the last frame received; for a symbolic stream, the last "
        "segment's end"
    )
    max_frames: int = Field(
        description="most frames the stream takes (AFFIRL_MAX_STREAM_FRAMES); for a symbolic "
        "stream, segments, and no more than a demonstration has (AFFIRL_MAX_SEGMENTS)"
    )
    idle_timeout: float = Field(
        description="seconds without a chunk after which the stream expires (AFFIRL_STREAM_IDLE)"
    )
    recognition: RecognizeResponse | None = Field(
        description="the ranking of the frames (segments) so far, as /recognize answers it "
        "(below the symbolic level its last state marked provisional until the stream has "
        "ended; once ended, /recognize's answer on the whole demonstration); null before "
        "the first frame"
    )

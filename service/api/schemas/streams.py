"""``/streams``: a demonstration followed as its frames arrive."""

from __future__ import annotations

from typing import Literal

from pydantic import ConfigDict, Field

from service.api.schemas.base import ModelId, Request, RequestObjects, Response, Units
from service.api.schemas.recognition import RecognizeResponse
from service.demonstration import (
    ABSENT,
    PRESENT,
    DemoObject,
    Identifier,
    MetricFrame,
    RelationFrame,
)
from service.domain import Method

StreamLevel = Literal["qualitative", "metric"]


class StreamOpenRequest(Request):
    """What a stream follows: the objects (as in a demonstration/v1) and the kind of frames
    its chunks carry; the model, method and level it is recognised with."""

    objects: RequestObjects = Field(
        description="the objects of the demonstration: its list of {id, type}, as in "
        "demonstration/v1, or the map id -> type",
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
        None,
        description="a name for the demonstration, echoed as demonstration_id",
        examples=["camera-1"],
    )


class StreamChunk(Request):
    """The next frames of a stream: per-frame relations (level qualitative) or metric frames
    (level metric), as in demonstration/v1, numbered after the stream's last frame."""

    # frames of one kind, or none in a chunk that ends the stream; which kind, and whether
    # the stream has frames to end, its state decides (x-affirl-rules)
    model_config = ConfigDict(
        json_schema_extra={
            "not": {
                "anyOf": [
                    {
                        "required": ["relations", "frames"],
                        "properties": {"relations": PRESENT, "frames": PRESENT},
                    },
                    {
                        "properties": {
                            "relations": ABSENT,
                            "frames": ABSENT,
                            "end": {"const": False},
                        }
                    },
                ]
            },
            "x-affirl-rules": [
                "the stream's kind: a chunk carries the kind of frames its stream's level "
                "takes (qualitative: relations, metric: frames) and not the other one, even "
                "empty",
                "frames before the end: a chunk without frames (end: true) comes after a chunk "
                "with frames",
                "the stream's objects: the object ids a chunk's pair keys and frames name are "
                "the stream's",
                "increasing frames: a chunk's frame numbers increase and follow the stream's "
                "last frame (a 409 otherwise)",
            ],
        }
    )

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

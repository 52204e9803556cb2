from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.stream_out_level import StreamOutLevel
from ..models.stream_out_method import StreamOutMethod
from ..models.stream_out_units import StreamOutUnits

if TYPE_CHECKING:
    from ..models.demo_object import DemoObject
    from ..models.recognize_response import RecognizeResponse


T = TypeVar("T", bound="StreamOut")


@_attrs_define
class StreamOut:
    """
    Attributes:
        id (str): the stream's id, in its URLs
        model (str):
        method (StreamOutMethod):
        level (StreamOutLevel):
        objects (list[DemoObject]):
        units (StreamOutUnits):
        frames_seen (int): frames received so far; for a symbolic stream, segments (each counts as a frame)
        ended (bool): a chunk said the demonstration ended (end: true)
        last_frame (int | None): number of the last frame received; for a symbolic stream, the last segment's end
        max_frames (int): most frames the stream takes (AFFIRL_MAX_STREAM_FRAMES); for a symbolic stream, segments, and
            no more than a demonstration has (AFFIRL_MAX_SEGMENTS)
        idle_timeout (float): seconds without a chunk after which the stream expires (AFFIRL_STREAM_IDLE)
        recognition (None | RecognizeResponse): the ranking of the frames (segments) so far, as /recognize answers it
            (below the symbolic level its last state marked provisional until the stream has ended; once ended, /recognize's
            answer on the whole demonstration); null before the first frame
    """

    id: str
    model: str
    method: StreamOutMethod
    level: StreamOutLevel
    objects: list[DemoObject]
    units: StreamOutUnits
    frames_seen: int
    ended: bool
    last_frame: int | None
    max_frames: int
    idle_timeout: float
    recognition: None | RecognizeResponse
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.recognize_response import RecognizeResponse  # noqa: PLC0415

        id = self.id

        model = self.model

        method = self.method.value

        level = self.level.value

        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        units = self.units.value

        frames_seen = self.frames_seen

        ended = self.ended

        last_frame: int | None
        last_frame = self.last_frame

        max_frames = self.max_frames

        idle_timeout = self.idle_timeout

        recognition: dict[str, Any] | None
        if isinstance(self.recognition, RecognizeResponse):
            recognition = self.recognition.to_dict()
        else:
            recognition = self.recognition

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "model": model,
                "method": method,
                "level": level,
                "objects": objects,
                "units": units,
                "frames_seen": frames_seen,
                "ended": ended,
                "last_frame": last_frame,
                "max_frames": max_frames,
                "idle_timeout": idle_timeout,
                "recognition": recognition,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demo_object import DemoObject  # noqa: PLC0415
        from ..models.recognize_response import RecognizeResponse  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        model = d.pop("model")

        method = StreamOutMethod(d.pop("method"))

        level = StreamOutLevel(d.pop("level"))

        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = DemoObject.from_dict(objects_item_data)

            objects.append(objects_item)

        units = StreamOutUnits(d.pop("units"))

        frames_seen = d.pop("frames_seen")

        ended = d.pop("ended")

        def _parse_last_frame(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        last_frame = _parse_last_frame(d.pop("last_frame"))

        max_frames = d.pop("max_frames")

        idle_timeout = d.pop("idle_timeout")

        def _parse_recognition(data: object) -> None | RecognizeResponse:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                recognition_type_0 = RecognizeResponse.from_dict(data)

                return recognition_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RecognizeResponse, data)

        recognition = _parse_recognition(d.pop("recognition"))

        stream_out = cls(
            id=id,
            model=model,
            method=method,
            level=level,
            objects=objects,
            units=units,
            frames_seen=frames_seen,
            ended=ended,
            last_frame=last_frame,
            max_frames=max_frames,
            idle_timeout=idle_timeout,
            recognition=recognition,
        )

        stream_out.additional_properties = d
        return stream_out

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties

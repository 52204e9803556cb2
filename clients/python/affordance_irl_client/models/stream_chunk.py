from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.metric_frame import MetricFrame
    from ..models.relation_frame import RelationFrame
    from ..models.segment import Segment


T = TypeVar("T", bound="StreamChunk")


@_attrs_define
class StreamChunk:
    """The next part of a stream: labelled segments (level symbolic), per-frame relations
    (level qualitative) or metric frames (level metric), as in demonstration/v1, after the
    stream's last frame.

        Attributes:
            segments (list[Segment] | None | Unset):
            relations (list[RelationFrame] | None | Unset):
            frames (list[MetricFrame] | None | Unset):
            end (bool | Unset): the demonstration ends with this chunk (which may then carry nothing else): the ranking
                weighs its end as the demonstrator's stopping, as /recognize does, and the stream takes no more chunks. Until
                then its end is only where observing has got to Default: False.
    """

    segments: list[Segment] | None | Unset = UNSET
    relations: list[RelationFrame] | None | Unset = UNSET
    frames: list[MetricFrame] | None | Unset = UNSET
    end: bool | Unset = False

    def to_dict(self) -> dict[str, Any]:
        segments: list[dict[str, Any]] | None | Unset
        if isinstance(self.segments, Unset):
            segments = UNSET
        elif isinstance(self.segments, list):
            segments = []
            for segments_type_0_item_data in self.segments:
                segments_type_0_item = segments_type_0_item_data.to_dict()
                segments.append(segments_type_0_item)

        else:
            segments = self.segments

        relations: list[dict[str, Any]] | None | Unset
        if isinstance(self.relations, Unset):
            relations = UNSET
        elif isinstance(self.relations, list):
            relations = []
            for relations_type_0_item_data in self.relations:
                relations_type_0_item = relations_type_0_item_data.to_dict()
                relations.append(relations_type_0_item)

        else:
            relations = self.relations

        frames: list[dict[str, Any]] | None | Unset
        if isinstance(self.frames, Unset):
            frames = UNSET
        elif isinstance(self.frames, list):
            frames = []
            for frames_type_0_item_data in self.frames:
                frames_type_0_item = frames_type_0_item_data.to_dict()
                frames.append(frames_type_0_item)

        else:
            frames = self.frames

        end = self.end

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if segments is not UNSET:
            field_dict["segments"] = segments
        if relations is not UNSET:
            field_dict["relations"] = relations
        if frames is not UNSET:
            field_dict["frames"] = frames
        if end is not UNSET:
            field_dict["end"] = end

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.relation_frame import RelationFrame  # noqa: PLC0415
        from ..models.segment import Segment  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_segments(data: object) -> list[Segment] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                segments_type_0 = []
                _segments_type_0 = data
                for segments_type_0_item_data in _segments_type_0:
                    segments_type_0_item = Segment.from_dict(segments_type_0_item_data)

                    segments_type_0.append(segments_type_0_item)

                return segments_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[Segment] | None | Unset, data)

        segments = _parse_segments(d.pop("segments", UNSET))

        def _parse_relations(data: object) -> list[RelationFrame] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                relations_type_0 = []
                _relations_type_0 = data
                for relations_type_0_item_data in _relations_type_0:
                    relations_type_0_item = RelationFrame.from_dict(relations_type_0_item_data)

                    relations_type_0.append(relations_type_0_item)

                return relations_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[RelationFrame] | None | Unset, data)

        relations = _parse_relations(d.pop("relations", UNSET))

        def _parse_frames(data: object) -> list[MetricFrame] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                frames_type_0 = []
                _frames_type_0 = data
                for frames_type_0_item_data in _frames_type_0:
                    frames_type_0_item = MetricFrame.from_dict(frames_type_0_item_data)

                    frames_type_0.append(frames_type_0_item)

                return frames_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[MetricFrame] | None | Unset, data)

        frames = _parse_frames(d.pop("frames", UNSET))

        end = d.pop("end", UNSET)

        stream_chunk = cls(
            segments=segments,
            relations=relations,
            frames=frames,
            end=end,
        )

        return stream_chunk

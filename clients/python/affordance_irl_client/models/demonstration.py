from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..models.demonstration_units import DemonstrationUnits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demo_object import DemoObject
    from ..models.metric_frame import MetricFrame
    from ..models.relation_frame import RelationFrame
    from ..models.segment import Segment


T = TypeVar("T", bound="Demonstration")


@_attrs_define
class Demonstration:
    """One demonstration of a high-level activity (an intent).

    A segment that starts on the very frame the previous segment ends on (a glitch of CAD-120's
    labelings) is accepted: that frame stays with the previous segment, this one starts a frame
    later, and the change is reported (by the loaders; by /recognize in its ``warnings``). A
    segment that overlaps the previous one by more is refused.

        Attributes:
            id (str):
            objects (list[DemoObject]): the objects, with ids unique and different from the joint names
            schema (Literal['demonstration/v1'] | Unset):  Default: 'demonstration/v1'.
            subject (None | str | Unset): who demonstrated (for training and evaluation; never recognised on)
            intent (None | str | Unset): the high-level activity (a label for training; never read to recognise)
            units (DemonstrationUnits | Unset): unit of the metric frames' coordinates (metres, millimetres, pixels)
                Default: DemonstrationUnits.M.
            segments (list[Segment] | None | Unset): labelled segments (the symbolic level), in time order, not overlapping
            relations (list[RelationFrame] | None | Unset): per-frame qualitative relations (the qualitative level)
            frames (list[MetricFrame] | None | Unset): per-frame joint and object positions (the metric level)
    """

    id: str
    objects: list[DemoObject]
    schema: Literal["demonstration/v1"] | Unset = "demonstration/v1"
    subject: None | str | Unset = UNSET
    intent: None | str | Unset = UNSET
    units: DemonstrationUnits | Unset = DemonstrationUnits.M
    segments: list[Segment] | None | Unset = UNSET
    relations: list[RelationFrame] | None | Unset = UNSET
    frames: list[MetricFrame] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        schema = self.schema

        subject: None | str | Unset
        if isinstance(self.subject, Unset):
            subject = UNSET
        else:
            subject = self.subject

        intent: None | str | Unset
        if isinstance(self.intent, Unset):
            intent = UNSET
        else:
            intent = self.intent

        units: str | Unset = UNSET
        if not isinstance(self.units, Unset):
            units = self.units.value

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

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "id": id,
                "objects": objects,
            }
        )
        if schema is not UNSET:
            field_dict["schema"] = schema
        if subject is not UNSET:
            field_dict["subject"] = subject
        if intent is not UNSET:
            field_dict["intent"] = intent
        if units is not UNSET:
            field_dict["units"] = units
        if segments is not UNSET:
            field_dict["segments"] = segments
        if relations is not UNSET:
            field_dict["relations"] = relations
        if frames is not UNSET:
            field_dict["frames"] = frames

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demo_object import DemoObject  # noqa: PLC0415
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.relation_frame import RelationFrame  # noqa: PLC0415
        from ..models.segment import Segment  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = DemoObject.from_dict(objects_item_data)

            objects.append(objects_item)

        schema = cast(Literal["demonstration/v1"] | Unset, d.pop("schema", UNSET))
        if schema != "demonstration/v1" and not isinstance(schema, Unset):
            raise ValueError(f"schema must match const 'demonstration/v1', got '{schema}'")

        def _parse_subject(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        subject = _parse_subject(d.pop("subject", UNSET))

        def _parse_intent(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        intent = _parse_intent(d.pop("intent", UNSET))

        _units = d.pop("units", UNSET)
        units: DemonstrationUnits | Unset
        if isinstance(_units, Unset):
            units = UNSET
        else:
            units = DemonstrationUnits(_units)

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

        demonstration = cls(
            id=id,
            objects=objects,
            schema=schema,
            subject=subject,
            intent=intent,
            units=units,
            segments=segments,
            relations=relations,
            frames=frames,
        )

        return demonstration

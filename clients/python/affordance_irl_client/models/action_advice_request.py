from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.action_advice_request_previous_action import ActionAdviceRequestPreviousAction
from ..models.action_advice_request_units import ActionAdviceRequestUnits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.action_advice_request_objects_type_1 import ActionAdviceRequestObjectsType1
    from ..models.demo_object import DemoObject
    from ..models.metric_frame import MetricFrame
    from ..models.relation_frame import RelationFrame
    from ..models.segment_summary_in import SegmentSummaryIn


T = TypeVar("T", bound="ActionAdviceRequest")


@_attrs_define
class ActionAdviceRequest:
    """One segment: its objects and exactly one of its per-frame relations, its metric frames
    (abstracted with the State advice for ``units``) or an SCAE summary of it, with the
    context the recogniser reads it in: the frame before it and the action of the state
    before.

        Attributes:
            objects (ActionAdviceRequestObjectsType1 | list[DemoObject]): the objects, in a demonstration's form (a list of
                {id, type}) or as a map id -> type; an id is not a joint name, a type is one the ontology knows (GET
                /ontology/objects)
            relations (list[RelationFrame] | None | Unset):
            frames (list[MetricFrame] | None | Unset):
            units (ActionAdviceRequestUnits | Unset):  Default: ActionAdviceRequestUnits.M.
            summary (None | SegmentSummaryIn | Unset):
            previous_relations (None | RelationFrame | Unset): A segment's summary reads its frames (relations, or metric
                frames: from the first to the last given) and the frame before it, as the "before" of the contacts made or
                broken, the approach and the retreat; /recognize summarises each of its states so. With relations: the relations
                of the frame before the segment. Without it (the first state of a demonstration), the segment's first frame is
                its own before (the answer's context says which was assumed).
            previous_frame (MetricFrame | None | Unset): A segment's summary reads its frames (relations, or metric frames:
                from the first to the last given) and the frame before it, as the "before" of the contacts made or broken, the
                approach and the retreat; /recognize summarises each of its states so. With frames: the metric frame before the
                segment. Without it, the segment's first frame is its own before.
            previous_action (ActionAdviceRequestPreviousAction | None | str | Unset): base action of the state before, as
                the recogniser gives it the MLN (none: the segment is read as the first state of its activity)
    """

    objects: ActionAdviceRequestObjectsType1 | list[DemoObject]
    relations: list[RelationFrame] | None | Unset = UNSET
    frames: list[MetricFrame] | None | Unset = UNSET
    units: ActionAdviceRequestUnits | Unset = ActionAdviceRequestUnits.M
    summary: None | SegmentSummaryIn | Unset = UNSET
    previous_relations: None | RelationFrame | Unset = UNSET
    previous_frame: MetricFrame | None | Unset = UNSET
    previous_action: ActionAdviceRequestPreviousAction | None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.relation_frame import RelationFrame  # noqa: PLC0415
        from ..models.segment_summary_in import SegmentSummaryIn  # noqa: PLC0415

        objects: dict[str, Any] | list[dict[str, Any]]
        if isinstance(self.objects, list):
            objects = []
            for objects_type_0_item_data in self.objects:
                objects_type_0_item = objects_type_0_item_data.to_dict()
                objects.append(objects_type_0_item)

        else:
            objects = self.objects.to_dict()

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

        units: str | Unset = UNSET
        if not isinstance(self.units, Unset):
            units = self.units.value

        summary: dict[str, Any] | None | Unset
        if isinstance(self.summary, Unset):
            summary = UNSET
        elif isinstance(self.summary, SegmentSummaryIn):
            summary = self.summary.to_dict()
        else:
            summary = self.summary

        previous_relations: dict[str, Any] | None | Unset
        if isinstance(self.previous_relations, Unset):
            previous_relations = UNSET
        elif isinstance(self.previous_relations, RelationFrame):
            previous_relations = self.previous_relations.to_dict()
        else:
            previous_relations = self.previous_relations

        previous_frame: dict[str, Any] | None | Unset
        if isinstance(self.previous_frame, Unset):
            previous_frame = UNSET
        elif isinstance(self.previous_frame, MetricFrame):
            previous_frame = self.previous_frame.to_dict()
        else:
            previous_frame = self.previous_frame

        previous_action: None | str | Unset
        if isinstance(self.previous_action, Unset):
            previous_action = UNSET
        elif isinstance(self.previous_action, ActionAdviceRequestPreviousAction):
            previous_action = self.previous_action.value
        else:
            previous_action = self.previous_action

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
            }
        )
        if relations is not UNSET:
            field_dict["relations"] = relations
        if frames is not UNSET:
            field_dict["frames"] = frames
        if units is not UNSET:
            field_dict["units"] = units
        if summary is not UNSET:
            field_dict["summary"] = summary
        if previous_relations is not UNSET:
            field_dict["previous_relations"] = previous_relations
        if previous_frame is not UNSET:
            field_dict["previous_frame"] = previous_frame
        if previous_action is not UNSET:
            field_dict["previous_action"] = previous_action

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.action_advice_request_objects_type_1 import ActionAdviceRequestObjectsType1  # noqa: PLC0415
        from ..models.demo_object import DemoObject  # noqa: PLC0415
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.relation_frame import RelationFrame  # noqa: PLC0415
        from ..models.segment_summary_in import SegmentSummaryIn  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_objects(data: object) -> ActionAdviceRequestObjectsType1 | list[DemoObject]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                objects_type_0 = []
                _objects_type_0 = data
                for objects_type_0_item_data in _objects_type_0:
                    objects_type_0_item = DemoObject.from_dict(objects_type_0_item_data)

                    objects_type_0.append(objects_type_0_item)

                return objects_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            objects_type_1 = ActionAdviceRequestObjectsType1.from_dict(data)

            return objects_type_1

        objects = _parse_objects(d.pop("objects"))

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

        _units = d.pop("units", UNSET)
        units: ActionAdviceRequestUnits | Unset
        if isinstance(_units, Unset):
            units = UNSET
        else:
            units = ActionAdviceRequestUnits(_units)

        def _parse_summary(data: object) -> None | SegmentSummaryIn | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                summary_type_0 = SegmentSummaryIn.from_dict(data)

                return summary_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SegmentSummaryIn | Unset, data)

        summary = _parse_summary(d.pop("summary", UNSET))

        def _parse_previous_relations(data: object) -> None | RelationFrame | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                previous_relations_type_0 = RelationFrame.from_dict(data)

                return previous_relations_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RelationFrame | Unset, data)

        previous_relations = _parse_previous_relations(d.pop("previous_relations", UNSET))

        def _parse_previous_frame(data: object) -> MetricFrame | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                previous_frame_type_0 = MetricFrame.from_dict(data)

                return previous_frame_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(MetricFrame | None | Unset, data)

        previous_frame = _parse_previous_frame(d.pop("previous_frame", UNSET))

        def _parse_previous_action(data: object) -> ActionAdviceRequestPreviousAction | None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                previous_action_type_3 = ActionAdviceRequestPreviousAction(data)

                return previous_action_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ActionAdviceRequestPreviousAction | None | str | Unset, data)

        previous_action = _parse_previous_action(d.pop("previous_action", UNSET))

        action_advice_request = cls(
            objects=objects,
            relations=relations,
            frames=frames,
            units=units,
            summary=summary,
            previous_relations=previous_relations,
            previous_frame=previous_frame,
            previous_action=previous_action,
        )

        return action_advice_request

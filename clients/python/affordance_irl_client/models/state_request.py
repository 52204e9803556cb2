from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..models.state_request_units import StateRequestUnits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demo_object import DemoObject
    from ..models.metric_frame import MetricFrame
    from ..models.state_request_objects_type_1 import StateRequestObjectsType1


T = TypeVar("T", bound="StateRequest")


@_attrs_define
class StateRequest:
    """
    Attributes:
        objects (list[DemoObject] | StateRequestObjectsType1): the objects, in a demonstration's form (a list of {id,
            type}) or as a map id -> type; an id is not a joint name, a type is one the ontology knows (GET
            /ontology/objects)
        frames (list[MetricFrame]):
        units (StateRequestUnits | Unset):  Default: StateRequestUnits.M.
        min_duration (int | Unset): shortest symbolic state, in frames Default: 10.
    """

    objects: list[DemoObject] | StateRequestObjectsType1
    frames: list[MetricFrame]
    units: StateRequestUnits | Unset = StateRequestUnits.M
    min_duration: int | Unset = 10

    def to_dict(self) -> dict[str, Any]:
        objects: dict[str, Any] | list[dict[str, Any]]
        if isinstance(self.objects, list):
            objects = []
            for objects_type_0_item_data in self.objects:
                objects_type_0_item = objects_type_0_item_data.to_dict()
                objects.append(objects_type_0_item)

        else:
            objects = self.objects.to_dict()

        frames = []
        for frames_item_data in self.frames:
            frames_item = frames_item_data.to_dict()
            frames.append(frames_item)

        units: str | Unset = UNSET
        if not isinstance(self.units, Unset):
            units = self.units.value

        min_duration = self.min_duration

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
                "frames": frames,
            }
        )
        if units is not UNSET:
            field_dict["units"] = units
        if min_duration is not UNSET:
            field_dict["min_duration"] = min_duration

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demo_object import DemoObject  # noqa: PLC0415
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.state_request_objects_type_1 import StateRequestObjectsType1  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_objects(data: object) -> list[DemoObject] | StateRequestObjectsType1:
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
            objects_type_1 = StateRequestObjectsType1.from_dict(data)

            return objects_type_1

        objects = _parse_objects(d.pop("objects"))

        frames = []
        _frames = d.pop("frames")
        for frames_item_data in _frames:
            frames_item = MetricFrame.from_dict(frames_item_data)

            frames.append(frames_item)

        _units = d.pop("units", UNSET)
        units: StateRequestUnits | Unset
        if isinstance(_units, Unset):
            units = UNSET
        else:
            units = StateRequestUnits(_units)

        min_duration = d.pop("min_duration", UNSET)

        state_request = cls(
            objects=objects,
            frames=frames,
            units=units,
            min_duration=min_duration,
        )

        return state_request

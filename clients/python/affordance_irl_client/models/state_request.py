from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..models.state_request_units import StateRequestUnits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.metric_frame import MetricFrame
    from ..models.state_request_objects import StateRequestObjects


T = TypeVar("T", bound="StateRequest")


@_attrs_define
class StateRequest:
    """
    Attributes:
        objects (StateRequestObjects): object id -> O-PrO object type
        frames (list[MetricFrame]):
        units (StateRequestUnits | Unset):  Default: StateRequestUnits.M.
        min_duration (int | Unset): shortest symbolic state, in frames Default: 10.
    """

    objects: StateRequestObjects
    frames: list[MetricFrame]
    units: StateRequestUnits | Unset = StateRequestUnits.M
    min_duration: int | Unset = 10

    def to_dict(self) -> dict[str, Any]:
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
        from ..models.metric_frame import MetricFrame  # noqa: PLC0415
        from ..models.state_request_objects import StateRequestObjects  # noqa: PLC0415

        d = dict(src_dict)
        objects = StateRequestObjects.from_dict(d.pop("objects"))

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

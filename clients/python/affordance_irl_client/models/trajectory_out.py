from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.trajectory_out_level import TrajectoryOutLevel

if TYPE_CHECKING:
    from ..models.step_out import StepOut
    from ..models.trajectory_out_objects import TrajectoryOutObjects


T = TypeVar("T", bound="TrajectoryOut")


@_attrs_define
class TrajectoryOut:
    """
    Attributes:
        demonstration_id (str):
        level (TrajectoryOutLevel):
        objects (TrajectoryOutObjects): the objects the trajectory is about
        untouched (list[str]): objects of the demonstration the activity does not handle (below the symbolic level: no
            hand touches them, nor do they touch an object a hand touches, for SCAE's minimum duration): left out of the
            states and the features
        steps (list[StepOut]):
    """

    demonstration_id: str
    level: TrajectoryOutLevel
    objects: TrajectoryOutObjects
    untouched: list[str]
    steps: list[StepOut]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        demonstration_id = self.demonstration_id

        level = self.level.value

        objects = self.objects.to_dict()

        untouched = self.untouched

        steps = []
        for steps_item_data in self.steps:
            steps_item = steps_item_data.to_dict()
            steps.append(steps_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "demonstration_id": demonstration_id,
                "level": level,
                "objects": objects,
                "untouched": untouched,
                "steps": steps,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.step_out import StepOut  # noqa: PLC0415
        from ..models.trajectory_out_objects import TrajectoryOutObjects  # noqa: PLC0415

        d = dict(src_dict)
        demonstration_id = d.pop("demonstration_id")

        level = TrajectoryOutLevel(d.pop("level"))

        objects = TrajectoryOutObjects.from_dict(d.pop("objects"))

        untouched = cast(list[str], d.pop("untouched"))

        steps = []
        _steps = d.pop("steps")
        for steps_item_data in _steps:
            steps_item = StepOut.from_dict(steps_item_data)

            steps.append(steps_item)

        trajectory_out = cls(
            demonstration_id=demonstration_id,
            level=level,
            objects=objects,
            untouched=untouched,
            steps=steps,
        )

        trajectory_out.additional_properties = d
        return trajectory_out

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

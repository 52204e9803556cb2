from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.metric_frame_joints import MetricFrameJoints
    from ..models.metric_frame_objects import MetricFrameObjects


T = TypeVar("T", bound="MetricFrame")


@_attrs_define
class MetricFrame:
    """
    Attributes:
        frame (int): frame number; frames increase
        joints (MetricFrameJoints | Unset): joint name -> its position, [x, y] or [x, y, z] in the demonstration's units
        objects (MetricFrameObjects | Unset): object id -> its position (a box centre in pixels)
    """

    frame: int
    joints: MetricFrameJoints | Unset = UNSET
    objects: MetricFrameObjects | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        frame = self.frame

        joints: dict[str, Any] | Unset = UNSET
        if not isinstance(self.joints, Unset):
            joints = self.joints.to_dict()

        objects: dict[str, Any] | Unset = UNSET
        if not isinstance(self.objects, Unset):
            objects = self.objects.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "frame": frame,
            }
        )
        if joints is not UNSET:
            field_dict["joints"] = joints
        if objects is not UNSET:
            field_dict["objects"] = objects

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.metric_frame_joints import MetricFrameJoints  # noqa: PLC0415
        from ..models.metric_frame_objects import MetricFrameObjects  # noqa: PLC0415

        d = dict(src_dict)
        frame = d.pop("frame")

        _joints = d.pop("joints", UNSET)
        joints: MetricFrameJoints | Unset
        if isinstance(_joints, Unset):
            joints = UNSET
        else:
            joints = MetricFrameJoints.from_dict(_joints)

        _objects = d.pop("objects", UNSET)
        objects: MetricFrameObjects | Unset
        if isinstance(_objects, Unset):
            objects = UNSET
        else:
            objects = MetricFrameObjects.from_dict(_objects)

        metric_frame = cls(
            frame=frame,
            joints=joints,
            objects=objects,
        )

        return metric_frame

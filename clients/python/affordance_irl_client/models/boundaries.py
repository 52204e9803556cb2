from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Boundaries")


@_attrs_define
class Boundaries:
    """
    Attributes:
        unit (str):
        touch (float):
        near (float):
        medium (float):
    """

    unit: str
    touch: float
    near: float
    medium: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        unit = self.unit

        touch = self.touch

        near = self.near

        medium = self.medium

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "unit": unit,
                "touch": touch,
                "near": near,
                "medium": medium,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        unit = d.pop("unit")

        touch = d.pop("touch")

        near = d.pop("near")

        medium = d.pop("medium")

        boundaries = cls(
            unit=unit,
            touch=touch,
            near=near,
            medium=medium,
        )

        boundaries.additional_properties = d
        return boundaries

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

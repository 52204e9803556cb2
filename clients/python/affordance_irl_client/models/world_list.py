from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.world_out import WorldOut


T = TypeVar("T", bound="WorldList")


@_attrs_define
class WorldList:
    """
    Attributes:
        worlds (list[WorldOut]):
    """

    worlds: list[WorldOut]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        worlds = []
        for worlds_item_data in self.worlds:
            worlds_item = worlds_item_data.to_dict()
            worlds.append(worlds_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "worlds": worlds,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.world_out import WorldOut  # noqa: PLC0415

        d = dict(src_dict)
        worlds = []
        _worlds = d.pop("worlds")
        for worlds_item_data in _worlds:
            worlds_item = WorldOut.from_dict(worlds_item_data)

            worlds.append(worlds_item)

        world_list = cls(
            worlds=worlds,
        )

        world_list.additional_properties = d
        return world_list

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

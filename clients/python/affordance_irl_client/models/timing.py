from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Timing")


@_attrs_define
class Timing:
    """
    Attributes:
        total_ms (float):
        abstraction_ms (float): SCAE and the Advisor's action advice
        ranking_ms (float): MLIRL on the demonstration and the ranking
    """

    total_ms: float
    abstraction_ms: float
    ranking_ms: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        total_ms = self.total_ms

        abstraction_ms = self.abstraction_ms

        ranking_ms = self.ranking_ms

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "total_ms": total_ms,
                "abstraction_ms": abstraction_ms,
                "ranking_ms": ranking_ms,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        total_ms = d.pop("total_ms")

        abstraction_ms = d.pop("abstraction_ms")

        ranking_ms = d.pop("ranking_ms")

        timing = cls(
            total_ms=total_ms,
            abstraction_ms=abstraction_ms,
            ranking_ms=ranking_ms,
        )

        timing.additional_properties = d
        return timing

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.state_advice_response_units import StateAdviceResponseUnits


T = TypeVar("T", bound="StateAdviceResponse")


@_attrs_define
class StateAdviceResponse:
    """
    Attributes:
        vocabulary (list[str]): QDC relations, nearest first
        units (StateAdviceResponseUnits): region upper bounds per unit
    """

    vocabulary: list[str]
    units: StateAdviceResponseUnits
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        vocabulary = self.vocabulary

        units = self.units.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "vocabulary": vocabulary,
                "units": units,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.state_advice_response_units import StateAdviceResponseUnits  # noqa: PLC0415

        d = dict(src_dict)
        vocabulary = cast(list[str], d.pop("vocabulary"))

        units = StateAdviceResponseUnits.from_dict(d.pop("units"))

        state_advice_response = cls(
            vocabulary=vocabulary,
            units=units,
        )

        state_advice_response.additional_properties = d
        return state_advice_response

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

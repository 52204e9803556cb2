from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.intent_advice_response_levels import IntentAdviceResponseLevels


T = TypeVar("T", bound="IntentAdviceResponse")


@_attrs_define
class IntentAdviceResponse:
    """
    Attributes:
        model (str):
        levels (IntentAdviceResponseLevels):
    """

    model: str
    levels: IntentAdviceResponseLevels
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        model = self.model

        levels = self.levels.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "model": model,
                "levels": levels,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.intent_advice_response_levels import IntentAdviceResponseLevels  # noqa: PLC0415

        d = dict(src_dict)
        model = d.pop("model")

        levels = IntentAdviceResponseLevels.from_dict(d.pop("levels"))

        intent_advice_response = cls(
            model=model,
            levels=levels,
        )

        intent_advice_response.additional_properties = d
        return intent_advice_response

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

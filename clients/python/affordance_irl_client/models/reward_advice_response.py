from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.reward_advice_response_weights import RewardAdviceResponseWeights


T = TypeVar("T", bound="RewardAdviceResponse")


@_attrs_define
class RewardAdviceResponse:
    """
    Attributes:
        weights (RewardAdviceResponseWeights): initial reward weight per feature
        demonstrations (int):
        steps (int): steps of the first trajectory the advice comes from
    """

    weights: RewardAdviceResponseWeights
    demonstrations: int
    steps: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        weights = self.weights.to_dict()

        demonstrations = self.demonstrations

        steps = self.steps

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "weights": weights,
                "demonstrations": demonstrations,
                "steps": steps,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.reward_advice_response_weights import RewardAdviceResponseWeights  # noqa: PLC0415

        d = dict(src_dict)
        weights = RewardAdviceResponseWeights.from_dict(d.pop("weights"))

        demonstrations = d.pop("demonstrations")

        steps = d.pop("steps")

        reward_advice_response = cls(
            weights=weights,
            demonstrations=demonstrations,
            steps=steps,
        )

        reward_advice_response.additional_properties = d
        return reward_advice_response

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

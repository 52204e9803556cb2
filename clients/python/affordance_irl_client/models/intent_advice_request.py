from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.intent_advice_request_weights import IntentAdviceRequestWeights


T = TypeVar("T", bound="IntentAdviceRequest")


@_attrs_define
class IntentAdviceRequest:
    """
    Attributes:
        criteria (list[str]): feature names
        weights (IntentAdviceRequestWeights): intent -> reward weights in criteria order, one per criterion
    """

    criteria: list[str]
    weights: IntentAdviceRequestWeights

    def to_dict(self) -> dict[str, Any]:
        criteria = self.criteria

        weights = self.weights.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "criteria": criteria,
                "weights": weights,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.intent_advice_request_weights import IntentAdviceRequestWeights  # noqa: PLC0415

        d = dict(src_dict)
        criteria = cast(list[str], d.pop("criteria"))

        weights = IntentAdviceRequestWeights.from_dict(d.pop("weights"))

        intent_advice_request = cls(
            criteria=criteria,
            weights=weights,
        )

        return intent_advice_request

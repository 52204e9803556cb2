from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.intent_advice_out_consistency_ratios import IntentAdviceOutConsistencyRatios
    from ..models.intent_advice_out_pairwise import IntentAdviceOutPairwise
    from ..models.intent_advice_out_priorities import IntentAdviceOutPriorities


T = TypeVar("T", bound="IntentAdviceOut")


@_attrs_define
class IntentAdviceOut:
    """
    Attributes:
        intents (list[str]):
        criteria (list[str]):
        pairwise (IntentAdviceOutPairwise): criterion -> Saaty matrix
        priorities (IntentAdviceOutPriorities): intent -> criterion -> a_ij
        consistency_ratios (IntentAdviceOutConsistencyRatios):
        inconsistent (list[str]):
    """

    intents: list[str]
    criteria: list[str]
    pairwise: IntentAdviceOutPairwise
    priorities: IntentAdviceOutPriorities
    consistency_ratios: IntentAdviceOutConsistencyRatios
    inconsistent: list[str]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        intents = self.intents

        criteria = self.criteria

        pairwise = self.pairwise.to_dict()

        priorities = self.priorities.to_dict()

        consistency_ratios = self.consistency_ratios.to_dict()

        inconsistent = self.inconsistent

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "intents": intents,
                "criteria": criteria,
                "pairwise": pairwise,
                "priorities": priorities,
                "consistency_ratios": consistency_ratios,
                "inconsistent": inconsistent,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.intent_advice_out_consistency_ratios import IntentAdviceOutConsistencyRatios  # noqa: PLC0415
        from ..models.intent_advice_out_pairwise import IntentAdviceOutPairwise  # noqa: PLC0415
        from ..models.intent_advice_out_priorities import IntentAdviceOutPriorities  # noqa: PLC0415

        d = dict(src_dict)
        intents = cast(list[str], d.pop("intents"))

        criteria = cast(list[str], d.pop("criteria"))

        pairwise = IntentAdviceOutPairwise.from_dict(d.pop("pairwise"))

        priorities = IntentAdviceOutPriorities.from_dict(d.pop("priorities"))

        consistency_ratios = IntentAdviceOutConsistencyRatios.from_dict(d.pop("consistency_ratios"))

        inconsistent = cast(list[str], d.pop("inconsistent"))

        intent_advice_out = cls(
            intents=intents,
            criteria=criteria,
            pairwise=pairwise,
            priorities=priorities,
            consistency_ratios=consistency_ratios,
            inconsistent=inconsistent,
        )

        intent_advice_out.additional_properties = d
        return intent_advice_out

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.action_advice_response_action_marginals import ActionAdviceResponseActionMarginals
    from ..models.action_advice_response_affordance_marginals import ActionAdviceResponseAffordanceMarginals
    from ..models.action_advice_response_affordances import ActionAdviceResponseAffordances
    from ..models.action_advice_response_segment import ActionAdviceResponseSegment
    from ..models.action_advice_response_summary import ActionAdviceResponseSummary
    from ..models.advice_context import AdviceContext


T = TypeVar("T", bound="ActionAdviceResponse")


@_attrs_define
class ActionAdviceResponse:
    """
    Attributes:
        action (str): the most probable base action
        action_marginals (ActionAdviceResponseActionMarginals):
        affordances (ActionAdviceResponseAffordances): each object's most probable affordance
        affordance_marginals (ActionAdviceResponseAffordanceMarginals):
        segment (ActionAdviceResponseSegment): start and end frame of the segment
        context (AdviceContext): The context the segment was read in, given or assumed.
        summary (ActionAdviceResponseSummary):
        seconds (float):
        cached (bool):
    """

    action: str
    action_marginals: ActionAdviceResponseActionMarginals
    affordances: ActionAdviceResponseAffordances
    affordance_marginals: ActionAdviceResponseAffordanceMarginals
    segment: ActionAdviceResponseSegment
    context: AdviceContext
    summary: ActionAdviceResponseSummary
    seconds: float
    cached: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        action = self.action

        action_marginals = self.action_marginals.to_dict()

        affordances = self.affordances.to_dict()

        affordance_marginals = self.affordance_marginals.to_dict()

        segment = self.segment.to_dict()

        context = self.context.to_dict()

        summary = self.summary.to_dict()

        seconds = self.seconds

        cached = self.cached

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "action": action,
                "action_marginals": action_marginals,
                "affordances": affordances,
                "affordance_marginals": affordance_marginals,
                "segment": segment,
                "context": context,
                "summary": summary,
                "seconds": seconds,
                "cached": cached,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.action_advice_response_action_marginals import ActionAdviceResponseActionMarginals  # noqa: PLC0415
        from ..models.action_advice_response_affordance_marginals import ActionAdviceResponseAffordanceMarginals  # noqa: PLC0415
        from ..models.action_advice_response_affordances import ActionAdviceResponseAffordances  # noqa: PLC0415
        from ..models.action_advice_response_segment import ActionAdviceResponseSegment  # noqa: PLC0415
        from ..models.action_advice_response_summary import ActionAdviceResponseSummary  # noqa: PLC0415
        from ..models.advice_context import AdviceContext  # noqa: PLC0415

        d = dict(src_dict)
        action = d.pop("action")

        action_marginals = ActionAdviceResponseActionMarginals.from_dict(d.pop("action_marginals"))

        affordances = ActionAdviceResponseAffordances.from_dict(d.pop("affordances"))

        affordance_marginals = ActionAdviceResponseAffordanceMarginals.from_dict(d.pop("affordance_marginals"))

        segment = ActionAdviceResponseSegment.from_dict(d.pop("segment"))

        context = AdviceContext.from_dict(d.pop("context"))

        summary = ActionAdviceResponseSummary.from_dict(d.pop("summary"))

        seconds = d.pop("seconds")

        cached = d.pop("cached")

        action_advice_response = cls(
            action=action,
            action_marginals=action_marginals,
            affordances=affordances,
            affordance_marginals=affordance_marginals,
            segment=segment,
            context=context,
            summary=summary,
            seconds=seconds,
            cached=cached,
        )

        action_advice_response.additional_properties = d
        return action_advice_response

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

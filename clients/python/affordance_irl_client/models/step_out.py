from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.step_out_source import StepOutSource
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.step_out_action_marginals_type_0 import StepOutActionMarginalsType0
    from ..models.step_out_affordance_marginals_type_0 import StepOutAffordanceMarginalsType0
    from ..models.step_out_affordances import StepOutAffordances
    from ..models.step_out_summary_type_0 import StepOutSummaryType0


T = TypeVar("T", bound="StepOut")


@_attrs_define
class StepOut:
    """
    Attributes:
        start (int):
        end (int):
        action (str):
        affordances (StepOutAffordances):
        source (StepOutSource):
        action_marginals (None | StepOutActionMarginalsType0 | Unset):
        affordance_marginals (None | StepOutAffordanceMarginalsType0 | Unset):
        summary (None | StepOutSummaryType0 | Unset): inferred steps: the SCAE summary of each object's relations
        provisional (bool | Unset): streams: the last state, still open (later frames may extend it, cut it or change
            its action); always false for a whole demonstration, and at the symbolic level, whose segments come whole
            Default: False.
    """

    start: int
    end: int
    action: str
    affordances: StepOutAffordances
    source: StepOutSource
    action_marginals: None | StepOutActionMarginalsType0 | Unset = UNSET
    affordance_marginals: None | StepOutAffordanceMarginalsType0 | Unset = UNSET
    summary: None | StepOutSummaryType0 | Unset = UNSET
    provisional: bool | Unset = False
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.step_out_action_marginals_type_0 import StepOutActionMarginalsType0  # noqa: PLC0415
        from ..models.step_out_affordance_marginals_type_0 import StepOutAffordanceMarginalsType0  # noqa: PLC0415
        from ..models.step_out_summary_type_0 import StepOutSummaryType0  # noqa: PLC0415

        start = self.start

        end = self.end

        action = self.action

        affordances = self.affordances.to_dict()

        source = self.source.value

        action_marginals: dict[str, Any] | None | Unset
        if isinstance(self.action_marginals, Unset):
            action_marginals = UNSET
        elif isinstance(self.action_marginals, StepOutActionMarginalsType0):
            action_marginals = self.action_marginals.to_dict()
        else:
            action_marginals = self.action_marginals

        affordance_marginals: dict[str, Any] | None | Unset
        if isinstance(self.affordance_marginals, Unset):
            affordance_marginals = UNSET
        elif isinstance(self.affordance_marginals, StepOutAffordanceMarginalsType0):
            affordance_marginals = self.affordance_marginals.to_dict()
        else:
            affordance_marginals = self.affordance_marginals

        summary: dict[str, Any] | None | Unset
        if isinstance(self.summary, Unset):
            summary = UNSET
        elif isinstance(self.summary, StepOutSummaryType0):
            summary = self.summary.to_dict()
        else:
            summary = self.summary

        provisional = self.provisional

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "start": start,
                "end": end,
                "action": action,
                "affordances": affordances,
                "source": source,
            }
        )
        if action_marginals is not UNSET:
            field_dict["action_marginals"] = action_marginals
        if affordance_marginals is not UNSET:
            field_dict["affordance_marginals"] = affordance_marginals
        if summary is not UNSET:
            field_dict["summary"] = summary
        if provisional is not UNSET:
            field_dict["provisional"] = provisional

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.step_out_action_marginals_type_0 import StepOutActionMarginalsType0  # noqa: PLC0415
        from ..models.step_out_affordance_marginals_type_0 import StepOutAffordanceMarginalsType0  # noqa: PLC0415
        from ..models.step_out_affordances import StepOutAffordances  # noqa: PLC0415
        from ..models.step_out_summary_type_0 import StepOutSummaryType0  # noqa: PLC0415

        d = dict(src_dict)
        start = d.pop("start")

        end = d.pop("end")

        action = d.pop("action")

        affordances = StepOutAffordances.from_dict(d.pop("affordances"))

        source = StepOutSource(d.pop("source"))

        def _parse_action_marginals(data: object) -> None | StepOutActionMarginalsType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                action_marginals_type_0 = StepOutActionMarginalsType0.from_dict(data)

                return action_marginals_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StepOutActionMarginalsType0 | Unset, data)

        action_marginals = _parse_action_marginals(d.pop("action_marginals", UNSET))

        def _parse_affordance_marginals(data: object) -> None | StepOutAffordanceMarginalsType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                affordance_marginals_type_0 = StepOutAffordanceMarginalsType0.from_dict(data)

                return affordance_marginals_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StepOutAffordanceMarginalsType0 | Unset, data)

        affordance_marginals = _parse_affordance_marginals(d.pop("affordance_marginals", UNSET))

        def _parse_summary(data: object) -> None | StepOutSummaryType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                summary_type_0 = StepOutSummaryType0.from_dict(data)

                return summary_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StepOutSummaryType0 | Unset, data)

        summary = _parse_summary(d.pop("summary", UNSET))

        provisional = d.pop("provisional", UNSET)

        step_out = cls(
            start=start,
            end=end,
            action=action,
            affordances=affordances,
            source=source,
            action_marginals=action_marginals,
            affordance_marginals=affordance_marginals,
            summary=summary,
            provisional=provisional,
        )

        step_out.additional_properties = d
        return step_out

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

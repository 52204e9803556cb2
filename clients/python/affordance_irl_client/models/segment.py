from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..models.segment_action import SegmentAction
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.segment_affordances import SegmentAffordances


T = TypeVar("T", bound="Segment")


@_attrs_define
class Segment:
    """
    Attributes:
        start (int): first frame, inclusive
        end (int): last frame, inclusive; >= start
        action (SegmentAction): the base action done in the segment, one of the world's (GET /worlds)
        affordances (SegmentAffordances | Unset): object id -> its affordance in the segment, one of the world's
    """

    start: int
    end: int
    action: SegmentAction
    affordances: SegmentAffordances | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        start = self.start

        end = self.end

        action = self.action.value

        affordances: dict[str, Any] | Unset = UNSET
        if not isinstance(self.affordances, Unset):
            affordances = self.affordances.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "start": start,
                "end": end,
                "action": action,
            }
        )
        if affordances is not UNSET:
            field_dict["affordances"] = affordances

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.segment_affordances import SegmentAffordances  # noqa: PLC0415

        d = dict(src_dict)
        start = d.pop("start")

        end = d.pop("end")

        action = SegmentAction(d.pop("action"))

        _affordances = d.pop("affordances", UNSET)
        affordances: SegmentAffordances | Unset
        if isinstance(_affordances, Unset):
            affordances = UNSET
        else:
            affordances = SegmentAffordances.from_dict(_affordances)

        segment = cls(
            start=start,
            end=end,
            action=action,
            affordances=affordances,
        )

        return segment

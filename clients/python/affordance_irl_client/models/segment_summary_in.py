from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.segment_summary_in_objects import SegmentSummaryInObjects


T = TypeVar("T", bound="SegmentSummaryIn")


@_attrs_define
class SegmentSummaryIn:
    """
    Attributes:
        start (int):
        end (int):
        objects (SegmentSummaryInObjects):
    """

    start: int
    end: int
    objects: SegmentSummaryInObjects

    def to_dict(self) -> dict[str, Any]:
        start = self.start

        end = self.end

        objects = self.objects.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "start": start,
                "end": end,
                "objects": objects,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.segment_summary_in_objects import SegmentSummaryInObjects  # noqa: PLC0415

        d = dict(src_dict)
        start = d.pop("start")

        end = d.pop("end")

        objects = SegmentSummaryInObjects.from_dict(d.pop("objects"))

        segment_summary_in = cls(
            start=start,
            end=end,
            objects=objects,
        )

        return segment_summary_in

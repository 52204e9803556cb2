from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.object_summary_in_hand_end import ObjectSummaryInHandEnd
from ..models.object_summary_in_hand_nearest import ObjectSummaryInHandNearest
from ..models.object_summary_in_hand_start import ObjectSummaryInHandStart
from ..models.object_summary_in_head_nearest import ObjectSummaryInHeadNearest

T = TypeVar("T", bound="ObjectSummaryIn")


@_attrs_define
class ObjectSummaryIn:
    """One object's relations across a segment, as SCAE summarises them.

    Attributes:
        hand_nearest (ObjectSummaryInHandNearest):
        hand_start (ObjectSummaryInHandStart):
        hand_end (ObjectSummaryInHandEnd):
        head_nearest (ObjectSummaryInHeadNearest):
        hand_contact_made (bool):
        hand_contact_broken (bool):
        approached (bool):
        retreated (bool):
        touches_object (bool):
        object_contact_made (bool):
        object_contact_broken (bool):
    """

    hand_nearest: ObjectSummaryInHandNearest
    hand_start: ObjectSummaryInHandStart
    hand_end: ObjectSummaryInHandEnd
    head_nearest: ObjectSummaryInHeadNearest
    hand_contact_made: bool
    hand_contact_broken: bool
    approached: bool
    retreated: bool
    touches_object: bool
    object_contact_made: bool
    object_contact_broken: bool

    def to_dict(self) -> dict[str, Any]:
        hand_nearest = self.hand_nearest.value

        hand_start = self.hand_start.value

        hand_end = self.hand_end.value

        head_nearest = self.head_nearest.value

        hand_contact_made = self.hand_contact_made

        hand_contact_broken = self.hand_contact_broken

        approached = self.approached

        retreated = self.retreated

        touches_object = self.touches_object

        object_contact_made = self.object_contact_made

        object_contact_broken = self.object_contact_broken

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "hand_nearest": hand_nearest,
                "hand_start": hand_start,
                "hand_end": hand_end,
                "head_nearest": head_nearest,
                "hand_contact_made": hand_contact_made,
                "hand_contact_broken": hand_contact_broken,
                "approached": approached,
                "retreated": retreated,
                "touches_object": touches_object,
                "object_contact_made": object_contact_made,
                "object_contact_broken": object_contact_broken,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        hand_nearest = ObjectSummaryInHandNearest(d.pop("hand_nearest"))

        hand_start = ObjectSummaryInHandStart(d.pop("hand_start"))

        hand_end = ObjectSummaryInHandEnd(d.pop("hand_end"))

        head_nearest = ObjectSummaryInHeadNearest(d.pop("head_nearest"))

        hand_contact_made = d.pop("hand_contact_made")

        hand_contact_broken = d.pop("hand_contact_broken")

        approached = d.pop("approached")

        retreated = d.pop("retreated")

        touches_object = d.pop("touches_object")

        object_contact_made = d.pop("object_contact_made")

        object_contact_broken = d.pop("object_contact_broken")

        object_summary_in = cls(
            hand_nearest=hand_nearest,
            hand_start=hand_start,
            hand_end=hand_end,
            head_nearest=head_nearest,
            hand_contact_made=hand_contact_made,
            hand_contact_broken=hand_contact_broken,
            approached=approached,
            retreated=retreated,
            touches_object=touches_object,
            object_contact_made=object_contact_made,
            object_contact_broken=object_contact_broken,
        )

        return object_summary_in

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.relation_frame_pairs import RelationFramePairs


T = TypeVar("T", bound="RelationFrame")


@_attrs_define
class RelationFrame:
    """
    Attributes:
        frame (int): frame number; frames increase
        pairs (RelationFramePairs): 'A|B' (two entities: object ids or joint names) -> their QDC relation
    """

    frame: int
    pairs: RelationFramePairs

    def to_dict(self) -> dict[str, Any]:
        frame = self.frame

        pairs = self.pairs.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "frame": frame,
                "pairs": pairs,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.relation_frame_pairs import RelationFramePairs  # noqa: PLC0415

        d = dict(src_dict)
        frame = d.pop("frame")

        pairs = RelationFramePairs.from_dict(d.pop("pairs"))

        relation_frame = cls(
            frame=frame,
            pairs=pairs,
        )

        return relation_frame

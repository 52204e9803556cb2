from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.boundaries import Boundaries
    from ..models.relation_frame import RelationFrame
    from ..models.span import Span


T = TypeVar("T", bound="StateResponse")


@_attrs_define
class StateResponse:
    """
    Attributes:
        units (str):
        boundaries (Boundaries):
        relations (list[RelationFrame]):
        segments (list[Span]):
    """

    units: str
    boundaries: Boundaries
    relations: list[RelationFrame]
    segments: list[Span]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        units = self.units

        boundaries = self.boundaries.to_dict()

        relations = []
        for relations_item_data in self.relations:
            relations_item = relations_item_data.to_dict()
            relations.append(relations_item)

        segments = []
        for segments_item_data in self.segments:
            segments_item = segments_item_data.to_dict()
            segments.append(segments_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "units": units,
                "boundaries": boundaries,
                "relations": relations,
                "segments": segments,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.boundaries import Boundaries  # noqa: PLC0415
        from ..models.relation_frame import RelationFrame  # noqa: PLC0415
        from ..models.span import Span  # noqa: PLC0415

        d = dict(src_dict)
        units = d.pop("units")

        boundaries = Boundaries.from_dict(d.pop("boundaries"))

        relations = []
        _relations = d.pop("relations")
        for relations_item_data in _relations:
            relations_item = RelationFrame.from_dict(relations_item_data)

            relations.append(relations_item)

        segments = []
        _segments = d.pop("segments")
        for segments_item_data in _segments:
            segments_item = Span.from_dict(segments_item_data)

            segments.append(segments_item)

        state_response = cls(
            units=units,
            boundaries=boundaries,
            relations=relations,
            segments=segments,
        )

        state_response.additional_properties = d
        return state_response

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

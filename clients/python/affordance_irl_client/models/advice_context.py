from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="AdviceContext")


@_attrs_define
class AdviceContext:
    """The context the segment was read in, given or assumed.

    Attributes:
        previous_frame (int | None): the frame read as the segment's before (previous_relations or previous_frame);
            null: none was given, so the segment's first frame is its own before, as for a demonstration's first state (or a
            summary was given, which carries its changes)
        previous_action (None | str): the action of the state before, as given to the MLN; null: none was given, the
            segment was read as the first state of its activity
    """

    previous_frame: int | None
    previous_action: None | str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        previous_frame: int | None
        previous_frame = self.previous_frame

        previous_action: None | str
        previous_action = self.previous_action

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "previous_frame": previous_frame,
                "previous_action": previous_action,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_previous_frame(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        previous_frame = _parse_previous_frame(d.pop("previous_frame"))

        def _parse_previous_action(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        previous_action = _parse_previous_action(d.pop("previous_action"))

        advice_context = cls(
            previous_frame=previous_frame,
            previous_action=previous_action,
        )

        advice_context.additional_properties = d
        return advice_context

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

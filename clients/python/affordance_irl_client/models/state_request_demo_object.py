from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..models.state_request_demo_object_type import StateRequestDemoObjectType

T = TypeVar("T", bound="StateRequestDemoObject")


@_attrs_define
class StateRequestDemoObject:
    """
    Attributes:
        id (str): the object's id in pair keys and frames; not a joint name
        type_ (StateRequestDemoObjectType): an object type the ontology knows (GET /ontology/objects), e.g. bowl, cup
    """

    id: str
    type_: StateRequestDemoObjectType

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        type_ = self.type_.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "id": id,
                "type": type_,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        id = d.pop("id")

        type_ = StateRequestDemoObjectType(d.pop("type"))

        state_request_demo_object = cls(
            id=id,
            type_=type_,
        )

        return state_request_demo_object

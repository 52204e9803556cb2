from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.object_knowledge_out_parts import ObjectKnowledgeOutParts


T = TypeVar("T", bound="ObjectKnowledgeOut")


@_attrs_define
class ObjectKnowledgeOut:
    """
    Attributes:
        type_ (str):
        owl_class (str):
        volume (str):
        weight (str):
        shape (str):
        concavity (str):
        base_concavity (str):
        parts (ObjectKnowledgeOutParts):
        asserted_classes (list[str]):
        inferred_classes (list[str]):
        mln_properties (list[str]): the inferred classes as MLN evidence
        affordances (list[str]): what the type offers (opro:affords of its classes): the Action advice gives its objects
            no other affordance
    """

    type_: str
    owl_class: str
    volume: str
    weight: str
    shape: str
    concavity: str
    base_concavity: str
    parts: ObjectKnowledgeOutParts
    asserted_classes: list[str]
    inferred_classes: list[str]
    mln_properties: list[str]
    affordances: list[str]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        type_ = self.type_

        owl_class = self.owl_class

        volume = self.volume

        weight = self.weight

        shape = self.shape

        concavity = self.concavity

        base_concavity = self.base_concavity

        parts = self.parts.to_dict()

        asserted_classes = self.asserted_classes

        inferred_classes = self.inferred_classes

        mln_properties = self.mln_properties

        affordances = self.affordances

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "type": type_,
                "owl_class": owl_class,
                "volume": volume,
                "weight": weight,
                "shape": shape,
                "concavity": concavity,
                "base_concavity": base_concavity,
                "parts": parts,
                "asserted_classes": asserted_classes,
                "inferred_classes": inferred_classes,
                "mln_properties": mln_properties,
                "affordances": affordances,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.object_knowledge_out_parts import ObjectKnowledgeOutParts  # noqa: PLC0415

        d = dict(src_dict)
        type_ = d.pop("type")

        owl_class = d.pop("owl_class")

        volume = d.pop("volume")

        weight = d.pop("weight")

        shape = d.pop("shape")

        concavity = d.pop("concavity")

        base_concavity = d.pop("base_concavity")

        parts = ObjectKnowledgeOutParts.from_dict(d.pop("parts"))

        asserted_classes = cast(list[str], d.pop("asserted_classes"))

        inferred_classes = cast(list[str], d.pop("inferred_classes"))

        mln_properties = cast(list[str], d.pop("mln_properties"))

        affordances = cast(list[str], d.pop("affordances"))

        object_knowledge_out = cls(
            type_=type_,
            owl_class=owl_class,
            volume=volume,
            weight=weight,
            shape=shape,
            concavity=concavity,
            base_concavity=base_concavity,
            parts=parts,
            asserted_classes=asserted_classes,
            inferred_classes=inferred_classes,
            mln_properties=mln_properties,
            affordances=affordances,
        )

        object_knowledge_out.additional_properties = d
        return object_knowledge_out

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.sample_summary_levels_item import SampleSummaryLevelsItem

if TYPE_CHECKING:
    from ..models.demo_object import DemoObject


T = TypeVar("T", bound="SampleSummary")


@_attrs_define
class SampleSummary:
    """One demonstration of a served world's bundled sample (``GET /samples/{id}`` gives
    it).

        Attributes:
            id (str): the demonstration's id
            intent (None | str): its intent label (echoed by /recognize, never read)
            subject (None | str):
            levels (list[SampleSummaryLevelsItem]): the levels it carries, most concrete first
            objects (list[DemoObject]):
            first_frame (int):
            last_frame (int):
            bytes_ (int): size of the demonstration/v1 document
            world (str): the world it is of (GET /worlds)
            model (str): the model the service trained from this world's sample
    """

    id: str
    intent: None | str
    subject: None | str
    levels: list[SampleSummaryLevelsItem]
    objects: list[DemoObject]
    first_frame: int
    last_frame: int
    bytes_: int
    world: str
    model: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        intent: None | str
        intent = self.intent

        subject: None | str
        subject = self.subject

        levels = []
        for levels_item_data in self.levels:
            levels_item = levels_item_data.value
            levels.append(levels_item)

        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        first_frame = self.first_frame

        last_frame = self.last_frame

        bytes_ = self.bytes_

        world = self.world

        model = self.model

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "intent": intent,
                "subject": subject,
                "levels": levels,
                "objects": objects,
                "first_frame": first_frame,
                "last_frame": last_frame,
                "bytes": bytes_,
                "world": world,
                "model": model,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demo_object import DemoObject  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        def _parse_intent(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        intent = _parse_intent(d.pop("intent"))

        def _parse_subject(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        subject = _parse_subject(d.pop("subject"))

        levels = []
        _levels = d.pop("levels")
        for levels_item_data in _levels:
            levels_item = SampleSummaryLevelsItem(levels_item_data)

            levels.append(levels_item)

        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = DemoObject.from_dict(objects_item_data)

            objects.append(objects_item)

        first_frame = d.pop("first_frame")

        last_frame = d.pop("last_frame")

        bytes_ = d.pop("bytes")

        world = d.pop("world")

        model = d.pop("model")

        sample_summary = cls(
            id=id,
            intent=intent,
            subject=subject,
            levels=levels,
            objects=objects,
            first_frame=first_frame,
            last_frame=last_frame,
            bytes_=bytes_,
            world=world,
            model=model,
        )

        sample_summary.additional_properties = d
        return sample_summary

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

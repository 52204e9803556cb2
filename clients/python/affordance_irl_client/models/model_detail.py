from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.model_detail_levels import ModelDetailLevels
    from ..models.model_detail_training import ModelDetailTraining
    from ..models.stored_info import StoredInfo


T = TypeVar("T", bound="ModelDetail")


@_attrs_define
class ModelDetail:
    """
    Attributes:
        id (str):
        description (str):
        created (str):
        intents (list[str]):
        world (str): the world it was learned in (GET /worlds)
        levels (ModelDetailLevels):
        training (ModelDetailTraining):
        stored (None | StoredInfo | Unset):
    """

    id: str
    description: str
    created: str
    intents: list[str]
    world: str
    levels: ModelDetailLevels
    training: ModelDetailTraining
    stored: None | StoredInfo | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.stored_info import StoredInfo  # noqa: PLC0415

        id = self.id

        description = self.description

        created = self.created

        intents = self.intents

        world = self.world

        levels = self.levels.to_dict()

        training = self.training.to_dict()

        stored: dict[str, Any] | None | Unset
        if isinstance(self.stored, Unset):
            stored = UNSET
        elif isinstance(self.stored, StoredInfo):
            stored = self.stored.to_dict()
        else:
            stored = self.stored

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "description": description,
                "created": created,
                "intents": intents,
                "world": world,
                "levels": levels,
                "training": training,
            }
        )
        if stored is not UNSET:
            field_dict["stored"] = stored

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_detail_levels import ModelDetailLevels  # noqa: PLC0415
        from ..models.model_detail_training import ModelDetailTraining  # noqa: PLC0415
        from ..models.stored_info import StoredInfo  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        description = d.pop("description")

        created = d.pop("created")

        intents = cast(list[str], d.pop("intents"))

        world = d.pop("world")

        levels = ModelDetailLevels.from_dict(d.pop("levels"))

        training = ModelDetailTraining.from_dict(d.pop("training"))

        def _parse_stored(data: object) -> None | StoredInfo | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                stored_type_0 = StoredInfo.from_dict(data)

                return stored_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StoredInfo | Unset, data)

        stored = _parse_stored(d.pop("stored", UNSET))

        model_detail = cls(
            id=id,
            description=description,
            created=created,
            intents=intents,
            world=world,
            levels=levels,
            training=training,
            stored=stored,
        )

        model_detail.additional_properties = d
        return model_detail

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

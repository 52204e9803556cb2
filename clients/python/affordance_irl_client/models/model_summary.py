from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.stored_info import StoredInfo


T = TypeVar("T", bound="ModelSummary")


@_attrs_define
class ModelSummary:
    """
    Attributes:
        id (str):
        available (bool):
        error (None | str | Unset): why a stored model is refused
        description (str | Unset):  Default: ''.
        created (str | Unset):  Default: ''.
        intents (list[str] | Unset):
        levels (list[str] | Unset):
        world (None | str | Unset): the world it was learned in (GET /worlds)
        stored (None | StoredInfo | Unset):
    """

    id: str
    available: bool
    error: None | str | Unset = UNSET
    description: str | Unset = ""
    created: str | Unset = ""
    intents: list[str] | Unset = UNSET
    levels: list[str] | Unset = UNSET
    world: None | str | Unset = UNSET
    stored: None | StoredInfo | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.stored_info import StoredInfo  # noqa: PLC0415

        id = self.id

        available = self.available

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        description = self.description

        created = self.created

        intents: list[str] | Unset = UNSET
        if not isinstance(self.intents, Unset):
            intents = self.intents

        levels: list[str] | Unset = UNSET
        if not isinstance(self.levels, Unset):
            levels = self.levels

        world: None | str | Unset
        if isinstance(self.world, Unset):
            world = UNSET
        else:
            world = self.world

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
                "available": available,
            }
        )
        if error is not UNSET:
            field_dict["error"] = error
        if description is not UNSET:
            field_dict["description"] = description
        if created is not UNSET:
            field_dict["created"] = created
        if intents is not UNSET:
            field_dict["intents"] = intents
        if levels is not UNSET:
            field_dict["levels"] = levels
        if world is not UNSET:
            field_dict["world"] = world
        if stored is not UNSET:
            field_dict["stored"] = stored

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.stored_info import StoredInfo  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        available = d.pop("available")

        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        description = d.pop("description", UNSET)

        created = d.pop("created", UNSET)

        intents = cast(list[str], d.pop("intents", UNSET))

        levels = cast(list[str], d.pop("levels", UNSET))

        def _parse_world(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        world = _parse_world(d.pop("world", UNSET))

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

        model_summary = cls(
            id=id,
            available=available,
            error=error,
            description=description,
            created=created,
            intents=intents,
            levels=levels,
            world=world,
            stored=stored,
        )

        model_summary.additional_properties = d
        return model_summary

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

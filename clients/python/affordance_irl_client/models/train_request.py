from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.train_request_levels_type_0_item import TrainRequestLevelsType0Item
from ..models.train_request_method import TrainRequestMethod
from ..models.train_request_world import TrainRequestWorld
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demonstration import Demonstration


T = TypeVar("T", bound="TrainRequest")


@_attrs_define
class TrainRequest:
    """
    Attributes:
        id (str):
        demonstrations (list[Demonstration]): the training demonstrations; at least one has an intent label
        levels (list[TrainRequestLevelsType0Item] | None | Unset): levels to train (default: every level the
            demonstrations carry)
        description (str | Unset):  Default: ''.
        method (TrainRequestMethod | Unset): the model's default ranking method Default: TrainRequestMethod.AHP.
        contact_events (bool | Unset): below the symbolic level, also reward the events SCAE observes: contacts between
            objects made, broken and holding at the end, a hand's grasp and release, an object raised to the head Default:
            True.
        replace (bool | Unset): replace a stored model with the same id Default: False.
        world (None | str | TrainRequestWorld | Unset): the world the demonstrations are of, one the service serves (GET
            /worlds); default: its first
        learn_mln (bool | Unset): below the symbolic level, first learn the MLN weights from the demonstrations'
            labelled segments (with per-frame relations), infer the training trajectories with them and store them in the
            model, which is then recognised with them (training.mln says from how many); default: the service's MLNs
            Default: False.
    """

    id: str
    demonstrations: list[Demonstration]
    levels: list[TrainRequestLevelsType0Item] | None | Unset = UNSET
    description: str | Unset = ""
    method: TrainRequestMethod | Unset = TrainRequestMethod.AHP
    contact_events: bool | Unset = True
    replace: bool | Unset = False
    world: None | str | TrainRequestWorld | Unset = UNSET
    learn_mln: bool | Unset = False

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        demonstrations = []
        for demonstrations_item_data in self.demonstrations:
            demonstrations_item = demonstrations_item_data.to_dict()
            demonstrations.append(demonstrations_item)

        levels: list[str] | None | Unset
        if isinstance(self.levels, Unset):
            levels = UNSET
        elif isinstance(self.levels, list):
            levels = []
            for levels_type_0_item_data in self.levels:
                levels_type_0_item = levels_type_0_item_data.value
                levels.append(levels_type_0_item)

        else:
            levels = self.levels

        description = self.description

        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value

        contact_events = self.contact_events

        replace = self.replace

        world: None | str | Unset
        if isinstance(self.world, Unset):
            world = UNSET
        elif isinstance(self.world, TrainRequestWorld):
            world = self.world.value
        else:
            world = self.world

        learn_mln = self.learn_mln

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "id": id,
                "demonstrations": demonstrations,
            }
        )
        if levels is not UNSET:
            field_dict["levels"] = levels
        if description is not UNSET:
            field_dict["description"] = description
        if method is not UNSET:
            field_dict["method"] = method
        if contact_events is not UNSET:
            field_dict["contact_events"] = contact_events
        if replace is not UNSET:
            field_dict["replace"] = replace
        if world is not UNSET:
            field_dict["world"] = world
        if learn_mln is not UNSET:
            field_dict["learn_mln"] = learn_mln

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demonstration import Demonstration  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        demonstrations = []
        _demonstrations = d.pop("demonstrations")
        for demonstrations_item_data in _demonstrations:
            demonstrations_item = Demonstration.from_dict(demonstrations_item_data)

            demonstrations.append(demonstrations_item)

        def _parse_levels(data: object) -> list[TrainRequestLevelsType0Item] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                levels_type_0 = []
                _levels_type_0 = data
                for levels_type_0_item_data in _levels_type_0:
                    levels_type_0_item = TrainRequestLevelsType0Item(levels_type_0_item_data)

                    levels_type_0.append(levels_type_0_item)

                return levels_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[TrainRequestLevelsType0Item] | None | Unset, data)

        levels = _parse_levels(d.pop("levels", UNSET))

        description = d.pop("description", UNSET)

        _method = d.pop("method", UNSET)
        method: TrainRequestMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = TrainRequestMethod(_method)

        contact_events = d.pop("contact_events", UNSET)

        replace = d.pop("replace", UNSET)

        def _parse_world(data: object) -> None | str | TrainRequestWorld | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                world_type_3 = TrainRequestWorld(data)

                return world_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | str | TrainRequestWorld | Unset, data)

        world = _parse_world(d.pop("world", UNSET))

        learn_mln = d.pop("learn_mln", UNSET)

        train_request = cls(
            id=id,
            demonstrations=demonstrations,
            levels=levels,
            description=description,
            method=method,
            contact_events=contact_events,
            replace=replace,
            world=world,
            learn_mln=learn_mln,
        )

        return train_request

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.world_out_action_aliases import WorldOutActionAliases
    from ..models.world_out_affordance_aliases import WorldOutAffordanceAliases


T = TypeVar("T", bound="WorldOut")


@_attrs_define
class WorldOut:
    """One served world: the names a demonstration of it may give (a model of the world
    refuses any other, 422 naming these) and what its labels and affordances are.

        Attributes:
            name (str): the world's name (a model records it; POST /models takes it)
            title (str):
            default (bool): whether it is the default model's and the Advisor's
            intents (list[str]):
            object_types (list[str]): the object types its O-PrO module describes
            actions (list[str]): its base actions
            action_aliases (WorldOutActionAliases): alias -> the action it stands for
            idle_action (str): the action of a segment where nothing is done
            affordances (list[str]):
            affordance_aliases (WorldOutAffordanceAliases):
            reward_affordances (list[str]): the affordances the reward counts
            labels (list[str]): the dataset labels its conventions read (e.g. Breakfast's put_egg2plate)
    """

    name: str
    title: str
    default: bool
    intents: list[str]
    object_types: list[str]
    actions: list[str]
    action_aliases: WorldOutActionAliases
    idle_action: str
    affordances: list[str]
    affordance_aliases: WorldOutAffordanceAliases
    reward_affordances: list[str]
    labels: list[str]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        title = self.title

        default = self.default

        intents = self.intents

        object_types = self.object_types

        actions = self.actions

        action_aliases = self.action_aliases.to_dict()

        idle_action = self.idle_action

        affordances = self.affordances

        affordance_aliases = self.affordance_aliases.to_dict()

        reward_affordances = self.reward_affordances

        labels = self.labels

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "title": title,
                "default": default,
                "intents": intents,
                "object_types": object_types,
                "actions": actions,
                "action_aliases": action_aliases,
                "idle_action": idle_action,
                "affordances": affordances,
                "affordance_aliases": affordance_aliases,
                "reward_affordances": reward_affordances,
                "labels": labels,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.world_out_action_aliases import WorldOutActionAliases  # noqa: PLC0415
        from ..models.world_out_affordance_aliases import WorldOutAffordanceAliases  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        title = d.pop("title")

        default = d.pop("default")

        intents = cast(list[str], d.pop("intents"))

        object_types = cast(list[str], d.pop("object_types"))

        actions = cast(list[str], d.pop("actions"))

        action_aliases = WorldOutActionAliases.from_dict(d.pop("action_aliases"))

        idle_action = d.pop("idle_action")

        affordances = cast(list[str], d.pop("affordances"))

        affordance_aliases = WorldOutAffordanceAliases.from_dict(d.pop("affordance_aliases"))

        reward_affordances = cast(list[str], d.pop("reward_affordances"))

        labels = cast(list[str], d.pop("labels"))

        world_out = cls(
            name=name,
            title=title,
            default=default,
            intents=intents,
            object_types=object_types,
            actions=actions,
            action_aliases=action_aliases,
            idle_action=idle_action,
            affordances=affordances,
            affordance_aliases=affordance_aliases,
            reward_affordances=reward_affordances,
            labels=labels,
        )

        world_out.additional_properties = d
        return world_out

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

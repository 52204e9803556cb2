from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="EpisodeStep")


@_attrs_define
class EpisodeStep:
    """
    Attributes:
        action (int): index of the action taken
        features (list[list[float]]): phi(s, a) of every action in the step's state
    """

    action: int
    features: list[list[float]]

    def to_dict(self) -> dict[str, Any]:
        action = self.action

        features = []
        for features_item_data in self.features:
            features_item = features_item_data

            features.append(features_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "action": action,
                "features": features,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        features = []
        _features = d.pop("features")
        for features_item_data in _features:
            features_item = cast(list[float], features_item_data)

            features.append(features_item)

        episode_step = cls(
            action=action,
            features=features,
        )

        return episode_step

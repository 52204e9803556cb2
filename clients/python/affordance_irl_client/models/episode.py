from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.episode_step import EpisodeStep


T = TypeVar("T", bound="Episode")


@_attrs_define
class Episode:
    """A trajectory of a CA-MDP: the features along it (what the learner sends).

    Attributes:
        feature_names (list[str]):
        steps (list[EpisodeStep]):
    """

    feature_names: list[str]
    steps: list[EpisodeStep]

    def to_dict(self) -> dict[str, Any]:
        feature_names = self.feature_names

        steps = []
        for steps_item_data in self.steps:
            steps_item = steps_item_data.to_dict()
            steps.append(steps_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "feature_names": feature_names,
                "steps": steps,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.episode_step import EpisodeStep  # noqa: PLC0415

        d = dict(src_dict)
        feature_names = cast(list[str], d.pop("feature_names"))

        steps = []
        _steps = d.pop("steps")
        for steps_item_data in _steps:
            steps_item = EpisodeStep.from_dict(steps_item_data)

            steps.append(steps_item)

        episode = cls(
            feature_names=feature_names,
            steps=steps,
        )

        return episode

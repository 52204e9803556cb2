from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.reward_advice_request_level_type_0 import RewardAdviceRequestLevelType0
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demonstration import Demonstration
    from ..models.episode import Episode


T = TypeVar("T", bound="RewardAdviceRequest")


@_attrs_define
class RewardAdviceRequest:
    """Demonstrations of one intent, or (the learner's form) one episode of a CA-MDP.

    Attributes:
        demonstrations (list[Demonstration] | None | Unset):
        level (None | RewardAdviceRequestLevelType0 | Unset): a level every demonstration carries (default: each
            demonstration's most abstract)
        episode (Episode | None | Unset):
        unsought (float | Unset): weight of features never activated Default: -0.5.
    """

    demonstrations: list[Demonstration] | None | Unset = UNSET
    level: None | RewardAdviceRequestLevelType0 | Unset = UNSET
    episode: Episode | None | Unset = UNSET
    unsought: float | Unset = -0.5

    def to_dict(self) -> dict[str, Any]:
        from ..models.episode import Episode  # noqa: PLC0415

        demonstrations: list[dict[str, Any]] | None | Unset
        if isinstance(self.demonstrations, Unset):
            demonstrations = UNSET
        elif isinstance(self.demonstrations, list):
            demonstrations = []
            for demonstrations_type_0_item_data in self.demonstrations:
                demonstrations_type_0_item = demonstrations_type_0_item_data.to_dict()
                demonstrations.append(demonstrations_type_0_item)

        else:
            demonstrations = self.demonstrations

        level: None | str | Unset
        if isinstance(self.level, Unset):
            level = UNSET
        elif isinstance(self.level, RewardAdviceRequestLevelType0):
            level = self.level.value
        else:
            level = self.level

        episode: dict[str, Any] | None | Unset
        if isinstance(self.episode, Unset):
            episode = UNSET
        elif isinstance(self.episode, Episode):
            episode = self.episode.to_dict()
        else:
            episode = self.episode

        unsought = self.unsought

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if demonstrations is not UNSET:
            field_dict["demonstrations"] = demonstrations
        if level is not UNSET:
            field_dict["level"] = level
        if episode is not UNSET:
            field_dict["episode"] = episode
        if unsought is not UNSET:
            field_dict["unsought"] = unsought

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demonstration import Demonstration  # noqa: PLC0415
        from ..models.episode import Episode  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_demonstrations(data: object) -> list[Demonstration] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                demonstrations_type_0 = []
                _demonstrations_type_0 = data
                for demonstrations_type_0_item_data in _demonstrations_type_0:
                    demonstrations_type_0_item = Demonstration.from_dict(demonstrations_type_0_item_data)

                    demonstrations_type_0.append(demonstrations_type_0_item)

                return demonstrations_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[Demonstration] | None | Unset, data)

        demonstrations = _parse_demonstrations(d.pop("demonstrations", UNSET))

        def _parse_level(data: object) -> None | RewardAdviceRequestLevelType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                level_type_0 = RewardAdviceRequestLevelType0(data)

                return level_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RewardAdviceRequestLevelType0 | Unset, data)

        level = _parse_level(d.pop("level", UNSET))

        def _parse_episode(data: object) -> Episode | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                episode_type_0 = Episode.from_dict(data)

                return episode_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Episode | None | Unset, data)

        episode = _parse_episode(d.pop("episode", UNSET))

        unsought = d.pop("unsought", UNSET)

        reward_advice_request = cls(
            demonstrations=demonstrations,
            level=level,
            episode=episode,
            unsought=unsought,
        )

        return reward_advice_request

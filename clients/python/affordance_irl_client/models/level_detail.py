from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.level_detail_training import LevelDetailTraining
    from ..models.level_detail_weights import LevelDetailWeights


T = TypeVar("T", bound="LevelDetail")


@_attrs_define
class LevelDetail:
    """
    Attributes:
        method (str):
        beta (float):
        gamma (float):
        feature_names (list[str]):
        weights (LevelDetailWeights): intent -> feature -> weight
        training (LevelDetailTraining):
    """

    method: str
    beta: float
    gamma: float
    feature_names: list[str]
    weights: LevelDetailWeights
    training: LevelDetailTraining
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        method = self.method

        beta = self.beta

        gamma = self.gamma

        feature_names = self.feature_names

        weights = self.weights.to_dict()

        training = self.training.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "method": method,
                "beta": beta,
                "gamma": gamma,
                "feature_names": feature_names,
                "weights": weights,
                "training": training,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.level_detail_training import LevelDetailTraining  # noqa: PLC0415
        from ..models.level_detail_weights import LevelDetailWeights  # noqa: PLC0415

        d = dict(src_dict)
        method = d.pop("method")

        beta = d.pop("beta")

        gamma = d.pop("gamma")

        feature_names = cast(list[str], d.pop("feature_names"))

        weights = LevelDetailWeights.from_dict(d.pop("weights"))

        training = LevelDetailTraining.from_dict(d.pop("training"))

        level_detail = cls(
            method=method,
            beta=beta,
            gamma=gamma,
            feature_names=feature_names,
            weights=weights,
            training=training,
        )

        level_detail.additional_properties = d
        return level_detail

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

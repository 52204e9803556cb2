from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.recognize_response_level import RecognizeResponseLevel
from ..models.recognize_response_method import RecognizeResponseMethod
from ..models.recognize_response_model_level import RecognizeResponseModelLevel
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.driver import Driver
    from ..models.ranked_intent import RankedIntent
    from ..models.recognize_response_details import RecognizeResponseDetails
    from ..models.recognize_response_reward_weights_type_0 import RecognizeResponseRewardWeightsType0
    from ..models.timing import Timing
    from ..models.trajectory_out import TrajectoryOut


T = TypeVar("T", bound="RecognizeResponse")


@_attrs_define
class RecognizeResponse:
    """
    Attributes:
        demonstration_id (str):
        model (str):
        method (RecognizeResponseMethod):
        level (RecognizeResponseLevel): level of the demonstration the trajectory was built at
        model_level (RecognizeResponseModelLevel): level of the model's recognizer that ranked it
        intent (str): the intent ranked first
        best (list[str]): every intent tied for first place
        confidence (float | None): the probability that the top intent is right, calibrated on rankings of the model's
            training demonstrations by models that did not learn from them (on parts of them for a demonstration still going
            on, a stream before its end); null when the model has no calibration (too few training demonstrations)
        decided (bool): true when the confidence is at least the service's AFFIRL_DECIDE_AT (default 0.9) and nothing
            else stands in the way (see undecided)
        none_of_these (bool): the demonstration fits none of the model's intents: its actions' best log-likelihood per
            step under the intents' policies is below what held-out demonstrations of intents left out of training reached
        ranking (list[RankedIntent]):
        ties (list[list[str]]):
        drivers (list[Driver]): the features that drove the decision
        key_object (None | str): the object the key:* features are about: of the demonstration's objects, the one whose
            type the model's training demonstrations list first (ties: the first listed), so the order of the objects does
            not matter
        reward_weights (None | RecognizeResponseRewardWeightsType0): the demonstration's own MLIRL reward weights, by
            feature, when the request asked to explain (explain: true); null otherwise
        trajectory (TrajectoryOut):
        details (RecognizeResponseDetails): likelihood: log-likelihoods; ahp: criteria weights, consistency ratios
        warnings (list[str]): what was changed in the demonstration to resolve a known glitch of real data instead of
            refusing it, each naming the field and the change, e.g. 'segments[3].start: 120 moved to 121: the segment
            started on the frame segments[2] ends on (a CAD-120 labelling glitch); that frame stays with segments[2]'; empty
            when nothing was
        timing (Timing):
        undecided (None | str | Unset): why it is not decided: intents tie for first place, no hand handles any object,
            no step activates an affordance or an event, the demonstration fits none of the model's intents (none_of_these),
            the model has no calibrated confidence, or the confidence is under AFFIRL_DECIDE_AT
        labelled_intent (None | str | Unset): the demonstration's own intent label, echoed; never used
    """

    demonstration_id: str
    model: str
    method: RecognizeResponseMethod
    level: RecognizeResponseLevel
    model_level: RecognizeResponseModelLevel
    intent: str
    best: list[str]
    confidence: float | None
    decided: bool
    none_of_these: bool
    ranking: list[RankedIntent]
    ties: list[list[str]]
    drivers: list[Driver]
    key_object: None | str
    reward_weights: None | RecognizeResponseRewardWeightsType0
    trajectory: TrajectoryOut
    details: RecognizeResponseDetails
    warnings: list[str]
    timing: Timing
    undecided: None | str | Unset = UNSET
    labelled_intent: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.recognize_response_reward_weights_type_0 import RecognizeResponseRewardWeightsType0  # noqa: PLC0415

        demonstration_id = self.demonstration_id

        model = self.model

        method = self.method.value

        level = self.level.value

        model_level = self.model_level.value

        intent = self.intent

        best = self.best

        confidence: float | None
        confidence = self.confidence

        decided = self.decided

        none_of_these = self.none_of_these

        ranking = []
        for ranking_item_data in self.ranking:
            ranking_item = ranking_item_data.to_dict()
            ranking.append(ranking_item)

        ties = []
        for ties_item_data in self.ties:
            ties_item = ties_item_data

            ties.append(ties_item)

        drivers = []
        for drivers_item_data in self.drivers:
            drivers_item = drivers_item_data.to_dict()
            drivers.append(drivers_item)

        key_object: None | str
        key_object = self.key_object

        reward_weights: dict[str, Any] | None
        if isinstance(self.reward_weights, RecognizeResponseRewardWeightsType0):
            reward_weights = self.reward_weights.to_dict()
        else:
            reward_weights = self.reward_weights

        trajectory = self.trajectory.to_dict()

        details = self.details.to_dict()

        warnings = self.warnings

        timing = self.timing.to_dict()

        undecided: None | str | Unset
        if isinstance(self.undecided, Unset):
            undecided = UNSET
        else:
            undecided = self.undecided

        labelled_intent: None | str | Unset
        if isinstance(self.labelled_intent, Unset):
            labelled_intent = UNSET
        else:
            labelled_intent = self.labelled_intent

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "demonstration_id": demonstration_id,
                "model": model,
                "method": method,
                "level": level,
                "model_level": model_level,
                "intent": intent,
                "best": best,
                "confidence": confidence,
                "decided": decided,
                "none_of_these": none_of_these,
                "ranking": ranking,
                "ties": ties,
                "drivers": drivers,
                "key_object": key_object,
                "reward_weights": reward_weights,
                "trajectory": trajectory,
                "details": details,
                "warnings": warnings,
                "timing": timing,
            }
        )
        if undecided is not UNSET:
            field_dict["undecided"] = undecided
        if labelled_intent is not UNSET:
            field_dict["labelled_intent"] = labelled_intent

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.driver import Driver  # noqa: PLC0415
        from ..models.ranked_intent import RankedIntent  # noqa: PLC0415
        from ..models.recognize_response_details import RecognizeResponseDetails  # noqa: PLC0415
        from ..models.recognize_response_reward_weights_type_0 import RecognizeResponseRewardWeightsType0  # noqa: PLC0415
        from ..models.timing import Timing  # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut  # noqa: PLC0415

        d = dict(src_dict)
        demonstration_id = d.pop("demonstration_id")

        model = d.pop("model")

        method = RecognizeResponseMethod(d.pop("method"))

        level = RecognizeResponseLevel(d.pop("level"))

        model_level = RecognizeResponseModelLevel(d.pop("model_level"))

        intent = d.pop("intent")

        best = cast(list[str], d.pop("best"))

        def _parse_confidence(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        confidence = _parse_confidence(d.pop("confidence"))

        decided = d.pop("decided")

        none_of_these = d.pop("none_of_these")

        ranking = []
        _ranking = d.pop("ranking")
        for ranking_item_data in _ranking:
            ranking_item = RankedIntent.from_dict(ranking_item_data)

            ranking.append(ranking_item)

        ties = []
        _ties = d.pop("ties")
        for ties_item_data in _ties:
            ties_item = cast(list[str], ties_item_data)

            ties.append(ties_item)

        drivers = []
        _drivers = d.pop("drivers")
        for drivers_item_data in _drivers:
            drivers_item = Driver.from_dict(drivers_item_data)

            drivers.append(drivers_item)

        def _parse_key_object(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        key_object = _parse_key_object(d.pop("key_object"))

        def _parse_reward_weights(data: object) -> None | RecognizeResponseRewardWeightsType0:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                reward_weights_type_0 = RecognizeResponseRewardWeightsType0.from_dict(data)

                return reward_weights_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RecognizeResponseRewardWeightsType0, data)

        reward_weights = _parse_reward_weights(d.pop("reward_weights"))

        trajectory = TrajectoryOut.from_dict(d.pop("trajectory"))

        details = RecognizeResponseDetails.from_dict(d.pop("details"))

        warnings = cast(list[str], d.pop("warnings"))

        timing = Timing.from_dict(d.pop("timing"))

        def _parse_undecided(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        undecided = _parse_undecided(d.pop("undecided", UNSET))

        def _parse_labelled_intent(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        labelled_intent = _parse_labelled_intent(d.pop("labelled_intent", UNSET))

        recognize_response = cls(
            demonstration_id=demonstration_id,
            model=model,
            method=method,
            level=level,
            model_level=model_level,
            intent=intent,
            best=best,
            confidence=confidence,
            decided=decided,
            none_of_these=none_of_these,
            ranking=ranking,
            ties=ties,
            drivers=drivers,
            key_object=key_object,
            reward_weights=reward_weights,
            trajectory=trajectory,
            details=details,
            warnings=warnings,
            timing=timing,
            undecided=undecided,
            labelled_intent=labelled_intent,
        )

        recognize_response.additional_properties = d
        return recognize_response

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

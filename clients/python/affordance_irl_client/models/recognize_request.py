from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.recognize_request_level_type_0 import RecognizeRequestLevelType0
from ..models.recognize_request_method_type_0 import RecognizeRequestMethodType0
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demonstration import Demonstration


T = TypeVar("T", bound="RecognizeRequest")


@_attrs_define
class RecognizeRequest:
    """A demonstration to recognise, with options. A bare ``demonstration/v1`` document is
    accepted as the whole body too (options then come from the query string).

        Attributes:
            demonstration (Demonstration): One demonstration of a high-level activity (an intent).

                A segment that starts on the very frame the previous segment ends on (a glitch of CAD-120's
                labelings) is accepted: that frame stays with the previous segment, this one starts a frame
                later, and the change is reported (by the loaders; by /recognize in its ``warnings``). A
                segment that overlaps the previous one by more is refused.
            model (None | str | Unset): intent model id (default: default)
            method (None | RecognizeRequestMethodType0 | Unset): ranking method (default: the model's)
            level (None | RecognizeRequestLevelType0 | Unset): abstraction level to recognise at, one the demonstration
                carries (default: the most abstract it carries). Labels are read only at the symbolic level.
            explain (bool | Unset): also fit the demonstration's own MLIRL reward weights (reward_weights), to set beside
                the intents': most of a recognition's cost, so off unless asked for Default: False.
    """

    demonstration: Demonstration
    model: None | str | Unset = UNSET
    method: None | RecognizeRequestMethodType0 | Unset = UNSET
    level: None | RecognizeRequestLevelType0 | Unset = UNSET
    explain: bool | Unset = False

    def to_dict(self) -> dict[str, Any]:
        demonstration = self.demonstration.to_dict()

        model: None | str | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        else:
            model = self.model

        method: None | str | Unset
        if isinstance(self.method, Unset):
            method = UNSET
        elif isinstance(self.method, RecognizeRequestMethodType0):
            method = self.method.value
        else:
            method = self.method

        level: None | str | Unset
        if isinstance(self.level, Unset):
            level = UNSET
        elif isinstance(self.level, RecognizeRequestLevelType0):
            level = self.level.value
        else:
            level = self.level

        explain = self.explain

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "demonstration": demonstration,
            }
        )
        if model is not UNSET:
            field_dict["model"] = model
        if method is not UNSET:
            field_dict["method"] = method
        if level is not UNSET:
            field_dict["level"] = level
        if explain is not UNSET:
            field_dict["explain"] = explain

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demonstration import Demonstration  # noqa: PLC0415

        d = dict(src_dict)
        demonstration = Demonstration.from_dict(d.pop("demonstration"))

        def _parse_model(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        model = _parse_model(d.pop("model", UNSET))

        def _parse_method(data: object) -> None | RecognizeRequestMethodType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                method_type_0 = RecognizeRequestMethodType0(data)

                return method_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RecognizeRequestMethodType0 | Unset, data)

        method = _parse_method(d.pop("method", UNSET))

        def _parse_level(data: object) -> None | RecognizeRequestLevelType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                level_type_0 = RecognizeRequestLevelType0(data)

                return level_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RecognizeRequestLevelType0 | Unset, data)

        level = _parse_level(d.pop("level", UNSET))

        explain = d.pop("explain", UNSET)

        recognize_request = cls(
            demonstration=demonstration,
            model=model,
            method=method,
            level=level,
            explain=explain,
        )

        return recognize_request

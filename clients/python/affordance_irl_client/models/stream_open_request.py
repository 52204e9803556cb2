from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.stream_open_request_level import StreamOpenRequestLevel
from ..models.stream_open_request_method_type_0 import StreamOpenRequestMethodType0
from ..models.stream_open_request_units import StreamOpenRequestUnits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.demo_object import DemoObject


T = TypeVar("T", bound="StreamOpenRequest")


@_attrs_define
class StreamOpenRequest:
    """What a stream follows: the objects (as in a demonstration/v1) and the kind of frames
    its chunks carry; the model, method and level it is recognised with.

        Attributes:
            objects (list[DemoObject]): the objects of the demonstration, as in demonstration/v1
            level (StreamOpenRequestLevel | Unset): qualitative: chunks carry per-frame relations (`relations`); metric:
                skeleton and object positions (`frames`, in `units`) Default: StreamOpenRequestLevel.QUALITATIVE.
            units (StreamOpenRequestUnits | Unset): units of metric frames Default: StreamOpenRequestUnits.M.
            model (str | Unset): intent model id Default: 'default'.
            method (None | StreamOpenRequestMethodType0 | Unset): ranking method (default: the model's)
            id (None | str | Unset): a name for the demonstration, echoed as demonstration_id
    """

    objects: list[DemoObject]
    level: StreamOpenRequestLevel | Unset = StreamOpenRequestLevel.QUALITATIVE
    units: StreamOpenRequestUnits | Unset = StreamOpenRequestUnits.M
    model: str | Unset = "default"
    method: None | StreamOpenRequestMethodType0 | Unset = UNSET
    id: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        objects = []
        for objects_item_data in self.objects:
            objects_item = objects_item_data.to_dict()
            objects.append(objects_item)

        level: str | Unset = UNSET
        if not isinstance(self.level, Unset):
            level = self.level.value

        units: str | Unset = UNSET
        if not isinstance(self.units, Unset):
            units = self.units.value

        model = self.model

        method: None | str | Unset
        if isinstance(self.method, Unset):
            method = UNSET
        elif isinstance(self.method, StreamOpenRequestMethodType0):
            method = self.method.value
        else:
            method = self.method

        id: None | str | Unset
        if isinstance(self.id, Unset):
            id = UNSET
        else:
            id = self.id

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "objects": objects,
            }
        )
        if level is not UNSET:
            field_dict["level"] = level
        if units is not UNSET:
            field_dict["units"] = units
        if model is not UNSET:
            field_dict["model"] = model
        if method is not UNSET:
            field_dict["method"] = method
        if id is not UNSET:
            field_dict["id"] = id

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.demo_object import DemoObject  # noqa: PLC0415

        d = dict(src_dict)
        objects = []
        _objects = d.pop("objects")
        for objects_item_data in _objects:
            objects_item = DemoObject.from_dict(objects_item_data)

            objects.append(objects_item)

        _level = d.pop("level", UNSET)
        level: StreamOpenRequestLevel | Unset
        if isinstance(_level, Unset):
            level = UNSET
        else:
            level = StreamOpenRequestLevel(_level)

        _units = d.pop("units", UNSET)
        units: StreamOpenRequestUnits | Unset
        if isinstance(_units, Unset):
            units = UNSET
        else:
            units = StreamOpenRequestUnits(_units)

        model = d.pop("model", UNSET)

        def _parse_method(data: object) -> None | StreamOpenRequestMethodType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                method_type_0 = StreamOpenRequestMethodType0(data)

                return method_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StreamOpenRequestMethodType0 | Unset, data)

        method = _parse_method(d.pop("method", UNSET))

        def _parse_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        id = _parse_id(d.pop("id", UNSET))

        stream_open_request = cls(
            objects=objects,
            level=level,
            units=units,
            model=model,
            method=method,
            id=id,
        )

        return stream_open_request

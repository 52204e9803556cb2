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
    from ..models.stream_open_request_objects_type_1 import StreamOpenRequestObjectsType1


T = TypeVar("T", bound="StreamOpenRequest")


@_attrs_define
class StreamOpenRequest:
    """What a stream follows: the objects (as in a demonstration/v1) and what its chunks
    carry (its level); the model, method and level it is recognised with.

        Attributes:
            objects (list[DemoObject] | StreamOpenRequestObjectsType1): the objects of the demonstration: its list of {id,
                type}, as in demonstration/v1, or the map id -> type
            level (StreamOpenRequestLevel | Unset): symbolic: chunks carry labelled segments (`segments`, an action
                segmenter's); qualitative: per-frame relations (`relations`); metric: skeleton and object positions (`frames`,
                in `units`) Default: StreamOpenRequestLevel.QUALITATIVE.
            units (StreamOpenRequestUnits | Unset): units of metric frames Default: StreamOpenRequestUnits.M.
            model (str | Unset): intent model id Default: 'default'.
            method (None | StreamOpenRequestMethodType0 | Unset): ranking method (default: the model's)
            id (None | str | Unset): a name for the demonstration, echoed as demonstration_id
    """

    objects: list[DemoObject] | StreamOpenRequestObjectsType1
    level: StreamOpenRequestLevel | Unset = StreamOpenRequestLevel.QUALITATIVE
    units: StreamOpenRequestUnits | Unset = StreamOpenRequestUnits.M
    model: str | Unset = "default"
    method: None | StreamOpenRequestMethodType0 | Unset = UNSET
    id: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        objects: dict[str, Any] | list[dict[str, Any]]
        if isinstance(self.objects, list):
            objects = []
            for objects_type_0_item_data in self.objects:
                objects_type_0_item = objects_type_0_item_data.to_dict()
                objects.append(objects_type_0_item)

        else:
            objects = self.objects.to_dict()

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
        from ..models.stream_open_request_objects_type_1 import StreamOpenRequestObjectsType1  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_objects(data: object) -> list[DemoObject] | StreamOpenRequestObjectsType1:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                objects_type_0 = []
                _objects_type_0 = data
                for objects_type_0_item_data in _objects_type_0:
                    objects_type_0_item = DemoObject.from_dict(objects_type_0_item_data)

                    objects_type_0.append(objects_type_0_item)

                return objects_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            objects_type_1 = StreamOpenRequestObjectsType1.from_dict(data)

            return objects_type_1

        objects = _parse_objects(d.pop("objects"))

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

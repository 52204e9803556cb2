from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="StoredInfo")


@_attrs_define
class StoredInfo:
    """
    Attributes:
        file (str):
        sha256 (str):
        bytes_ (int):
        stored (str):
    """

    file: str
    sha256: str
    bytes_: int
    stored: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file

        sha256 = self.sha256

        bytes_ = self.bytes_

        stored = self.stored

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "file": file,
                "sha256": sha256,
                "bytes": bytes_,
                "stored": stored,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        file = d.pop("file")

        sha256 = d.pop("sha256")

        bytes_ = d.pop("bytes")

        stored = d.pop("stored")

        stored_info = cls(
            file=file,
            sha256=sha256,
            bytes_=bytes_,
            stored=stored,
        )

        stored_info.additional_properties = d
        return stored_info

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

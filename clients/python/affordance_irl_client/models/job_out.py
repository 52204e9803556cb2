from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.job_out_state import JobOutState
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.job_out_error_type_0 import JobOutErrorType0
    from ..models.job_out_result_type_0 import JobOutResultType0


T = TypeVar("T", bound="JobOut")


@_attrs_define
class JobOut:
    """
    Attributes:
        id (str):
        kind (Literal['train']):
        model (str):
        state (JobOutState):
        progress (list[str]):
        created (str):
        started (None | str | Unset):
        finished (None | str | Unset):
        error (JobOutErrorType0 | None | Unset): a problem document when failed
        result (JobOutResultType0 | None | Unset):
        replica (None | str | Unset): the replica that runs it, or ran it last (AFFIRL_REPLICA)
        attempts (int | Unset): times a replica started it: more than 1 when another replica took it over from one that
            stopped Default: 0.
    """

    id: str
    kind: Literal["train"]
    model: str
    state: JobOutState
    progress: list[str]
    created: str
    started: None | str | Unset = UNSET
    finished: None | str | Unset = UNSET
    error: JobOutErrorType0 | None | Unset = UNSET
    result: JobOutResultType0 | None | Unset = UNSET
    replica: None | str | Unset = UNSET
    attempts: int | Unset = 0
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.job_out_error_type_0 import JobOutErrorType0  # noqa: PLC0415
        from ..models.job_out_result_type_0 import JobOutResultType0  # noqa: PLC0415

        id = self.id

        kind = self.kind

        model = self.model

        state = self.state.value

        progress = self.progress

        created = self.created

        started: None | str | Unset
        if isinstance(self.started, Unset):
            started = UNSET
        else:
            started = self.started

        finished: None | str | Unset
        if isinstance(self.finished, Unset):
            finished = UNSET
        else:
            finished = self.finished

        error: dict[str, Any] | None | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        elif isinstance(self.error, JobOutErrorType0):
            error = self.error.to_dict()
        else:
            error = self.error

        result: dict[str, Any] | None | Unset
        if isinstance(self.result, Unset):
            result = UNSET
        elif isinstance(self.result, JobOutResultType0):
            result = self.result.to_dict()
        else:
            result = self.result

        replica: None | str | Unset
        if isinstance(self.replica, Unset):
            replica = UNSET
        else:
            replica = self.replica

        attempts = self.attempts

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "kind": kind,
                "model": model,
                "state": state,
                "progress": progress,
                "created": created,
            }
        )
        if started is not UNSET:
            field_dict["started"] = started
        if finished is not UNSET:
            field_dict["finished"] = finished
        if error is not UNSET:
            field_dict["error"] = error
        if result is not UNSET:
            field_dict["result"] = result
        if replica is not UNSET:
            field_dict["replica"] = replica
        if attempts is not UNSET:
            field_dict["attempts"] = attempts

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_out_error_type_0 import JobOutErrorType0  # noqa: PLC0415
        from ..models.job_out_result_type_0 import JobOutResultType0  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        kind = cast(Literal["train"], d.pop("kind"))
        if kind != "train":
            raise ValueError(f"kind must match const 'train', got '{kind}'")

        model = d.pop("model")

        state = JobOutState(d.pop("state"))

        progress = cast(list[str], d.pop("progress"))

        created = d.pop("created")

        def _parse_started(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        started = _parse_started(d.pop("started", UNSET))

        def _parse_finished(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        finished = _parse_finished(d.pop("finished", UNSET))

        def _parse_error(data: object) -> JobOutErrorType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_0 = JobOutErrorType0.from_dict(data)

                return error_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobOutErrorType0 | None | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        def _parse_result(data: object) -> JobOutResultType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                result_type_0 = JobOutResultType0.from_dict(data)

                return result_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobOutResultType0 | None | Unset, data)

        result = _parse_result(d.pop("result", UNSET))

        def _parse_replica(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        replica = _parse_replica(d.pop("replica", UNSET))

        attempts = d.pop("attempts", UNSET)

        job_out = cls(
            id=id,
            kind=kind,
            model=model,
            state=state,
            progress=progress,
            created=created,
            started=started,
            finished=finished,
            error=error,
            result=result,
            replica=replica,
            attempts=attempts,
        )

        job_out.additional_properties = d
        return job_out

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

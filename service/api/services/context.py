"""What the services share: the settings, the Advisor, SCAE over it, the request checks,
the default model's state and, once the backend has started, the model store, the job
manager and the open streams."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from service.api.jobs import JobManager
from service.api.problems import Unavailable
from service.api.services.checks import RequestChecks
from service.api.settings import Settings
from service.api.store import ModelStore
from service.api.streams import StreamJournal
from service.domain import Advisor
from service.models import IntentModel
from service.scae.engine import SCAE

DEFAULT_MODEL = "default"
ADVISOR_WAIT = 300.0  # seconds training waits for the Advisor to load before giving up


@dataclass
class DefaultState:
    state: str = "pending"  # pending | training | ready | failed | disabled
    detail: str = ""
    progress: list[str] = field(default_factory=list)


class ServiceContext:
    """The shared state of the services. Building it does no I/O: :meth:`open` opens the
    store and starts the job manager (until then :attr:`store` and :attr:`jobs` answer
    503)."""

    def __init__(self, settings: Settings, advisor: Advisor) -> None:
        self.settings = settings
        self.advisor = advisor
        self.scae = SCAE(advisor)
        self.checks = RequestChecks(settings, advisor)
        self.default = DefaultState("disabled" if not settings.default_levels else "pending")
        self._store: ModelStore | None = None
        self._jobs: JobManager | None = None
        self._streams: StreamJournal | None = None

    def open(self) -> None:
        settings = self.settings
        self._store = ModelStore(settings.models, self._load_model)
        self._jobs = JobManager(settings.models / "jobs")
        self._streams = StreamJournal(
            settings.models / "streams",
            max_streams=settings.max_streams,
            idle=settings.stream_idle,
            per_client=settings.max_streams_per_client,
        )

    def close(self) -> None:
        if self._jobs is not None:
            self._jobs.close()

    @property
    def opened(self) -> bool:
        return self._store is not None

    @property
    def store(self) -> ModelStore:
        if self._store is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._store

    @property
    def jobs(self) -> JobManager:
        if self._jobs is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._jobs

    @property
    def streams(self) -> StreamJournal:
        if self._streams is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._streams

    def _load_model(self, data: dict[str, Any]) -> IntentModel:
        return IntentModel.from_dict(data, self.advisor)

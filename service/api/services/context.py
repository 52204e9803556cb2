"""What the services share: the settings, the Advisor, SCAE over it, the request checks,
the default model's state and, once the backend has started, the model store, the job
manager and the open streams."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from service.advisor.in_process import InProcessAdvisor
from service.api.problems import InvalidInput, Unavailable, is_refusal
from service.api.services.checks import RequestChecks
from service.api.services.jobs import JobManager, Runner
from service.api.settings import Settings
from service.domain import Advisor
from service.models import IntentModel
from service.scae.engine import SCAE
from service.store import FileStore, Models, Store, StreamLimits, Streams
from service.worlds import World, load_world, unknown_name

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

    def __init__(
        self, settings: Settings, advisor: Advisor, others: Mapping[str, Advisor] | None = None
    ) -> None:
        """``advisor``: the first served world's (its object types, the Advice endpoints);
        ``others``: each other served world's by name (default: one in this process each)."""
        self.settings = settings
        self.advisor = advisor
        # the served worlds, the first the default model's and the Advisor's
        served = [load_world(spec) for spec in settings.worlds]
        self.worlds: dict[str, World] = {w.name: w for w in served}
        self.world: World = served[0]
        self.advisors: dict[str, Advisor] = {self.world.name: advisor}
        for world in served[1:]:
            self.advisors[world.name] = (others or {}).get(world.name) or InProcessAdvisor(
                world=world,
                time_limit_s=settings.inference_timeout,
                cache_size=settings.mln_cache,
            )
        self.scae = SCAE(advisor)
        self.checks = RequestChecks(settings, advisor, self.world)
        self.default = DefaultState("disabled" if not settings.default_levels else "pending")
        self._opened: Store | None = None
        self._store: Models | None = None
        self._jobs: JobManager | None = None
        self._streams: Streams | None = None

    @property
    def sample_models(self) -> dict[str, str]:
        """The ids of the models the service trains from bundled samples, and what from:
        ``default`` (the first world's) and each other served world's by its name."""
        first, *others = self.worlds.values()
        return {DEFAULT_MODEL: first.sample_description or "the bundled sample"} | {
            w.name: w.sample_description for w in others if w.sample is not None
        }

    def served_world(self, name: str | None, field: str = "world") -> World:
        """The served world ``name`` (None: the default one); 422 naming the served ones."""
        if name is None:
            return self.world
        if name not in self.worlds:
            raise InvalidInput(
                f"{field}: {unknown_name('world', name, self.worlds, 'this service')}",
                errors=[{"field": field, "reason": "not a served world", "input": name}],
            )
        return self.worlds[name]

    def open(self, runner: Runner | None = None) -> None:
        """Open the store the settings name and start the job manager; ``runner`` runs the
        jobs this replica claims from a store whose jobs any replica may run."""
        settings = self.settings
        limits = StreamLimits(
            settings.max_streams, settings.stream_idle, settings.max_streams_per_client
        )
        store: Store
        if settings.store:
            from service.store.postgres import PostgresStore  # psycopg only when asked for

            store = PostgresStore(
                settings.store,
                limits=limits,
                replica=settings.replica_name,
                lease=settings.job_lease,
                loader=self._load_model,
                refusal=is_refusal,
            )
        else:
            store = FileStore(
                settings.models, limits=limits, loader=self._load_model, refusal=is_refusal
            )
        self._opened, self._store, self._streams = store, store.models, store.streams
        self._jobs = JobManager(store.jobs, runner)

    def close(self) -> None:
        if self._jobs is not None:
            self._jobs.close()
        if self._opened is not None:
            self._opened.close()

    @property
    def opened(self) -> bool:
        return self._store is not None

    @property
    def opened_store(self) -> Store:
        """The store itself (its reachability, its named locks)."""
        if self._opened is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._opened

    @property
    def store(self) -> Models:
        if self._store is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._store

    @property
    def jobs(self) -> JobManager:
        if self._jobs is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._jobs

    @property
    def streams(self) -> Streams:
        if self._streams is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._streams

    def _load_model(self, data: dict[str, Any]) -> IntentModel:
        # a model of another world than the Advisor's reads labels only: with no Advisor,
        # SCAE asks no ontology of that world's types
        # read with its world's Advisor (None for a world no longer served: the model then
        # says so when it is asked to read)
        return IntentModel.from_dict(data, self.advisors.get(IntentModel.world_in(data)))

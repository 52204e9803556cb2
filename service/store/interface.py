"""What the service persists, behind one interface: :class:`Store` gives it its intent models
(:class:`Models`), its training jobs' records (:class:`JobRecords`) and its streams' journal
(:class:`Streams`), and the records they speak in (:class:`Entry`, :class:`Listed`,
:class:`Job`).

The HTTP layer asks for a :class:`Store` and uses nothing else of this package. Two
implementations: :class:`service.store.filestore.FileStore` (a folder on a local disk, shared
by the worker processes of one machine; the default) and
:class:`service.store.postgres.PostgresStore` (a PostgreSQL database shared by replicas on any
number of machines), whose job records are also :class:`LeasedJobs`. Errors are the domain's
(:class:`service.errors.StoreError` and its kinds), never HTTP problems: the HTTP layer maps
them to responses.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Protocol, runtime_checkable

if TYPE_CHECKING:
    from service.errors import StreamCorrupt
    from service.models import IntentModel

__all__ = [
    "ACTIVE",
    "Claimed",
    "Entry",
    "Job",
    "JOBS_KEPT",
    "JobRecords",
    "JobState",
    "LeasedJobs",
    "Listed",
    "Models",
    "Store",
    "StreamEntry",
    "StreamLimits",
    "Streams",
]


# --------------------------------------------------------------------------------------------
# the records


@dataclass(frozen=True)
class Entry:
    """A stored model's entry: its file, checksum, size and when it was stored."""

    id: str
    file: str
    sha256: str
    bytes: int
    stored: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "sha256": self.sha256,
            "bytes": self.bytes,
            "stored": self.stored,
        }


@dataclass(frozen=True)
class Listed:
    """A model as :meth:`Models.listing` reports it."""

    id: str
    entry: Entry
    model: IntentModel | None
    error: str | None


JobState = Literal["queued", "running", "succeeded", "failed"]
ACTIVE = ("queued", "running")
JOBS_KEPT = 200  # the most recent job records a store keeps (older ones may be removed)


def now() -> str:
    """The time of day for a job's record (UTC, ISO 8601, milliseconds)."""
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


@dataclass
class Job:
    """A training job's record."""

    id: str
    model: str
    state: JobState = "queued"
    progress: list[str] = field(default_factory=list)
    created: str = field(default_factory=now)
    started: str | None = None
    finished: str | None = None
    error: dict[str, Any] | None = None
    result: dict[str, Any] | None = None
    instance: str = ""  # the server instance that runs it (see JobRecords.instance)
    kind: str = "train"
    replica: str = ""  # the replica that runs (or ran) it, by name (JobRecords.replica)
    attempts: int = 0  # times a replica started it (more than 1: taken over from one that died)


@dataclass(frozen=True)
class Claimed:
    """A job a replica claimed (:meth:`LeasedJobs.claim`) and the request that makes it."""

    job: Job
    spec: dict[str, Any]


@dataclass(frozen=True)
class StreamLimits:
    """How many streams are open at once (``per_client`` of them for one client; None: as
    many as ``max_streams``), each expiring after ``idle`` seconds without a chunk."""

    max_streams: int
    idle: float
    per_client: int | None = None


# --------------------------------------------------------------------------------------------
# the protocols


class Models(Protocol):
    """The intent models, each under its id; safe to share between threads and between the
    worker processes of one store."""

    def get(self, model_id: str) -> IntentModel | None:
        """The served model ``model_id`` (None when absent or refused)."""
        ...

    def ids(self) -> list[str]:
        """The ids of the served models, sorted."""
        ...

    def error(self, model_id: str) -> str | None:
        """Why a listed model is refused, if it is."""
        ...

    def listing(self) -> list[Listed]:
        """Every stored model, served or refused, sorted by id."""
        ...

    def save(self, model: IntentModel) -> Entry:
        """Store ``model`` (replacing a model with the same id) and serve it."""
        ...

    def delete(self, model_id: str, check: Callable[[], None] | None = None) -> bool:
        """Remove ``model_id``; False when it was not stored. ``check`` runs first, under
        :meth:`exclusive`, and may raise to refuse the delete."""
        ...

    def exclusive(self) -> AbstractContextManager[None]:
        """The lock every write takes (threads and processes alike)."""
        ...


class JobRecords(Protocol):
    """The training jobs' records, readable by every worker process of one store; a job
    left queued or running by an instance that is no longer alive reads as failed."""

    instance: str  # this server instance's id, which its jobs' records carry
    replica: str  # this replica's name, which its jobs' records carry

    def save(self, job: Job) -> None:
        """Record ``job`` as it is now (a failed write is logged, not raised: the record
        is a convenience for the other workers)."""
        ...

    def load(self, job_id: str) -> Job | None:
        """The job as its record has it (None when there is none)."""
        ...

    def active(self, model_id: str) -> Job | None:
        """A queued or running job of another live instance that will store ``model_id``."""
        ...

    def states(self) -> dict[str, int]:
        """How many of the recorded jobs are in each state (for ``/metrics``)."""
        ...


@runtime_checkable
class LeasedJobs(JobRecords, Protocol):
    """Job records any replica may run: a job is queued with the request that makes it
    (``spec``, JSON), claimed by one replica at a time for :attr:`lease` seconds, which it
    renews while it works; a job whose lease lapsed is claimed again by another."""

    lease: float

    def submit(self, job: Job, spec: dict[str, Any]) -> None:
        """Queue ``job``, which ``spec`` makes."""
        ...

    def claim(self) -> Claimed | None:
        """The oldest job no replica holds, now this one's (None when there is none)."""
        ...

    def renew(self, job: Job) -> bool:
        """Extend this replica's lease of ``job``; False when it is no longer this one's."""
        ...


class StreamEntry(Protocol):
    """One worker's view of a stream, valid while :meth:`Streams.stream` holds it."""

    id: str
    meta: dict[str, Any]  # what it follows, as it was opened
    state: Any  # this worker's follower of the stream, built by the caller

    def unseen(self) -> list[bytes]:
        """The chunks recorded since this worker last looked, in order."""
        ...

    def appending(self, chunk: bytes) -> AbstractContextManager[None]:
        """Record ``chunk`` after the others before the block runs; a failed write (a
        :class:`service.errors.WriteFailed`), or a block that raises, leaves it unrecorded."""
        ...

    def corrupt(self, reason: str) -> StreamCorrupt:
        """The error that says the stream's journal cannot be trusted, for ``reason``."""
        ...


class Streams(Protocol):
    """The streams' journal: the open streams, every chunk each took, shared by the
    worker processes."""

    def open(self, meta: dict[str, Any], client: str = "") -> str:
        """A new stream following ``meta`` for ``client``; its id."""
        ...

    def stream(self, stream_id: str, *, read: bool = True) -> AbstractContextManager[StreamEntry]:
        """The stream, locked against every other request to it, with the chunks this
        worker has not seen yet (unless not ``read``)."""
        ...

    def close(self, stream_id: str) -> None:
        """Remove the stream."""
        ...

    @property
    def followed(self) -> frozenset[str]:
        """The streams this worker keeps a follower of."""
        ...

    def count(self) -> int:
        """How many streams are open (for ``/metrics``)."""
        ...


class Store(Protocol):
    """What the service persists: its models, its jobs' records and its streams' journal."""

    @property
    def models(self) -> Models: ...

    @property
    def jobs(self) -> JobRecords: ...

    @property
    def streams(self) -> Streams: ...

    def reachable(self) -> dict[str, Any]:
        """Whether the store can be read and written now: ``kind``, ``reachable`` and, when
        it is not, ``detail`` (for ``/ready``)."""
        ...

    def lock(self, name: str) -> AbstractContextManager[None]:
        """A lock named ``name`` that every process sharing the store takes in turn (one
        trains the default model while the others wait)."""
        ...

    def close(self) -> None:
        """Release what the store holds open."""
        ...

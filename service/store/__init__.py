"""What the service persists: its intent models, its training jobs' records and its
streams' journal, behind one interface (:class:`Store`, in :mod:`service.store.interface`);
:class:`FileStore` keeps them in a folder (the default), :class:`PostgresStore` (in
:mod:`service.store.postgres`, which imports psycopg) in a PostgreSQL database shared by
replicas.

Below the HTTP layer: nothing here imports ``service.api`` or a web framework, and errors
are the domain's (:class:`service.errors.StoreError`), which ``service.api.problems`` maps to
responses."""

from service.store.filestore import FileStore
from service.store.interface import (
    ACTIVE,
    JOBS_KEPT,
    Claimed,
    Entry,
    Job,
    JobRecords,
    JobState,
    LeasedJobs,
    Listed,
    Models,
    Store,
    StreamEntry,
    StreamLimits,
    Streams,
)
from service.store.jobs import Instances, JobFolder
from service.store.models import ModelStore
from service.store.streams import StreamJournal

__all__ = [
    "ACTIVE",
    "JOBS_KEPT",
    "Claimed",
    "Entry",
    "FileStore",
    "Instances",
    "Job",
    "JobFolder",
    "JobRecords",
    "JobState",
    "LeasedJobs",
    "Listed",
    "ModelStore",
    "Models",
    "Store",
    "StreamEntry",
    "StreamJournal",
    "StreamLimits",
    "Streams",
]

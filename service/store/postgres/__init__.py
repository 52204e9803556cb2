"""The store in a PostgreSQL database (:class:`PostgresStore`), shared by replicas of the
service on any number of hosts: ``affirl serve --store postgresql://...``.

- **Schema.** Created and migrated by the service at start (:func:`migrate`): the numbered
  steps of :data:`MIGRATIONS`, each applied once and recorded in ``affirl_migrations``,
  under an advisory lock, so replicas starting at once apply them once; a database migrated
  by a newer service is refused rather than misread.
- **Models.** ``affirl_models`` is the manifest (a model's current version, checksum, size);
  ``affirl_model_versions`` holds each version's document. A replacement adds a version and
  moves the manifest to it in one transaction; every read looks at the manifest, so every
  replica serves what the last writer stored. Writes take an advisory lock
  (:meth:`PgModels.exclusive`) that every replica shares, as the file store's ``flock``.
- **Jobs.** A row each, with the request that makes it (``spec``): replicas claim queued
  jobs with ``SELECT ... FOR UPDATE SKIP LOCKED`` and hold a lease they renew while
  working; a job whose lease lapsed (its replica died) is claimed again by another, up to
  :data:`MAX_ATTEMPTS` times (:class:`PgJobs`).
- **Streams.** ``affirl_streams`` (what a stream follows) and ``affirl_stream_chunks``, a
  row per chunk keyed by (stream, sequence): a request locks its stream's row
  (``FOR UPDATE``) for as long as it works on it, reads the chunks this replica has not seen,
  and appends at the next sequence number in the same transaction, committed before it is
  answered; the key refuses a second chunk at one place, so none is taken twice or lost.

Every error of the database or the driver becomes :class:`service.errors.StoreUnavailable`;
psycopg's quirks stay in this module.
"""

from __future__ import annotations

import logging
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import psycopg

from service.errors import StoreUnavailable
from service.models import IntentModel
from service.store.interface import StreamLimits
from service.store.postgres.database import (
    CONNECT_TIMEOUT,
    READY_WAIT,
    WAIT,
    Database,
    _reaching,
    migrate,
)
from service.store.postgres.jobs import PgJobs
from service.store.postgres.models import PgModels
from service.store.postgres.streams import PgStreamEntry, PgStreams

__all__ = ["PgJobs", "PgModels", "PgStreamEntry", "PgStreams", "PostgresStore", "migrate"]

log = logging.getLogger("affirl.store")


class PostgresStore:
    """A :class:`service.store.Store` in the PostgreSQL database at ``url``, migrated at
    construction; ``replica`` names this replica in its jobs' records, whose leases last
    ``lease`` seconds. ``limits``, ``loader`` and ``refusal`` as
    :class:`service.store.FileStore`'s."""

    kind = "postgresql"

    def __init__(
        self,
        url: str,
        *,
        limits: StreamLimits,
        replica: str,
        lease: float = 15.0,
        loader: Callable[[dict], IntentModel] = IntentModel.from_dict,
        refusal: Callable[[BaseException], bool] = lambda exc: False,
    ) -> None:
        self._db = Database(url)
        with _reaching("opening the store"):
            # one connection first: a database that is not there fails at once, in libpq's words
            with psycopg.connect(url, autocommit=True, connect_timeout=CONNECT_TIMEOUT) as conn:
                applied = migrate(conn)
            self._db.pool.open(wait=True, timeout=WAIT + CONNECT_TIMEOUT)
        if applied:
            log.info("store: applied schema migrations %s", applied)
        self._models = PgModels(self._db, loader)
        self._jobs = PgJobs(self._db, replica, f"{replica}/{uuid.uuid4().hex[:8]}", lease)
        self._streams = PgStreams(self._db, limits, refusal)

    @property
    def models(self) -> PgModels:
        return self._models

    @property
    def jobs(self) -> PgJobs:
        return self._jobs

    @property
    def streams(self) -> PgStreams:
        return self._streams

    def reachable(self) -> dict[str, Any]:
        """Whether the database answers now (and how fast)."""
        began = time.perf_counter()
        try:
            with _reaching("the readiness check"), self._db.pool.connection(READY_WAIT) as conn:
                conn.execute("SELECT 1")
        except StoreUnavailable as exc:
            return {"kind": self.kind, "reachable": False, "detail": exc.reason}
        return {
            "kind": self.kind,
            "reachable": True,
            "ms": round((time.perf_counter() - began) * 1000, 2),
        }

    @contextmanager
    def lock(self, name: str) -> Iterator[None]:
        """A session advisory lock on a connection of its own, for as long as the block runs
        (the block may take minutes; its other calls use other connections)."""
        with _reaching(f"the lock {name}"), self._db.pool.connection() as conn:
            conn.execute("SELECT pg_advisory_lock(hashtextextended(%s, 0))", (name,))
            try:
                yield
            finally:
                conn.execute("SELECT pg_advisory_unlock(hashtextextended(%s, 0))", (name,))

    def close(self) -> None:
        self._db.pool.close()

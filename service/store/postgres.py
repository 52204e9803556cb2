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

import hashlib
import json
import logging
import secrets
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import psycopg
import psycopg_pool
from psycopg.types.json import Jsonb

from service.errors import (
    StoreError,
    StoreUnavailable,
    StreamCorrupt,
    StreamExpired,
    TooManyStreams,
    UnknownStream,
)
from service.models import IntentModel
from service.store.interface import (
    ACTIVE,
    JOBS_KEPT,
    Claimed,
    Entry,
    Job,
    Listed,
    StreamLimits,
    now,
)

log = logging.getLogger("affirl.store")

POOL_SIZE = 10  # connections a process keeps at most (a stream's request holds one)
WAIT = 5.0  # seconds a request waits for a connection before it is answered 503
CONNECT_TIMEOUT = 3  # seconds to open a connection
READY_WAIT = 2.0  # seconds /ready waits for a connection before it says the store is away
MAX_ATTEMPTS = 3  # claims of one job (its replica died each time) before it is failed
# advisory lock keys (pg_advisory_*): the schema's migrations, model writes, stream opening
_MIGRATING, _MODELS, _OPENING = 0x61666972_6C000001, 0x61666972_6C000002, 0x61666972_6C000003

MIGRATIONS: tuple[tuple[int, str, str], ...] = (
    (
        1,
        "models, jobs and streams",
        """
        CREATE TABLE affirl_model_versions (
            model text NOT NULL,
            version integer NOT NULL,
            document bytea NOT NULL,
            PRIMARY KEY (model, version)
        );
        CREATE TABLE affirl_models (
            id text PRIMARY KEY,
            version integer NOT NULL,
            sha256 text NOT NULL,
            bytes integer NOT NULL,
            stored text NOT NULL,
            FOREIGN KEY (id, version) REFERENCES affirl_model_versions (model, version)
        );
        CREATE TABLE affirl_jobs (
            id text PRIMARY KEY,
            model text NOT NULL,
            state text NOT NULL,
            record jsonb NOT NULL,
            spec jsonb,
            instance text NOT NULL,
            replica text NOT NULL,
            attempts integer NOT NULL DEFAULT 0,
            lease_until timestamptz,
            created timestamptz NOT NULL DEFAULT now()
        );
        CREATE INDEX affirl_jobs_waiting ON affirl_jobs (created)
            WHERE state IN ('queued', 'running');
        CREATE TABLE affirl_streams (
            id text PRIMARY KEY,
            meta jsonb NOT NULL,
            client text NOT NULL,
            chunks integer NOT NULL DEFAULT 0,
            last_chunk timestamptz NOT NULL DEFAULT now(),
            corrupt text
        );
        CREATE TABLE affirl_stream_chunks (
            stream text NOT NULL REFERENCES affirl_streams (id) ON DELETE CASCADE,
            sequence integer NOT NULL CHECK (sequence > 0),
            chunk bytea NOT NULL,
            PRIMARY KEY (stream, sequence)
        );
        """,
    ),
)

_DRIVER_ERRORS = (psycopg.OperationalError, psycopg.InterfaceError, psycopg_pool.PoolTimeout)


@contextmanager
def _reaching(what: str) -> Iterator[None]:
    """The driver's errors of losing the database as :class:`StoreUnavailable`."""
    try:
        yield
    except _DRIVER_ERRORS as exc:
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        log.warning("store unreachable for %s: %s", what, reason)
        raise StoreUnavailable(what, reason) from None


def migrate(conn: psycopg.Connection[Any]) -> list[int]:
    """Apply the migrations the database lacks (under an advisory lock: replicas starting at
    once apply each once); the versions applied now."""
    with conn.transaction():
        conn.execute("SELECT pg_advisory_xact_lock(%s)", (_MIGRATING,))
        conn.execute(
            "CREATE TABLE IF NOT EXISTS affirl_migrations (version integer PRIMARY KEY, "
            "name text NOT NULL, applied timestamptz NOT NULL DEFAULT now())"
        )
        done = {row[0] for row in conn.execute("SELECT version FROM affirl_migrations")}
        known = max(v for v, _, _ in MIGRATIONS)
        if done and max(done) > known:
            raise StoreError(
                f"the database's schema is at version {max(done)}, newer than this service "
                f"knows ({known}): upgrade the service, or give it another database"
            )
        applied = []
        for version, name, sql in MIGRATIONS:
            if version not in done:
                conn.execute(sql.encode())
                conn.execute(
                    "INSERT INTO affirl_migrations (version, name) VALUES (%s, %s)",
                    (version, name),
                )
                applied.append(version)
    return applied


class _Database:
    """The connection pool, and the one connection a thread holds while in a transaction of
    the store's (so what it calls inside runs in that transaction)."""

    def __init__(self, url: str) -> None:
        self.pool: psycopg_pool.ConnectionPool[psycopg.Connection[Any]] = (
            psycopg_pool.ConnectionPool(
                url,
                min_size=1,
                max_size=POOL_SIZE,
                timeout=WAIT,
                open=False,
                kwargs={"autocommit": True, "connect_timeout": CONNECT_TIMEOUT},
                check=psycopg_pool.ConnectionPool.check_connection,
                name="affirl-store",
            )
        )
        self._held = threading.local()

    @contextmanager
    def connection(self, what: str) -> Iterator[psycopg.Connection[Any]]:
        held = getattr(self._held, "conn", None)
        if held is not None:
            yield held
            return
        with _reaching(what), self.pool.connection() as conn:
            yield conn

    @contextmanager
    def transaction(self, what: str, lock: int | None = None) -> Iterator[psycopg.Connection[Any]]:
        """A transaction (holding the advisory lock ``lock`` till it ends), which what runs
        inside on this thread shares; nested, the outer one."""
        held = getattr(self._held, "conn", None)
        if held is not None:
            if lock is not None:
                held.execute("SELECT pg_advisory_xact_lock(%s)", (lock,))
            yield held
            return
        with _reaching(what), self.pool.connection() as conn, conn.transaction():
            if lock is not None:
                conn.execute("SELECT pg_advisory_xact_lock(%s)", (lock,))
            self._held.conn = conn
            try:
                yield conn
            finally:
                self._held.conn = None


class PgModels:
    """The intent models in the database (a :class:`service.store.Models`); ``loader`` turns
    a stored document into the model served, as :class:`service.store.ModelStore`'s."""

    def __init__(self, db: _Database, loader: Callable[[dict], IntentModel]) -> None:
        self._db = db
        self._loader = loader
        self._lock = threading.Lock()
        self._loaded: dict[tuple[str, str], IntentModel] = {}  # by (id, sha256): never stale
        self._errors: dict[tuple[str, str], str] = {}

    def _current(self) -> list[Listed]:
        """The manifest as it is now, each model loaded (once per version)."""
        with self._db.connection("the model store") as conn:
            rows = conn.execute(
                "SELECT id, version, sha256, bytes, stored FROM affirl_models ORDER BY id"
            ).fetchall()
            listed = []
            for mid, version, sha256, size, stored in rows:
                entry = Entry(mid, f"{mid}.v{version}", sha256, size, stored)
                key = (mid, sha256)
                with self._lock:
                    known = key in self._loaded or key in self._errors
                if not known:
                    self._load(conn, entry, version)
                with self._lock:
                    listed.append(Listed(mid, entry, self._loaded.get(key), self._errors.get(key)))
        with self._lock:  # forget what is no longer listed
            keep = {(x.id, x.entry.sha256) for x in listed}
            self._loaded = {k: v for k, v in self._loaded.items() if k in keep}
            self._errors = {k: v for k, v in self._errors.items() if k in keep}
        return listed

    def _load(self, conn: psycopg.Connection[Any], entry: Entry, version: int) -> None:
        row = conn.execute(
            "SELECT document FROM affirl_model_versions WHERE model = %s AND version = %s",
            (entry.id, version),
        ).fetchone()
        key = (entry.id, entry.sha256)
        try:
            payload = bytes(row[0]) if row else b""
            if hashlib.sha256(payload).hexdigest() != entry.sha256:
                raise ValueError(f"its version {version} does not match the manifest's checksum")
            model = self._loader(json.loads(payload))
            if model.id != entry.id:
                raise ValueError(f"its version {version} holds model {model.id!r}")
        except (ValueError, KeyError, TypeError) as exc:
            log.error("refusing stored model %s: %s", entry.id, exc)
            with self._lock:
                self._errors[key] = str(exc)
            return
        with self._lock:
            self._loaded[key] = model

    def get(self, model_id: str) -> IntentModel | None:
        return next((x.model for x in self._current() if x.id == model_id), None)

    def ids(self) -> list[str]:
        return [x.id for x in self._current() if x.model is not None]

    def error(self, model_id: str) -> str | None:
        return next((x.error for x in self._current() if x.id == model_id), None)

    def listing(self) -> list[Listed]:
        return self._current()

    def save(self, model: IntentModel) -> Entry:
        payload = json.dumps(model.to_dict(), indent=1, sort_keys=True, allow_nan=False).encode()
        digest = hashlib.sha256(payload).hexdigest()
        stored = now()
        with self._db.transaction(f"storing model {model.id}", _MODELS) as conn:
            row = conn.execute(
                "SELECT coalesce(max(version), 0) + 1 FROM affirl_model_versions WHERE model = %s",
                (model.id,),
            ).fetchone()
            version = int(row[0]) if row else 1
            conn.execute(
                "INSERT INTO affirl_model_versions (model, version, document) VALUES (%s, %s, %s)",
                (model.id, version, payload),
            )
            conn.execute(
                "INSERT INTO affirl_models (id, version, sha256, bytes, stored) "
                "VALUES (%s, %s, %s, %s, %s) ON CONFLICT (id) DO UPDATE SET "
                "version = excluded.version, sha256 = excluded.sha256, "
                "bytes = excluded.bytes, stored = excluded.stored",
                (model.id, version, digest, len(payload), stored),
            )
            conn.execute(  # the versions before it are no longer served
                "DELETE FROM affirl_model_versions WHERE model = %s AND version < %s",
                (model.id, version),
            )
        with self._lock:
            self._loaded[(model.id, digest)] = model
        log.info("stored model %s (version %d, %d bytes)", model.id, version, len(payload))
        return Entry(model.id, f"{model.id}.v{version}", digest, len(payload), stored)

    def delete(self, model_id: str, check: Callable[[], None] | None = None) -> bool:
        with self._db.transaction(f"deleting model {model_id}", _MODELS) as conn:
            if check is not None:
                check()
            gone = conn.execute("DELETE FROM affirl_models WHERE id = %s", (model_id,)).rowcount
            conn.execute("DELETE FROM affirl_model_versions WHERE model = %s", (model_id,))
        if gone:
            log.info("deleted model %s", model_id)
        return bool(gone)

    @contextmanager
    def exclusive(self) -> Iterator[None]:
        """The advisory lock every write takes, in every replica: what runs under it (on this
        thread, in its transaction) sees no model stored or deleted meanwhile."""
        with self._db.transaction("the model store's lock", _MODELS):
            yield


class PgJobs:
    """The training jobs in the database (a :class:`service.store.LeasedJobs`): any replica
    may claim a queued job, or one whose lease lapsed, and runs it from its ``spec``."""

    def __init__(self, db: _Database, replica: str, instance: str, lease: float) -> None:
        self._db = db
        self.replica = replica
        self.instance = instance
        self.lease = lease

    @staticmethod
    def _record(job: Job) -> Jsonb:
        return Jsonb({k: getattr(job, k) for k in Job.__dataclass_fields__})

    def submit(self, job: Job, spec: dict[str, Any]) -> None:
        """Queue ``job``, which ``spec`` makes (any replica may claim it)."""
        with self._db.connection(f"queueing job {job.id}") as conn:
            conn.execute(
                "INSERT INTO affirl_jobs (id, model, state, record, spec, instance, replica) "
                "VALUES (%s, %s, %s, %s, %s, %s, %s)",
                (job.id, job.model, job.state, self._record(job), Jsonb(spec), "", ""),
            )
            conn.execute(  # keep the most recent records
                "DELETE FROM affirl_jobs WHERE state NOT IN ('queued', 'running') AND id IN "
                "(SELECT id FROM affirl_jobs ORDER BY created DESC OFFSET %s)",
                (JOBS_KEPT,),
            )

    def claim(self) -> Claimed | None:
        """The oldest job no replica holds (queued, or its lease lapsed), now this one's for
        :attr:`lease` seconds; None when there is none."""
        with self._db.connection("claiming a job") as conn:
            row = conn.execute(
                "UPDATE affirl_jobs SET state = 'running', instance = %(me)s, "
                "replica = %(replica)s, attempts = attempts + 1, "
                "lease_until = now() + make_interval(secs => %(lease)s) "
                "WHERE id = (SELECT id FROM affirl_jobs WHERE state = 'queued' OR "
                "(state = 'running' AND lease_until < now() AND attempts < %(max)s) "
                "ORDER BY created FOR UPDATE SKIP LOCKED LIMIT 1) "
                "RETURNING record, spec, attempts",
                {
                    "me": self.instance,
                    "replica": self.replica,
                    "lease": self.lease,
                    "max": MAX_ATTEMPTS,
                },
            ).fetchone()
        if row is None:
            return None
        record, spec, attempts = row
        job = self._job(record, "running", self.instance, self.replica, attempts, lapsed=False)
        return Claimed(job, spec or {})

    def renew(self, job: Job) -> bool:
        """Extend this replica's lease of ``job``; False when it is no longer this one's."""
        with self._db.connection(f"renewing job {job.id}") as conn:
            return (
                conn.execute(
                    "UPDATE affirl_jobs SET lease_until = now() + make_interval(secs => %s) "
                    "WHERE id = %s AND instance = %s AND state = 'running'",
                    (self.lease, job.id, self.instance),
                ).rowcount
                == 1
            )

    def save(self, job: Job) -> None:
        """Record ``job`` as it is now, if this replica still holds it (one that took it over
        writes it from then on)."""
        try:
            with self._db.connection(f"recording job {job.id}") as conn:
                written = conn.execute(
                    "UPDATE affirl_jobs SET state = %s, record = %s WHERE id = %s "
                    "AND instance = %s",
                    (job.state, self._record(job), job.id, job.instance),
                ).rowcount
            if not written:
                log.warning("job %s: no longer this replica's; its record was not written", job.id)
        except StoreUnavailable as exc:  # the record is a convenience for the other replicas
            log.warning("cannot write job record %s: %s", job.id, exc)

    def load(self, job_id: str) -> Job | None:
        with self._db.connection(f"job {job_id}") as conn:
            row = conn.execute(
                "SELECT record, state, instance, replica, attempts, "
                "coalesce(lease_until < now(), false) FROM affirl_jobs WHERE id = %s",
                (job_id,),
            ).fetchone()
        return self._job(*row) if row else None

    def active(self, model_id: str) -> Job | None:
        """A queued or running job that will store ``model_id`` (of any replica)."""
        with self._db.connection("the jobs") as conn:
            rows = conn.execute(
                "SELECT record, state, instance, replica, attempts, "
                "coalesce(lease_until < now(), false) FROM affirl_jobs "
                "WHERE model = %s AND state IN ('queued', 'running')",
                (model_id,),
            ).fetchall()
        jobs = [self._job(*row) for row in rows]
        return next((j for j in jobs if j.state in ACTIVE), None)

    def states(self) -> dict[str, int]:
        with self._db.connection("counting the jobs") as conn:
            rows = conn.execute("SELECT state, count(*) FROM affirl_jobs GROUP BY state")
            return {state: int(n) for state, n in rows}

    @staticmethod
    def _job(
        record: dict[str, Any],
        state: str,
        instance: str,
        replica: str,
        attempts: int,
        lapsed: bool,
    ) -> Job:
        fields = {k: v for k, v in record.items() if k in Job.__dataclass_fields__}
        job = Job(**{**fields, "instance": instance, "replica": replica, "attempts": attempts})
        job.state = state  # type: ignore[assignment]  # one of JobState, as written
        if lapsed and state == "running" and attempts >= MAX_ATTEMPTS:
            job.state, job.finished = "failed", job.finished or now()
            job.error = {
                "type": "about:blank",
                "title": "Job interrupted",
                "status": 500,
                "detail": f"the replicas running this job stopped before it finished, "
                f"{attempts} times; nothing was stored",
            }
        return job


@dataclass
class PgStreamEntry:
    """One replica's view of a stream, valid while its row is locked (a
    :class:`service.store.StreamEntry`)."""

    id: str
    meta: dict[str, Any]
    state: Any = None
    seen: int = 0  # chunks this replica's state has taken
    _conn: psycopg.Connection[Any] | None = None
    _unseen: list[bytes] = field(default_factory=list)

    def unseen(self) -> list[bytes]:
        chunks, self._unseen = self._unseen, []
        return chunks

    @contextmanager
    def appending(self, chunk: bytes) -> Iterator[None]:
        """Record ``chunk`` at the next sequence number, in the request's transaction (which
        commits before the request is answered, or rolls it back)."""
        assert self._conn is not None, "appending outside Streams.stream()"
        try:
            with _reaching(f"the chunk of stream {self.id}"), self._conn.transaction():
                self._conn.execute(
                    "INSERT INTO affirl_stream_chunks (stream, sequence, chunk) "
                    "VALUES (%s, %s, %s)",
                    (self.id, self.seen + 1, chunk),
                )
                self._conn.execute(
                    "UPDATE affirl_streams SET chunks = %s, last_chunk = now() WHERE id = %s",
                    (self.seen + 1, self.id),
                )
                yield
        except psycopg.errors.UniqueViolation:
            raise self.corrupt("took another chunk at this place meanwhile") from None
        self.seen += 1

    def corrupt(self, reason: str) -> StreamCorrupt:
        return StreamCorrupt(self.id, reason, "affirl_stream_chunks")


class PgStreams:
    """The streams in the database (a :class:`service.store.Streams`); ``limits`` and
    ``refusal`` as :class:`service.store.StreamJournal`'s."""

    def __init__(
        self, db: _Database, limits: StreamLimits, refusal: Callable[[BaseException], bool]
    ) -> None:
        self._db = db
        self.limits = limits
        self.refusal = refusal
        self._entries: dict[str, PgStreamEntry] = {}
        self._lock = threading.Lock()

    def open(self, meta: dict[str, Any], client: str = "") -> str:
        limits = self.limits
        per_client = limits.per_client or limits.max_streams
        refused: TooManyStreams | None = None
        stream_id = secrets.token_hex(8)
        with self._db.transaction("opening a stream", _OPENING) as conn:
            self._expire(conn)
            row = conn.execute(
                "SELECT count(*), count(*) FILTER (WHERE client = %s) FROM affirl_streams",
                (client,),
            ).fetchone()
            total, mine = row if row else (0, 0)
            if total >= limits.max_streams:
                refused = TooManyStreams(total, limits.max_streams, limits.idle)
            elif per_client < limits.max_streams and mine >= per_client:
                refused = TooManyStreams(mine, per_client, limits.idle, per_client=True)
            else:
                conn.execute(
                    "INSERT INTO affirl_streams (id, meta, client) VALUES (%s, %s, %s)",
                    (stream_id, Jsonb(meta), client),
                )
            open_ids = {r[0] for r in conn.execute("SELECT id FROM affirl_streams")}
        with self._lock:  # forget followers of streams closed or expired elsewhere
            self._entries = {k: v for k, v in self._entries.items() if k in open_ids}
        if refused is not None:
            raise refused
        return stream_id

    def _expire(self, conn: psycopg.Connection[Any]) -> None:
        """Remove the streams idle too long (not one a request has in hand: its row is
        locked)."""
        conn.execute(
            "DELETE FROM affirl_streams WHERE id IN (SELECT id FROM affirl_streams "
            "WHERE last_chunk < now() - make_interval(secs => %s) FOR UPDATE SKIP LOCKED)",
            (self.limits.idle,),
        )

    @contextmanager
    def stream(self, stream_id: str, *, read: bool = True) -> Iterator[PgStreamEntry]:
        """The stream with its row locked (``FOR UPDATE``) in a transaction that commits as
        the block ends, and the chunks this replica has not seen yet (unless not ``read``)."""
        what = f"stream {stream_id}"
        try:
            with _reaching(what), self._db.connection(what) as conn, conn.transaction():
                row = conn.execute(
                    "SELECT meta, chunks, corrupt, "
                    "last_chunk < now() - make_interval(secs => %s) "
                    "FROM affirl_streams WHERE id = %s FOR UPDATE",
                    (self.limits.idle, stream_id),
                ).fetchone()
                if row is None:
                    raise UnknownStream(stream_id, self.limits.idle)
                meta, chunks, corrupt, expired = row
                if expired:
                    conn.execute("DELETE FROM affirl_streams WHERE id = %s", (stream_id,))
                else:
                    entry = self._entry(stream_id, meta)
                    try:
                        if read:
                            if corrupt is not None:
                                raise entry.corrupt(corrupt)
                            self._read_unseen(conn, entry, chunks)
                        entry._conn = conn
                        yield entry
                    except BaseException as exc:
                        if not self.refusal(exc):
                            # it may have taken part of what it was given: rebuilt next time
                            self._forget(stream_id)
                        raise
                    finally:
                        entry._conn = None
        except StreamCorrupt as exc:
            self._forget(stream_id)
            self._mark_corrupt(exc)
            raise
        except (UnknownStream, StoreUnavailable):  # a commit that failed included
            self._forget(stream_id)
            raise
        if expired:
            self._forget(stream_id)
            raise StreamExpired(stream_id, self.limits.idle)

    def _mark_corrupt(self, exc: StreamCorrupt) -> None:
        """Every replica refuses the stream from now on, until it is closed."""
        with self._db.connection(f"stream {exc.stream_id}") as conn:
            marked = conn.execute(
                "UPDATE affirl_streams SET corrupt = %s WHERE id = %s AND corrupt IS NULL",
                (exc.reason, exc.stream_id),
            ).rowcount
        if marked:
            log.error("stream %s: %s", exc.stream_id, exc)

    def _read_unseen(
        self, conn: psycopg.Connection[Any], entry: PgStreamEntry, chunks: int
    ) -> None:
        rows = conn.execute(
            "SELECT sequence, chunk FROM affirl_stream_chunks WHERE stream = %s "
            "AND sequence > %s ORDER BY sequence",
            (entry.id, entry.seen),
        ).fetchall()
        sequences = [r[0] for r in rows]
        if sequences != list(range(entry.seen + 1, chunks + 1)):
            raise entry.corrupt(
                f"has chunks {sequences} after the {entry.seen} seen, not "
                f"{entry.seen + 1}..{chunks}"
            )
        entry._unseen = [bytes(r[1]) for r in rows]
        entry.seen = chunks

    def _entry(self, stream_id: str, meta: dict[str, Any]) -> PgStreamEntry:
        with self._lock:
            entry = self._entries.get(stream_id)
            if entry is None:
                entry = self._entries[stream_id] = PgStreamEntry(stream_id, meta)
            return entry

    def _forget(self, stream_id: str) -> None:
        with self._lock:
            self._entries.pop(stream_id, None)

    def close(self, stream_id: str) -> None:
        with self._db.connection(f"closing stream {stream_id}") as conn:
            gone = conn.execute("DELETE FROM affirl_streams WHERE id = %s", (stream_id,)).rowcount
        self._forget(stream_id)
        if not gone:
            raise UnknownStream(stream_id, self.limits.idle)

    @property
    def followed(self) -> frozenset[str]:
        with self._lock:
            return frozenset(self._entries)

    def count(self) -> int:
        """The streams that took a chunk (or were opened) within the idle time."""
        with self._db.connection("counting the streams") as conn:
            row = conn.execute(
                "SELECT count(*) FROM affirl_streams "
                "WHERE last_chunk >= now() - make_interval(secs => %s)",
                (self.limits.idle,),
            ).fetchone()
        return int(row[0]) if row else 0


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
        self._db = _Database(url)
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

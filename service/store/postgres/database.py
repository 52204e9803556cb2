"""The PostgreSQL store's database: the schema's migrations and a pool of connections that turns
every error of the database or the driver into :class:`service.errors.StoreUnavailable`."""

from __future__ import annotations

import logging
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import psycopg
import psycopg_pool

from service.errors import (
    StoreError,
    StoreUnavailable,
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


class Database:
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

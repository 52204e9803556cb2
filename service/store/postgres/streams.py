"""The streams in PostgreSQL: what each follows, and a row per chunk at its sequence number."""

from __future__ import annotations

import logging
import secrets
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import psycopg
from psycopg.types.json import Jsonb

from service.errors import (
    StoreUnavailable,
    StreamCorrupt,
    StreamExpired,
    TooManyStreams,
    UnknownStream,
)
from service.store.interface import (
    StreamLimits,
)
from service.store.postgres.database import _OPENING, Database, _reaching

log = logging.getLogger("affirl.store")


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
        self, db: Database, limits: StreamLimits, refusal: Callable[[BaseException], bool]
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

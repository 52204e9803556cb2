"""Open streams on disk, shared by the worker processes (:class:`StreamJournal`).

A stream is a folder under ``<models>/streams``: ``meta.json`` (what it follows, written once)
and ``chunks.jsonl`` (one validated chunk per line, appended). Any worker can serve any
stream: under the stream's ``flock`` a worker first reads the lines other workers appended
since it last looked, then appends its own. Each worker keeps its own follower of the stream
(its ``state``), so a client whose requests stay on one worker (one keep-alive connection, the
WebSocket) never re-reads a line. A stream expires when no chunk came for the idle time.
"""

from __future__ import annotations

import json
import secrets
import shutil
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from service.api.problems import NotFound, Problem
from service.api.store import atomic_write, exclusive_flock

META = "meta.json"
CHUNKS = "chunks.jsonl"
LOCK = ".lock"


class TooManyStreams(Problem):
    status, title, slug = 429, "Too many streams", "too-many-streams"


class StreamExpired(Problem):
    status, title, slug = 410, "Stream expired", "stream-expired"


@dataclass
class StreamEntry:
    """One worker's view of a stream, valid while its lock is held."""

    id: str
    folder: Path
    meta: dict[str, Any]
    state: Any = None  # this worker's follower of the stream, built by the caller
    offset: int = 0  # bytes of chunks.jsonl this worker's state has read
    _unseen: list[bytes] = field(default_factory=list)

    def unseen(self) -> list[bytes]:
        """The chunks other workers appended since this worker last looked (all of them for
        a new ``state``)."""
        lines, self._unseen = self._unseen, []
        return lines

    def append(self, chunk: bytes) -> None:
        """Record a chunk (one JSON document without newlines) after the others."""
        with open(self.folder / CHUNKS, "ab") as handle:
            handle.write(chunk + b"\n")
            self.offset = handle.tell()


class StreamJournal:
    """The open streams of a service; ``max_streams`` at once, each expiring after ``idle``
    seconds without a chunk."""

    def __init__(self, root: Path, *, max_streams: int, idle: float) -> None:
        self.root = root
        self.max_streams = max_streams
        self.idle = idle
        self.root.mkdir(parents=True, exist_ok=True)
        self._entries: dict[str, StreamEntry] = {}
        self._lock = threading.Lock()

    def open(self, meta: dict[str, Any]) -> str:
        """A new stream following ``meta``; 429 when ``max_streams`` are open."""
        with exclusive_flock(self.root / LOCK):
            open_now = [f for f in self._folders() if not self._expire(f)]
            if len(open_now) >= self.max_streams:
                raise TooManyStreams(
                    f"{len(open_now)} streams are open, the most this service takes "
                    f"(AFFIRL_MAX_STREAMS={self.max_streams}): close one with DELETE "
                    f"/streams/{{id}}, or wait for idle ones to expire ({self.idle:g} s "
                    "without a chunk, AFFIRL_STREAM_IDLE)",
                    limit=self.max_streams,
                )
            stream_id = secrets.token_hex(8)
            folder = self.root / stream_id
            folder.mkdir()
            atomic_write(folder / META, json.dumps(meta).encode())
            (folder / CHUNKS).touch()
        return stream_id

    @contextmanager
    def stream(self, stream_id: str) -> Iterator[StreamEntry]:
        """The stream, locked against every other request to it (in any worker), with the
        chunks this worker has not seen yet; 404 unknown, 410 expired."""
        folder = self.root / stream_id
        if not _is_id(stream_id) or not folder.is_dir():
            self._forget(stream_id)
            raise self._unknown(stream_id)
        with exclusive_flock(folder / LOCK):
            if not (folder / META).exists():  # closed meanwhile
                self._forget(stream_id)
                raise self._unknown(stream_id)
            entry = self._entry(stream_id, folder)
            if self._expire(folder):
                self._forget(stream_id)
                raise StreamExpired(
                    f"stream {stream_id!r} expired: no chunk came for {self.idle:g} s "
                    "(AFFIRL_STREAM_IDLE); open a new one with POST /streams"
                )
            with open(folder / CHUNKS, "rb") as handle:
                handle.seek(entry.offset)
                appended = handle.read()
            entry.offset += len(appended)
            entry._unseen = appended.splitlines()
            yield entry

    def close(self, stream_id: str) -> None:
        """Remove the stream; 404 when there is none."""
        with self.stream(stream_id) as entry:
            # meta.json first: a request waiting for the lock then finds the stream closed
            (entry.folder / META).unlink()
            shutil.rmtree(entry.folder, ignore_errors=True)
        self._forget(stream_id)

    # -- internals --------------------------------------------------------------------------
    def _entry(self, stream_id: str, folder: Path) -> StreamEntry:
        with self._lock:
            entry = self._entries.get(stream_id)
            if entry is None:
                meta = json.loads((folder / META).read_bytes())
                entry = self._entries[stream_id] = StreamEntry(stream_id, folder, meta)
            return entry

    def _forget(self, stream_id: str) -> None:
        with self._lock:
            self._entries.pop(stream_id, None)

    def _folders(self) -> list[Path]:
        return [f for f in self.root.iterdir() if f.is_dir() and _is_id(f.name)]

    def _expire(self, folder: Path) -> bool:
        """Whether the stream in ``folder`` has expired (then it is removed)."""
        try:
            idle = time.time() - (folder / CHUNKS).stat().st_mtime
        except FileNotFoundError:  # being created or closed
            return False
        if idle <= self.idle:
            return False
        shutil.rmtree(folder, ignore_errors=True)
        self._forget(folder.name)
        return True

    def _unknown(self, stream_id: str) -> NotFound:
        return NotFound(
            f"unknown stream {stream_id!r}: it was never opened, was closed, or expired "
            f"({self.idle:g} s without a chunk, AFFIRL_STREAM_IDLE) and was removed; open "
            "one with POST /streams"
        )


def _is_id(name: str) -> bool:
    return len(name) == 16 and all(c in "0123456789abcdef" for c in name)

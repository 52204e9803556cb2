"""The streams' journal: open streams on disk, shared by the worker processes
(:class:`StreamJournal`).

A stream is a folder under ``<models>/streams``: ``meta.json`` (what it follows, written once)
and ``chunks.jsonl``, the journal (one validated chunk per line, appended). Any worker can
serve any stream: under the stream's ``flock`` a worker first reads the lines other workers
appended since it last looked, then appends its own. Each worker keeps its own follower of the
stream (its ``state``), so a client whose requests stay on one worker (one keep-alive
connection, the WebSocket) never re-reads a line. A stream expires when no chunk came for the
idle time.

What the journal promises (docs/reliability.md, "Streams"):

- a chunk is answered 200 only once its line is on disk (``fdatasync``); a failed write is cut
  back to where the journal ended, the chunk is refused (:class:`~service.errors.WriteFailed`:
  507 when the disk is full, 503 otherwise) and the stream stays as it was, so the client
  sends the chunk again;
- each line carries its payload's length and CRC-32 (``<length> <crc32> <json>\\n``) and is
  verified as it is read: a last line without its newline is a write a crash cut short (never
  answered 200), so it is cut off and logged; any other line that does not verify, or a
  journal shorter than a worker has read, makes the stream corrupt
  (:class:`~service.errors.StreamCorrupt`, a 409 problem of its own), never a silent gap;
- nothing outside the store is read or written: a stream folder that is a symbolic link is
  refused, and the stream's files are opened without following links.
"""

from __future__ import annotations

import errno
import fcntl
import json
import logging
import os
import secrets
import shutil
import stat
import threading
import time
import zlib
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from service.errors import (
    StreamCorrupt,
    StreamExpired,
    StreamRefused,
    TooManyStreams,
    UnknownStream,
    WriteFailed,
)
from service.store.disk import atomic_write, exclusive_flock

log = logging.getLogger("affirl.streams")

META = "meta.json"
CHUNKS = "chunks.jsonl"
LOCK = ".lock"
CORRUPT = "corrupt"  # why the journal cannot be trusted, once found
PRUNE_EVERY = 1.0  # seconds between looks for followers of streams closed by other workers
_NOFOLLOW = os.O_NOFOLLOW | os.O_CLOEXEC


@dataclass
class JournalEntry:
    """One worker's view of a stream, valid while its lock is held (a
    :class:`service.store.StreamEntry`)."""

    id: str
    folder: Path
    meta: dict[str, Any]
    state: Any = None  # this worker's follower of the stream, built by the caller
    offset: int = 0  # bytes of chunks.jsonl this worker's state has read
    _unseen: list[bytes] = field(default_factory=list)

    def unseen(self) -> list[bytes]:
        """The chunks other workers appended since this worker last looked (all of them for
        a new ``state``), verified: each its line's payload."""
        lines, self._unseen = self._unseen, []
        return lines

    @contextmanager
    def appending(self, chunk: bytes) -> Iterator[None]:
        """Record a chunk (one JSON document without newlines) after the others, on disk
        before the block runs (the block takes it into ``state``). A failed write, or a block
        that raises, cuts the journal back to where it ended: the chunk was not taken."""
        line = _line(chunk)
        fd = _open(self.folder / CHUNKS, os.O_WRONLY)
        try:
            if os.fstat(fd).st_size != self.offset:
                raise self.corrupt("it changed while the stream's lock was held")
            try:
                written = 0
                while written < len(line):
                    written += os.pwrite(fd, line[written:], self.offset + written)
                os.fdatasync(fd)
            except OSError as exc:
                self._cut(fd)
                raise WriteFailed(f"the chunk of stream {self.id}", exc) from None
            try:
                yield
            except BaseException:
                self._cut(fd)
                raise
            self.offset += len(line)
        finally:
            os.close(fd)

    def corrupt(self, reason: str) -> StreamCorrupt:
        return StreamCorrupt(self.id, reason, CHUNKS)

    def _cut(self, fd: int) -> None:
        try:
            os.ftruncate(fd, self.offset)
        except OSError:
            # What stays is read as any journal is: a torn line is cut off by the next
            # request, a whole one taken (the journal forgets this follower on the error).
            log.exception("stream %s: could not cut a failed chunk off its journal", self.id)


def _line(payload: bytes) -> bytes:
    return b"%d %08x %s\n" % (len(payload), zlib.crc32(payload), payload)


def _payload(line: bytes) -> bytes | None:
    """The payload of a journal line (without its newline), None when it does not verify."""
    length, _, rest = line.partition(b" ")
    crc, _, payload = rest.partition(b" ")
    if not (length.isdigit() and len(crc) == 8) or int(length) != len(payload):
        return None
    try:
        return payload if int(crc, 16) == zlib.crc32(payload) else None
    except ValueError:
        return None


def _open(path: Path, flags: int, mode: int = 0o644) -> int:
    """``os.open`` that never follows a symbolic link (ELOOP instead)."""
    return os.open(path, flags | _NOFOLLOW, mode)


def _read(path: Path) -> bytes:
    fd = _open(path, os.O_RDONLY)
    with os.fdopen(fd, "rb") as handle:
        return handle.read()


class StreamJournal:
    """The open streams of a service; ``max_streams`` at once (``per_client`` of them for
    one client), each expiring after ``idle`` seconds without a chunk (a
    :class:`service.store.Streams`).

    ``refusal`` tells which exceptions raised in a stream's block (:meth:`stream`) refused
    the request before it changed this worker's follower of the stream: after one of those
    the follower is kept; after any other it is forgotten and rebuilt from the journal next
    time, since it may have taken part of what it was given."""

    def __init__(
        self,
        root: Path,
        *,
        max_streams: int,
        idle: float,
        per_client: int | None = None,
        refusal: Callable[[BaseException], bool] = lambda exc: False,
    ) -> None:
        self.root = root
        self.max_streams = max_streams
        self.per_client = per_client or max_streams
        self.idle = idle
        self.refusal = refusal
        self.root.mkdir(parents=True, exist_ok=True)
        self._entries: dict[str, JournalEntry] = {}
        self._lock = threading.Lock()
        self._pruned = time.monotonic()

    def open(self, meta: dict[str, Any], client: str = "") -> str:
        """A new stream following ``meta`` for ``client``; :class:`TooManyStreams` when
        ``max_streams`` are open, or ``per_client`` of that client's."""
        with exclusive_flock(self.root / LOCK):
            open_now = [f for f in self._folders() if not self._expire(f)]
            self._prune({f.name for f in open_now})
            if len(open_now) >= self.max_streams:
                raise TooManyStreams(len(open_now), self.max_streams, self.idle)
            if self.per_client < self.max_streams:
                mine = sum(1 for f in open_now if self._client(f) == client)
                if mine >= self.per_client:
                    raise TooManyStreams(mine, self.per_client, self.idle, per_client=True)
            stream_id = secrets.token_hex(8)
            folder = self.root / stream_id
            try:
                folder.mkdir()
                atomic_write(folder / META, json.dumps({**meta, "client": client}).encode())
                os.close(_open(folder / CHUNKS, os.O_WRONLY | os.O_CREAT | os.O_EXCL))
            except OSError as exc:
                shutil.rmtree(folder, ignore_errors=True)
                raise WriteFailed("the new stream", exc) from None
        return stream_id

    @contextmanager
    def stream(self, stream_id: str, *, read: bool = True) -> Iterator[JournalEntry]:
        """The stream, locked against every other request to it (in any worker), with the
        chunks this worker has not seen yet (unless not ``read``); :class:`UnknownStream`
        (or :class:`StreamRefused`), :class:`StreamExpired`, :class:`StreamCorrupt`."""
        self._prune_now_and_then()
        folder = self._folder(stream_id)
        with ExitStack() as lock:
            with self._files_of(stream_id):
                lock.enter_context(exclusive_flock(folder / LOCK))
                entry = self._ready(stream_id, folder, read)
            try:
                yield entry
            except BaseException as exc:
                if not self.refusal(exc):
                    # the follower may have taken part of what it was given: rebuilt next time
                    self._forget(stream_id)
                raise

    def close(self, stream_id: str) -> None:
        """Remove the stream; :class:`UnknownStream` when there is none. A stream folder
        that is a symbolic link is removed as a link, without touching what it names."""
        if _is_id(stream_id) and (self.root / stream_id).is_symlink():
            os.unlink(self.root / stream_id)
            log.error("stream %s: removed its folder, a symbolic link, left its target", stream_id)
            return
        with self.stream(stream_id, read=False) as entry:  # a corrupt one too
            # meta.json first: a request waiting for the lock then finds the stream closed
            (entry.folder / META).unlink()
            shutil.rmtree(entry.folder, ignore_errors=True)
        self._forget(stream_id)

    @property
    def followed(self) -> frozenset[str]:
        """The streams this worker keeps a follower of."""
        with self._lock:
            return frozenset(self._entries)

    def count(self) -> int:
        """The stream folders with their meta.json (open, or expired and not yet removed)."""
        return sum(1 for f in self._folders() if (f / META).exists())

    # -- internals --------------------------------------------------------------------------
    def _folder(self, stream_id: str) -> Path:
        """The stream's folder, a real folder of the store (:class:`UnknownStream` or
        :class:`StreamRefused` otherwise)."""
        folder = self.root / stream_id
        try:
            mode = os.lstat(folder).st_mode if _is_id(stream_id) else None
        except FileNotFoundError:
            mode = None
        if mode is not None and stat.S_ISLNK(mode):
            raise self._refused(stream_id, "its folder is a symbolic link")
        if mode is None or not stat.S_ISDIR(mode):
            self._forget(stream_id)
            raise self._unknown(stream_id)
        return folder

    @contextmanager
    def _files_of(self, stream_id: str) -> Iterator[None]:
        """Errors of the stream's files as the store's: gone (closed or expired by another
        worker) unknown, a symbolic link refused."""
        try:
            yield
        except FileNotFoundError:
            self._forget(stream_id)
            raise self._unknown(stream_id) from None
        except OSError as exc:
            if exc.errno != errno.ELOOP:
                raise
            self._forget(stream_id)
            raise self._refused(
                stream_id, f"its {Path(exc.filename or '?').name} is a symbolic link"
            ) from None

    def _ready(self, stream_id: str, folder: Path, read: bool) -> JournalEntry:
        """The stream's entry up to date, under its lock."""
        if not (folder / META).exists():  # closed meanwhile
            self._forget(stream_id)
            raise self._unknown(stream_id)
        entry = self._entry(stream_id, folder)
        if self._expire(folder, locked=True):
            raise StreamExpired(stream_id, self.idle)
        if not read:
            return entry
        try:
            marked = _read(folder / CORRUPT).decode(errors="replace")
        except FileNotFoundError:
            marked = None
        try:
            if marked is not None:
                raise entry.corrupt(marked)
            self._read_unseen(entry)
        except StreamCorrupt as exc:
            self._forget(stream_id)
            if marked is None:  # every worker refuses it from now on, until it is closed
                log.error("stream %s: %s", stream_id, exc)
                try:
                    atomic_write(folder / CORRUPT, exc.reason.encode())
                except OSError:  # then found again by the next request
                    log.exception("stream %s: could not mark it corrupt", stream_id)
            raise
        return entry

    def _read_unseen(self, entry: JournalEntry) -> None:
        """Read and verify the lines appended since ``entry`` last looked."""
        fd = _open(entry.folder / CHUNKS, os.O_RDWR)
        try:
            size = os.fstat(fd).st_size
            if size < entry.offset:
                raise entry.corrupt(
                    f"is {size} bytes, shorter than the {entry.offset} already read"
                )
            appended = os.pread(fd, size - entry.offset, entry.offset)
            complete, _, torn = appended.rpartition(b"\n")
            if torn:
                # A crash cut this write short before it was answered: the client sends it
                # again.
                log.warning(
                    "stream %s: cut off the last %d bytes of its journal, a chunk whose write "
                    "did not complete (never answered 200)",
                    entry.id,
                    len(torn),
                )
                os.ftruncate(fd, size - len(torn))
        finally:
            os.close(fd)
        lines = complete.split(b"\n") if complete else []
        payloads = []
        for number, line in enumerate(lines):
            payload = _payload(line)
            if payload is None:
                where = entry.offset + sum(len(x) + 1 for x in lines[:number])
                raise entry.corrupt(f"has a line at byte {where} that does not verify")
            payloads.append(payload)
        entry.offset += len(complete) + (1 if complete else 0)
        entry._unseen = payloads

    def _entry(self, stream_id: str, folder: Path) -> JournalEntry:
        with self._lock:
            entry = self._entries.get(stream_id)
            if entry is None:
                meta = json.loads(_read(folder / META))
                entry = self._entries[stream_id] = JournalEntry(stream_id, folder, meta)
            return entry

    def _forget(self, stream_id: str) -> None:
        with self._lock:
            self._entries.pop(stream_id, None)

    def _prune(self, open_ids: set[str]) -> None:
        """Forget the followers of streams no longer open (closed or expired in any
        worker): a worker learns of it only by looking."""
        with self._lock:
            for stream_id in [i for i in self._entries if i not in open_ids]:
                del self._entries[stream_id]
            self._pruned = time.monotonic()

    def _prune_now_and_then(self) -> None:
        if time.monotonic() - self._pruned < PRUNE_EVERY:
            return
        with self._lock:
            held = list(self._entries)
        self._prune({i for i in held if (self.root / i / META).exists()})

    def _folders(self) -> list[Path]:
        return [
            f for f in self.root.iterdir() if _is_id(f.name) and f.is_dir() and not f.is_symlink()
        ]

    def _client(self, folder: Path) -> str | None:
        try:
            return json.loads(_read(folder / META)).get("client")
        except (OSError, ValueError):
            return None

    def _expire(self, folder: Path, *, locked: bool = False) -> bool:
        """Whether the stream in ``folder`` has expired (then it is removed). Unless the
        caller holds the stream's lock, it is taken without waiting: a stream whose lock is
        held has a request in hand, so it is not idle."""
        if not locked:
            try:
                fd = _open(folder / LOCK, os.O_RDWR)
            except OSError:  # being created or closed, or not the store's
                return False
            try:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    return False
                return self._expire(folder, locked=True)
            finally:
                os.close(fd)
        try:
            idle = time.time() - os.stat(folder / CHUNKS, follow_symlinks=False).st_mtime
        except FileNotFoundError:  # being created or closed
            return False
        if idle <= self.idle:
            return False
        with suppress(FileNotFoundError):
            (folder / META).unlink()  # first: a request waiting for the lock finds it closed
        shutil.rmtree(folder, ignore_errors=True)
        self._forget(folder.name)
        return True

    def _unknown(self, stream_id: str) -> UnknownStream:
        return UnknownStream(stream_id, self.idle)

    def _refused(self, stream_id: str, reason: str) -> StreamRefused:
        log.error("stream %s refused: %s; nothing outside the store is read", stream_id, reason)
        return StreamRefused(stream_id, reason)


def _is_id(name: str) -> bool:
    return len(name) == 16 and all(c in "0123456789abcdef" for c in name)

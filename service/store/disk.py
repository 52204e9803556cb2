"""Writing the store's files so that a crash leaves the old file or the whole new one
(:func:`atomic_write`, :func:`fsync_dir`), the lock the worker processes share
(:func:`exclusive_flock`), and the crash tests' hook (:func:`hold_at`)."""

from __future__ import annotations

import contextlib
import fcntl
import logging
import os
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

log = logging.getLogger("affirl.store")

TMP_PREFIX = ".tmp-"
FAILPOINT_ENV = "AFFIRL_FAILPOINT"


def hold_at(failpoint: str) -> None:
    """Sleep when ``$AFFIRL_FAILPOINT`` is ``<failpoint>:<seconds>`` (a crash-test hook).

    Crash-safety tests hold a write half done this way (names: ``store.model-file``,
    ``store.manifest``) and kill the service there with SIGKILL; the training jobs have one
    more, ``job.start``, which holds every job when it starts running.
    """
    name, _, seconds = os.environ.get(FAILPOINT_ENV, "").partition(":")
    if name == failpoint:
        log.warning("failpoint %s: holding the write for %s s", failpoint, seconds)
        time.sleep(float(seconds or 0))


def atomic_write(path: Path, data: bytes, failpoint: str | None = None) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the whole new one.

    ``failpoint`` names the point half-way through the write where a crash test may hold it.
    """
    fd, tmp = tempfile.mkstemp(prefix=TMP_PREFIX, suffix=".part", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            if failpoint is not None:
                handle.write(data[: len(data) // 2])
                handle.flush()
                hold_at(failpoint)
                data = data[len(data) // 2 :]
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    fsync_dir(path.parent)


def fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def exclusive_flock(path: Path) -> Iterator[None]:
    """An exclusive ``flock`` on ``path`` (created if need be, never a symbolic link),
    shared with other processes and, each call opening the file anew, with other threads of
    this one."""
    # never through a symbolic link: a lock file is the store's own (ELOOP otherwise)
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)

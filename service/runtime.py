"""Process-wide settings that every entry point (the command line, the app factory) applies."""

from __future__ import annotations

import contextlib
import fcntl
import gc
import os
import shutil
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

from threadpoolctl import threadpool_limits


def single_threaded_blas() -> None:
    """Keep BLAS/LAPACK to one thread.

    The numerical work is many tiny dense operations (soft value iteration and L-BFGS-B on
    CA-MDPs of tens of states), where a multi-threaded BLAS spends longer waking and spinning
    its threads than computing (docs/benchmarks.md has the measurement). Concurrency comes
    from uvicorn workers and concurrent requests instead.
    """
    threadpool_limits(limits=1, user_api="blas")


def freeze_loaded_objects() -> None:
    """Exempt everything loaded so far from the cyclic garbage collector's scans.

    What a service loads at start-up (the reasoned ontology, pracmln's parsed networks, the
    models) lives as long as the process, and every full collection would traverse all of it,
    the pauses that made ``/recognize``'s p99 (docs/benchmarks.md). Frozen, a full collection
    scans only what requests create. Reference counting still frees frozen objects; only
    cycles among them stay.
    """
    gc.collect()
    gc.freeze()


def die_with_parent(parent: int) -> None:
    """End this process (a helper spawned by ``parent``) as soon as ``parent`` has ended.

    A helper blocked on its pipe to a parent killed with SIGKILL would wait for ever, holding
    its memory. Linux's PR_SET_PDEATHSIG fires when the *thread* that spawned the helper ends,
    not the process, so the helper watches its parent's pid instead: once the parent dies
    the helper is re-parented, and ``os.getppid`` changes.
    """

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="affirl-parent-watch", daemon=True).start()


WORK_PREFIX = "affirl-mln-"
_WORK_LOCK = ".lock"
_UNLOCKED_AGE = 3600.0  # seconds: a folder from before work folders were locked is stale


@contextlib.contextmanager
def work_folder() -> Iterator[Path]:
    """A temporary folder for one learning run, under an exclusive ``flock`` while it runs
    (so :func:`sweep_work_folders` can tell it from the leftover of a killed process), and
    removed after it."""
    folder = Path(tempfile.mkdtemp(prefix=WORK_PREFIX))
    try:
        with open(folder / _WORK_LOCK, "wb") as lock:
            fcntl.flock(lock.fileno(), fcntl.LOCK_EX)
            yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def sweep_work_folders() -> list[Path]:
    """Remove the work folders of learning runs that no process holds any more (left by a
    server killed while it learned); the folders removed."""
    removed = []
    for folder in Path(tempfile.gettempdir()).glob(WORK_PREFIX + "*"):
        try:
            with open(folder / _WORK_LOCK, "rb") as lock:
                try:
                    fcntl.flock(lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    continue  # a learning run holds it
                shutil.rmtree(folder, ignore_errors=True)
        except FileNotFoundError:
            if time.time() - folder.stat().st_mtime < _UNLOCKED_AGE:
                continue  # just created, its lock not taken yet
            shutil.rmtree(folder, ignore_errors=True)
        except (NotADirectoryError, PermissionError):
            continue  # not one of ours
        removed.append(folder)
    return removed

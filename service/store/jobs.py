"""The training jobs' records: one file each under ``<store>/jobs/`` (:class:`JobFolder`), so
every worker process sharing the store can answer for any job; :class:`Instances` tells
which server instances are alive. Running the jobs is the service's
(``service.api.services.jobs``)."""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import os
import re
import socket
import tempfile
import time
import uuid
from pathlib import Path
from typing import Any

from service.store.disk import atomic_write
from service.store.interface import ACTIVE, JOBS_KEPT, Job, now

log = logging.getLogger("affirl.backend")

_INSTANCE_FILE = re.compile(r"^[0-9a-f]{32}\.json$")


class Instances:
    """The server instances (worker processes) that own job records, and which are alive.

    A PID cannot tell: in a container the server is PID 1 after every restart, so a dead
    server's jobs would look owned by the live one. Each instance takes a random id at start
    and holds an exclusive ``flock`` on ``<jobs>/instances/<id>.json`` (which records its start
    time, PID and host) for as long as its process lives. The kernel drops the lock when the
    process ends, however it ends (SIGKILL and the OOM killer included), so an instance is
    alive exactly while its file is locked; a shared, non-blocking ``flock`` tests that
    without disturbing other testers. The store already depends on ``flock`` for its writes.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder / "instances"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.id = uuid.uuid4().hex
        self.started = now()
        self._dead: set[str] = set()  # an instance that died stays dead: no need to look again
        self._clean()
        self._handle = self._register()

    def _register(self) -> Any:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".part", dir=self.folder)
        handle = os.fdopen(fd, "wb")
        # Locked before it has its name, so no one ever finds the file of a live instance
        # unlocked (and removes it as a dead one's).
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        handle.write(
            json.dumps(
                {
                    "instance": self.id,
                    "started": self.started,
                    "pid": os.getpid(),
                    "host": socket.gethostname(),
                }
            ).encode()
        )
        handle.flush()
        os.replace(tmp, self.folder / f"{self.id}.json")
        return handle  # kept open (and locked) until the process ends

    def alive(self, instance: str) -> bool:
        if instance == self.id:
            return True
        if instance in self._dead or not _INSTANCE_FILE.match(f"{instance}.json"):
            return False  # "" in records of servers from before instance ids: not alive
        if self._locked(self.folder / f"{instance}.json"):
            return True
        self._dead.add(instance)
        return False

    @staticmethod
    def _locked(path: Path) -> bool:
        """Whether a live process holds ``path``'s exclusive lock (False when it is gone)."""
        try:
            with open(path, "rb") as handle:
                try:
                    fcntl.flock(handle.fileno(), fcntl.LOCK_SH | fcntl.LOCK_NB)
                except BlockingIOError:
                    return True
        except FileNotFoundError:
            pass
        return False

    def _clean(self) -> None:
        """Remove the files of dead instances (and those of any that died registering)."""
        for path in self.folder.iterdir():
            with contextlib.suppress(FileNotFoundError):
                # A temporary file is unlocked for a moment while its instance registers.
                if path.name.startswith(".tmp-") and time.time() - path.stat().st_mtime < 60:
                    continue
                if not self._locked(path):
                    self._dead.add(path.stem)
                    path.unlink()


class JobFolder:
    """The jobs' records in ``folder`` (``<store>/jobs/``), each naming the instance running
    it so that a job whose server died is reported interrupted; the oldest are removed
    beyond :attr:`KEEP`."""

    KEEP = JOBS_KEPT  # job records kept on disk

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self.instances = Instances(folder)
        self.instance = self.instances.id
        self.replica = socket.gethostname()
        self._prune()

    def active(self, model_id: str) -> Job | None:
        """The queued or running job of another live instance sharing the store that will
        store ``model_id`` (read from its record)."""
        for path in self.folder.glob("*.json"):
            job = self._record(path.stem)
            if (
                job is not None
                and job.instance != self.instance
                and job.model == model_id
                and job.state in ACTIVE
            ):
                return job
        return None

    def states(self) -> dict[str, int]:
        counts: dict[str, int] = {}
        for path in self.folder.glob("*.json"):
            job = self._record(path.stem)
            if job is not None:
                counts[job.state] = counts.get(job.state, 0) + 1
        return counts

    def load(self, job_id: str) -> Job | None:
        if not (len(job_id) == 32 and all(c in "0123456789abcdef" for c in job_id)):
            return None
        return self._record(job_id)

    def _record(self, job_id: str) -> Job | None:
        """A job as its record on disk has it; one left queued or running by an instance
        that is no longer alive is reported interrupted."""
        try:
            data = json.loads((self.folder / f"{job_id}.json").read_bytes())
            # Records of servers from before instance ids carry a PID instead.
            job = Job(**{k: v for k, v in data.items() if k in Job.__dataclass_fields__})
        except (OSError, ValueError, TypeError):
            return None
        if job.state in ACTIVE and not self.instances.alive(job.instance):
            job.state, job.finished = "failed", job.finished or now()
            job.error = {
                "type": "about:blank",
                "title": "Job interrupted",
                "status": 500,
                "detail": "the server process running this job stopped before it "
                "finished; nothing was stored",
            }
        return job

    def save(self, job: Job) -> None:
        data = {k: getattr(job, k) for k in Job.__dataclass_fields__}
        try:
            atomic_write(self.folder / f"{job.id}.json", json.dumps(data).encode("utf-8"))
        except OSError as exc:  # the record on disk is a convenience for other workers
            log.warning("cannot write job record %s: %s", job.id, exc)

    def _prune(self) -> None:
        records = sorted(self.folder.glob("*.json"), key=lambda p: p.stat().st_mtime)
        for path in records[: max(0, len(records) - self.KEEP)]:
            with contextlib.suppress(OSError):
                path.unlink()

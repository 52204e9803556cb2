"""Training jobs: :class:`JobManager` runs them one at a time in a worker thread and keeps
a record of each under ``<store>/jobs/``, so every worker process sharing the store can
answer for any job; :class:`Instances` tells which server instances are alive."""

from __future__ import annotations

import contextlib
import datetime as dt
import fcntl
import json
import logging
import os
import queue
import re
import socket
import tempfile
import threading
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from service.api.problems import Problem
from service.api.store import atomic_write, hold_at
from service.errors import InferenceTimeout, UnknownObjectType

log = logging.getLogger("affirl.backend")

JobState = Literal["queued", "running", "succeeded", "failed"]
ACTIVE = ("queued", "running")


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


@dataclass
class Job:
    id: str
    model: str
    state: JobState = "queued"
    progress: list[str] = field(default_factory=list)
    created: str = field(default_factory=_now)
    started: str | None = None
    finished: str | None = None
    error: dict[str, Any] | None = None
    result: dict[str, Any] | None = None
    instance: str = ""  # the server instance that runs it (see Instances)
    kind: str = "train"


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
        self.started = _now()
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


class JobManager:
    """Training jobs run one at a time in a worker thread; their records are also written
    to ``<store>/jobs/`` so any worker process can answer ``GET /jobs/{id}``, and each names
    the instance running it so that a job whose server died is reported interrupted."""

    KEEP = 200  # job records kept on disk

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self.instances = Instances(folder)
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        # One daemon thread, not a ThreadPoolExecutor: the interpreter joins an executor's
        # threads at exit, so a stopping server would wait for a training to finish. Killing
        # a training is safe, since nothing is stored until it has succeeded.
        self._queue: queue.Queue[tuple[Job, Callable, Callable[[], None]] | None] = queue.Queue()
        self._worker = threading.Thread(target=self._serve, name="affirl-train", daemon=True)
        self._worker.start()
        self._prune()

    def submit(
        self,
        model_id: str,
        work: Callable[[Job], dict[str, Any]],
        done: Callable[[], None] = lambda: None,
    ) -> Job:
        """Queue ``work``; ``done`` is called when the job has ended, however it ended."""
        job = Job(uuid.uuid4().hex, model_id, instance=self.instances.id)
        with self._lock:
            self._jobs[job.id] = job
        self._save(job)
        self._queue.put((job, work, done))
        return job

    def _serve(self) -> None:
        while (item := self._queue.get()) is not None:
            job, work, done = item
            try:
                self._run(job, work)
            finally:
                done()

    def active(self, model_id: str) -> Job | None:
        """The queued or running job that will store ``model_id``: one of this process's, or
        one of another live instance sharing the store (read from its record)."""
        with self._lock:
            mine = next(
                (j for j in self._jobs.values() if j.model == model_id and j.state in ACTIVE), None
            )
        if mine is not None:
            return mine
        for path in self.folder.glob("*.json"):
            job = self._record(path.stem)
            if (
                job is not None
                and job.instance != self.instances.id
                and job.model == model_id
                and job.state in ACTIVE
            ):
                return job
        return None

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            job = self._jobs.get(job_id)
        if job is not None:
            return job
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
            job.state, job.finished = "failed", job.finished or _now()
            job.error = {
                "type": "about:blank",
                "title": "Job interrupted",
                "status": 500,
                "detail": "the server process running this job stopped before it "
                "finished; nothing was stored",
            }
        return job

    def ids(self) -> list[str]:
        with self._lock:
            return list(self._jobs)

    def _run(self, job: Job, work: Callable[[Job], dict[str, Any]]) -> None:
        job.state, job.started = "running", _now()
        self._save(job)
        hold_at("job.start")  # tests hold a running job here (AFFIRL_FAILPOINT)
        try:
            job.result = work(job)
            job.state = "succeeded"
        except Problem as exc:
            job.state = "failed"
            job.error = {
                "type": f"https://affordance-irl.org/problems/{exc.slug}",
                "title": exc.title,
                "status": exc.status,
                "detail": exc.detail,
                **{k: v for k, v in exc.extensions.items() if v is not None},
            }
        except (ValueError, UnknownObjectType, InferenceTimeout) as exc:
            job.state = "failed"
            status = 503 if isinstance(exc, InferenceTimeout) else 422
            job.error = {
                "type": "about:blank",
                "title": "Training failed",
                "status": status,
                "detail": str(exc),
            }
        except Exception as exc:  # noqa: BLE001 - a job must end in a state, never vanish
            log.exception("training job %s failed", job.id)
            job.state = "failed"
            job.error = {
                "type": "about:blank",
                "title": "Training failed",
                "status": 500,
                "detail": f"{type(exc).__name__}: {exc}",
            }
        job.finished = _now()
        self._save(job)

    def report(self, job: Job, message: str) -> None:
        job.progress.append(message)
        self._save(job)

    def _save(self, job: Job) -> None:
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

    def close(self) -> None:
        self._queue.put(None)

"""Running the training jobs: :class:`JobManager` runs them one at a time in a worker thread,
recording each (the store's :class:`service.store.JobRecords`) as it is queued, runs, reports
progress and ends, its failure as the problem document the API answers for it.

With records that any replica may run (:class:`service.store.LeasedJobs`, the PostgreSQL
store's), a job is queued in the store with the request that makes it, and the thread claims
jobs there (its own replica's or any other's) instead of taking them from its own queue,
renewing the lease while it works; a replica that dies leaves its job to another."""

from __future__ import annotations

import functools
import logging
import queue
import threading
import uuid
from collections.abc import Callable
from typing import Any

from service.api.problems import Problem
from service.errors import InferenceTimeout, StoreError, UnknownObjectType
from service.store import ACTIVE, JOBS_KEPT, Job, JobRecords, LeasedJobs
from service.store.disk import hold_at
from service.store.interface import now

log = logging.getLogger("affirl.backend")

POLL = 0.5  # seconds between looks for a job to claim (leased records)
Runner = Callable[[Job, dict[str, Any]], dict[str, Any]]  # runs a claimed job from its spec


class JobManager:
    """Training jobs run one at a time in a worker thread; their records are also kept by
    the store (``records``) so any worker process can answer ``GET /jobs/{id}``, and each
    names the instance running it so that a job whose server died is reported
    interrupted."""

    KEEP = JOBS_KEPT  # job records kept

    def __init__(self, records: JobRecords, runner: Runner | None = None) -> None:
        """``runner`` runs the jobs claimed from leased records (without one, this process
        claims none: ``affirl train``)."""
        self.records = records
        self.runner = runner
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        self._closed = threading.Event()
        # One daemon thread, not a ThreadPoolExecutor: the interpreter joins an executor's
        # threads at exit, so a stopping server would wait for a training to finish. Killing
        # a training is safe, since nothing is stored until it has succeeded.
        self._queue: queue.Queue[tuple[Job, Callable, Callable[[], None]] | None] = queue.Queue()
        leased = isinstance(records, LeasedJobs)
        if leased and runner is None:
            return
        target = self._claim if leased else self._serve
        self._worker = threading.Thread(target=target, name="affirl-train", daemon=True)
        self._worker.start()

    def submit(
        self,
        model_id: str,
        work: Callable[[Job], dict[str, Any]],
        done: Callable[[], None] = lambda: None,
        spec: dict[str, Any] | None = None,
    ) -> Job:
        """Queue ``work``; ``done`` is called when the job has ended, however it ended. With
        leased records the job is queued in the store as ``spec`` (what the runner of any
        replica runs) and ``done`` is called at once: nothing of it stays in this process."""
        job = Job(
            uuid.uuid4().hex, model_id, instance=self.records.instance, replica=self.records.replica
        )
        if isinstance(self.records, LeasedJobs):
            if spec is None:
                raise ValueError("leased job records need the job's spec")
            self.records.submit(job, spec)
            done()
            return job
        with self._lock:
            self._jobs[job.id] = job
        self.records.save(job)
        self._queue.put((job, work, done))
        return job

    def _claim(self) -> None:
        """Claim jobs from the store (any replica's) and run them, renewing the lease."""
        records = self.records
        assert isinstance(records, LeasedJobs) and self.runner is not None
        runner = self.runner
        while not self._closed.is_set():
            try:
                claimed = records.claim()
            except StoreError as exc:
                log.warning("cannot claim a training job: %s", exc)
                claimed = None
            except Exception:  # noqa: BLE001 - the thread must go on claiming, whatever failed
                log.exception("claiming a training job failed")
                claimed = None
            if claimed is None:
                self._closed.wait(POLL)
                continue
            job, spec = claimed.job, claimed.spec
            log.info("job %s: claimed (attempt %d)", job.id, job.attempts)
            with self._lock:
                self._jobs[job.id] = job
            renewing = threading.Event()
            renewal = threading.Thread(
                target=self._renew, args=(records, job, renewing), daemon=True
            )
            renewal.start()
            try:
                self._run(job, functools.partial(_resume, runner, spec))
            finally:
                renewing.set()
                with self._lock:
                    self._jobs.pop(job.id, None)  # its record in the store answers for it

    def _renew(self, records: LeasedJobs, job: Job, stop: threading.Event) -> None:
        while not stop.wait(records.lease / 3):
            try:
                if not records.renew(job):
                    log.warning("job %s: its lease went to another replica", job.id)
                    return
            except StoreError as exc:
                log.warning("job %s: cannot renew its lease: %s", job.id, exc)

    def holds(self, job: Job) -> bool:
        """Whether this replica still holds ``job`` (always, for records of one machine): a
        job's model is stored only while it does, so a job taken over is stored once."""
        return not isinstance(self.records, LeasedJobs) or self.records.renew(job)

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
        return self.records.active(model_id)

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            job = self._jobs.get(job_id)
        if job is not None:
            return job
        return self.records.load(job_id)

    def ids(self) -> list[str]:
        with self._lock:
            return list(self._jobs)

    def _run(self, job: Job, work: Callable[[Job], dict[str, Any]]) -> None:
        if not isinstance(self.records, LeasedJobs):
            job.attempts += 1  # a claim counts the attempts of leased records
        job.state, job.started = "running", now()
        self.records.save(job)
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
        job.finished = now()
        self.records.save(job)

    def report(self, job: Job, message: str) -> None:
        job.progress.append(message)
        self.records.save(job)

    def close(self) -> None:
        self._closed.set()
        self._queue.put(None)


def _resume(runner: Runner, spec: dict[str, Any], job: Job) -> dict[str, Any]:
    return runner(job, spec)

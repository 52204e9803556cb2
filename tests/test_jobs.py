"""The training jobs: their records in the store (service.store.JobFolder) and running them
(service.api.services.jobs.JobManager), without HTTP."""

from __future__ import annotations

import threading
import uuid
from collections.abc import Callable
from pathlib import Path

from service.api.problems import Conflict
from service.api.services.jobs import JobManager
from service.store import Job, JobFolder


def _run(jobs: JobManager, work: Callable[[Job], dict]) -> Job:
    """Submit ``work`` and wait until the job has ended (and its record is written)."""
    ended = threading.Event()
    job = jobs.submit("m", work, ended.set)
    assert ended.wait(10.0)
    return job


def test_a_job_runs_and_every_instance_reads_its_record(tmp_path: Path) -> None:
    jobs = JobManager(JobFolder(tmp_path))
    try:
        job = _run(jobs, lambda job: {"model": job.model})
        assert job.state == "succeeded" and job.result == {"model": "m"}
        other = JobFolder(tmp_path)  # another worker process sharing the store
        assert other.instance != jobs.records.instance
        assert other.load(job.id) == job
        assert other.load("../" + job.id) is None
    finally:
        jobs.close()


def test_a_failure_is_recorded_as_the_problem_it_answers(tmp_path: Path) -> None:
    def refused(job: Job) -> dict:
        raise Conflict("taken", known=["m"])

    jobs = JobManager(JobFolder(tmp_path))
    try:
        job = _run(jobs, refused)
        assert job.state == "failed"
        assert job.error == {
            "type": "https://affordance-irl.org/problems/conflict",
            "title": "Conflict",
            "status": 409,
            "detail": "taken",
            "known": ["m"],
        }
        assert JobFolder(tmp_path).load(job.id) == job
    finally:
        jobs.close()


def test_a_job_left_running_by_a_dead_instance_reads_as_interrupted(tmp_path: Path) -> None:
    records = JobFolder(tmp_path)
    gone = Job(uuid.uuid4().hex, "m", state="running", instance=uuid.uuid4().hex)
    records.save(gone)
    job = JobFolder(tmp_path).load(gone.id)
    assert job is not None and job.state == "failed" and job.finished
    assert job.error is not None and job.error["title"] == "Job interrupted"
    assert records.active("m") is None  # nothing will store it any more
    mine = Job(uuid.uuid4().hex, "m", instance=records.instance)
    records.save(mine)
    assert JobFolder(tmp_path).active("m") == mine

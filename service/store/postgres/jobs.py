"""The training jobs in PostgreSQL: claimed once, under leases a dead replica lets lapse."""

from __future__ import annotations

import logging
from typing import Any

from psycopg.types.json import Jsonb

from service.errors import (
    StoreUnavailable,
)
from service.store.interface import (
    ACTIVE,
    JOBS_KEPT,
    Claimed,
    Job,
    now,
)
from service.store.postgres.database import (
    MAX_ATTEMPTS,
    Database,
)

log = logging.getLogger("affirl.store")


class PgJobs:
    """The training jobs in the database (a :class:`service.store.LeasedJobs`): any replica
    may claim a queued job, or one whose lease lapsed, and runs it from its ``spec``."""

    def __init__(self, db: Database, replica: str, instance: str, lease: float) -> None:
        self._db = db
        self.replica = replica
        self.instance = instance
        self.lease = lease

    @staticmethod
    def _record(job: Job) -> Jsonb:
        return Jsonb({k: getattr(job, k) for k in Job.__dataclass_fields__})

    def submit(self, job: Job, spec: dict[str, Any]) -> None:
        """Queue ``job``, which ``spec`` makes (any replica may claim it)."""
        with self._db.connection(f"queueing job {job.id}") as conn:
            conn.execute(
                "INSERT INTO affirl_jobs (id, model, state, record, spec, instance, replica) "
                "VALUES (%s, %s, %s, %s, %s, %s, %s)",
                (job.id, job.model, job.state, self._record(job), Jsonb(spec), "", ""),
            )
            conn.execute(  # keep the most recent records
                "DELETE FROM affirl_jobs WHERE state NOT IN ('queued', 'running') AND id IN "
                "(SELECT id FROM affirl_jobs ORDER BY created DESC OFFSET %s)",
                (JOBS_KEPT,),
            )

    def claim(self) -> Claimed | None:
        """The oldest job no replica holds (queued, or its lease lapsed), now this one's for
        :attr:`lease` seconds; None when there is none."""
        with self._db.connection("claiming a job") as conn:
            row = conn.execute(
                "UPDATE affirl_jobs SET state = 'running', instance = %(me)s, "
                "replica = %(replica)s, attempts = attempts + 1, "
                "lease_until = now() + make_interval(secs => %(lease)s) "
                "WHERE id = (SELECT id FROM affirl_jobs WHERE state = 'queued' OR "
                "(state = 'running' AND lease_until < now() AND attempts < %(max)s) "
                "ORDER BY created FOR UPDATE SKIP LOCKED LIMIT 1) "
                "RETURNING record, spec, attempts",
                {
                    "me": self.instance,
                    "replica": self.replica,
                    "lease": self.lease,
                    "max": MAX_ATTEMPTS,
                },
            ).fetchone()
        if row is None:
            return None
        record, spec, attempts = row
        job = self._job(record, "running", self.instance, self.replica, attempts, lapsed=False)
        return Claimed(job, spec or {})

    def renew(self, job: Job) -> bool:
        """Extend this replica's lease of ``job``; False when it is no longer this one's."""
        with self._db.connection(f"renewing job {job.id}") as conn:
            return (
                conn.execute(
                    "UPDATE affirl_jobs SET lease_until = now() + make_interval(secs => %s) "
                    "WHERE id = %s AND instance = %s AND state = 'running'",
                    (self.lease, job.id, self.instance),
                ).rowcount
                == 1
            )

    def save(self, job: Job) -> None:
        """Record ``job`` as it is now, if this replica still holds it (one that took it over
        writes it from then on)."""
        try:
            with self._db.connection(f"recording job {job.id}") as conn:
                written = conn.execute(
                    "UPDATE affirl_jobs SET state = %s, record = %s WHERE id = %s "
                    "AND instance = %s",
                    (job.state, self._record(job), job.id, job.instance),
                ).rowcount
            if not written:
                log.warning("job %s: no longer this replica's; its record was not written", job.id)
        except StoreUnavailable as exc:  # the record is a convenience for the other replicas
            log.warning("cannot write job record %s: %s", job.id, exc)

    def load(self, job_id: str) -> Job | None:
        with self._db.connection(f"job {job_id}") as conn:
            row = conn.execute(
                "SELECT record, state, instance, replica, attempts, "
                "coalesce(lease_until < now(), false) FROM affirl_jobs WHERE id = %s",
                (job_id,),
            ).fetchone()
        return self._job(*row) if row else None

    def active(self, model_id: str) -> Job | None:
        """A queued or running job that will store ``model_id`` (of any replica)."""
        with self._db.connection("the jobs") as conn:
            rows = conn.execute(
                "SELECT record, state, instance, replica, attempts, "
                "coalesce(lease_until < now(), false) FROM affirl_jobs "
                "WHERE model = %s AND state IN ('queued', 'running')",
                (model_id,),
            ).fetchall()
        jobs = [self._job(*row) for row in rows]
        return next((j for j in jobs if j.state in ACTIVE), None)

    def states(self) -> dict[str, int]:
        with self._db.connection("counting the jobs") as conn:
            rows = conn.execute("SELECT state, count(*) FROM affirl_jobs GROUP BY state")
            return {state: int(n) for state, n in rows}

    @staticmethod
    def _job(
        record: dict[str, Any],
        state: str,
        instance: str,
        replica: str,
        attempts: int,
        lapsed: bool,
    ) -> Job:
        fields = {k: v for k, v in record.items() if k in Job.__dataclass_fields__}
        job = Job(**{**fields, "instance": instance, "replica": replica, "attempts": attempts})
        job.state = state  # type: ignore[assignment]  # one of JobState, as written
        if lapsed and state == "running" and attempts >= MAX_ATTEMPTS:
            job.state, job.finished = "failed", job.finished or now()
            job.error = {
                "type": "about:blank",
                "title": "Job interrupted",
                "status": 500,
                "detail": f"the replicas running this job stopped before it finished, "
                f"{attempts} times; nothing was stored",
            }
        return job

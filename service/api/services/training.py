"""Training: queue a job that trains and stores a model, and report on jobs."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from service.api import mappers
from service.api import schemas as s
from service.api.jobs import Job, JobManager
from service.api.problems import Conflict, InvalidInput, NotFound
from service.api.services.context import ADVISOR_WAIT, DEFAULT_MODEL, ServiceContext
from service.domain import LEVELS
from service.episodes import FeatureSpace
from service.models import eligible, train_model
from service.recognizer import IntentRecognizer


class TrainingService:
    def __init__(self, context: ServiceContext) -> None:
        self.context = context

    def recognizer_factory(
        self, method: str, contact_events: bool = True
    ) -> Callable[[], IntentRecognizer]:
        """What makes each level's recognizer: the Reward advice comes from the Advisor."""
        features = FeatureSpace() if contact_events else FeatureSpace(events=())
        advisor = self.context.advisor
        return lambda: IntentRecognizer(method=method, features=features, reward_advisor=advisor)

    def submit(self, req: s.TrainRequest, done: Callable[[], None] = lambda: None) -> s.JobOut:
        """Queue a training job; ``done`` is called when it has ended (the request's
        admission is held until then, since the job holds its demonstrations)."""
        ctx = self.context
        if req.id == DEFAULT_MODEL:
            raise Conflict(
                "the id 'default' is reserved for the model trained from the bundled "
                "sample; choose another id"
            )
        if ctx.store.get(req.id) is not None and not req.replace:
            raise Conflict(
                f'model {req.id!r} already exists; send "replace": true to '
                "replace it, or DELETE /models/{id} first"
            )
        busy = ctx.jobs.active(req.id)
        if busy is not None:
            raise Conflict(f"model {req.id!r} is already being trained by job {busy.id}")
        for i, demo in enumerate(req.demonstrations):
            ctx.checks.limits(demo, f"demonstrations[{i}]")
        levels = list(req.levels) if req.levels else list(LEVELS)
        usable = {lv: [d for d in req.demonstrations if eligible(d, lv)] for lv in levels}
        usable = {lv: ds for lv, ds in usable.items() if ds}
        if not usable:
            raise InvalidInput(
                f"nothing to train at {', '.join(levels)}: the demonstrations need intent "
                "labels and segments (symbolic), relations (qualitative) or frames (metric)"
            )
        # the Advisor gives the objects' O-PrO classes at every level
        ctx.checks.advisor_up()
        for i, demo in enumerate(req.demonstrations):
            if any(eligible(demo, lv) for lv in usable):
                ctx.checks.object_types(demo, f"demonstrations[{i}]")

        def work(job: Job) -> dict[str, Any]:
            ctx.advisor.wait(ADVISOR_WAIT)
            model = train_model(
                req.demonstrations,
                ctx.advisor,
                model_id=req.id,
                levels=list(usable),
                description=req.description,
                recognizer=self.recognizer_factory(req.method, req.contact_events),
                progress=lambda message: ctx.jobs.report(job, message),
            )
            entry = ctx.store.save(model)
            ctx.jobs.report(job, f"stored as {entry.file}")
            return {
                "model": model.id,
                "levels": sorted(model.recognizers),
                "intents": model.intents,
                # per level: the intents trained from how many demonstrations, those left out
                "trained": model.training["levels"],
                "href": f"/models/{model.id}",
            }

        return mappers.job_out(ctx.jobs.submit(req.id, work, done))

    def job(self, job_id: str) -> s.JobOut:
        job = self.context.jobs.get(job_id)
        if job is None:
            raise NotFound(
                f"unknown job {job_id!r} (jobs are kept for the {JobManager.KEEP} "
                "most recent trainings)"
            )
        return mappers.job_out(job)

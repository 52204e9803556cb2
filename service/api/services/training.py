"""Training: queue a job that trains and stores a model, and report on jobs."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

from service.api import mappers
from service.api import schemas as s
from service.api.problems import Conflict, InvalidInput, NotFound
from service.api.services.context import ADVISOR_WAIT, ServiceContext
from service.api.services.jobs import JobManager
from service.domain import LEVELS
from service.models import Track, eligible
from service.store import Job
from service.training import TrainingOptions, train, trainable_levels
from service.worlds import World


def options_of(
    req: s.TrainRequest, world: World, levels: list[str] | None = None
) -> TrainingOptions:
    """What a training request asks to train in ``world`` (at ``levels``, default: the
    request's)."""
    return TrainingOptions(
        world=world,
        model_id=req.id,
        levels=levels or list(req.levels or LEVELS),
        description=req.description,
        method=req.method,
        contact_events=req.contact_events,
        learn_mln=req.learn_mln,
    )


class TrainingService:
    def __init__(self, context: ServiceContext) -> None:
        self.context = context

    def submit(self, req: s.TrainRequest, done: Callable[[], None] = lambda: None) -> s.JobOut:
        """Queue a training job; ``done`` is called when it has ended (the request's
        admission is held until then, since the job holds its demonstrations)."""
        ctx = self.context
        levels = self.prepare(req)

        def work(job: Job) -> dict[str, Any]:
            return self.train(req, levels, lambda message: ctx.jobs.report(job, message), job=job)

        # what any replica runs the job from, when the store's jobs are leased (run())
        spec = {"request": req.model_dump(mode="json"), "levels": levels}
        # Checked again with the job recorded under the store's lock, which every worker's
        # submissions take: of concurrent requests for one new model, exactly one is queued.
        with ctx.store.exclusive():
            self._vacant(req)
            job = ctx.jobs.submit(req.id, work, done, spec)
        return mappers.job_out(job)

    def run(self, job: Job, spec: dict[str, Any]) -> dict[str, Any]:
        """Run a job claimed from the store (queued by any replica's :meth:`submit`)."""
        req = s.TrainRequest.model_validate(spec["request"])
        return self.train(
            req, spec["levels"], lambda message: self.context.jobs.report(job, message), job=job
        )

    def _vacant(
        self,
        req: s.TrainRequest,
        remedy: str = 'send "replace": true to replace it, or DELETE /models/{id} first',
    ) -> None:
        """409 when the model exists (unless replaced) or a job will store it."""
        ctx = self.context
        if ctx.store.get(req.id) is not None and not req.replace:
            raise Conflict(f"model {req.id!r} already exists; {remedy}")
        busy = ctx.jobs.active(req.id)
        if busy is not None:
            raise Conflict(f"model {req.id!r} is already being trained by job {busy.id}")

    def prepare(
        self,
        req: s.TrainRequest,
        remedy: str = 'send "replace": true to replace it, or DELETE /models/{id} first',
    ) -> list[str]:
        """Check a training request (``POST /models`` and ``affirl train`` alike) before any
        work: its id, the limits, the levels its demonstrations can train and their object
        types. Returns those levels; raises the problem that says what is wrong. ``remedy``
        says how the caller replaces a stored model."""
        ctx = self.context
        if req.id in ctx.sample_models:
            raise Conflict(
                f"the id {req.id!r} is reserved for the model trained from "
                f"{ctx.sample_models[req.id]}; choose another id"
            )
        self._vacant(req, remedy)
        for i, demo in enumerate(req.demonstrations):
            ctx.checks.limits(demo, f"demonstrations[{i}]")
        world = ctx.served_world(req.world)
        for i, demo in enumerate(req.demonstrations):
            ctx.checks.in_world(demo, world, ("body", "demonstrations", i))
        try:
            usable = trainable_levels(req.demonstrations, options_of(req, world))
        except ValueError as exc:
            raise InvalidInput(str(exc)) from None
        if not world.has_learned_rules:
            below = [lv for lv in usable if lv != "symbolic"]
            if below and req.levels:
                raise InvalidInput(
                    f"levels: the {world.name} world has no learned MLNs, so its models read "
                    'labels only: ask for "levels": ["symbolic"] (or learn its MLNs: affirl '
                    "learn-mln, docs/worlds.md)"
                )
            usable = [lv for lv in usable if lv == "symbolic"] or usable
        if world != ctx.world:
            return usable
        # the Advisor gives the objects' O-PrO classes at every level
        ctx.checks.advisor_up()
        for i, demo in enumerate(req.demonstrations):
            if any(eligible(demo, lv) for lv in usable):
                ctx.checks.object_types(demo, f"demonstrations[{i}]")
        return usable

    def train(
        self,
        req: s.TrainRequest,
        levels: list[str],
        progress: Callable[[str], None],
        *,
        track: Track | None = None,
        evaluate: bool = False,
        job: Job | None = None,
    ) -> dict[str, Any]:
        """Train the model ``req`` asks for at ``levels`` (as :meth:`prepare` returned them)
        with :func:`service.training.train`, store it, and return what a job reports as its
        result. ``evaluate`` also stores each level's cross-validated accuracy. The model of
        a ``job`` is stored only while this replica still holds the job."""
        ctx = self.context
        world = ctx.served_world(req.world)
        advisor = ctx.advisors[world.name]
        advisor.wait(ADVISOR_WAIT)
        options = replace(options_of(req, world, levels), evaluate=evaluate)
        model = train(req.demonstrations, advisor, options, progress, track)
        if job is not None and not ctx.jobs.holds(job):
            raise Conflict(
                f"job {job.id} was taken over by another replica while this one trained; "
                "that one stores the model"
            )
        entry = ctx.store.save(model)
        progress(f"stored as {entry.file}")
        result = {
            "model": model.id,
            "levels": sorted(model.recognizers),
            "intents": model.intents,
            # per level: the intents trained from how many demonstrations, those left out
            "trained": model.training["levels"],
            "href": f"/models/{model.id}",
        }
        if evaluate:
            result["evaluation"] = model.training["evaluation"]
        return result

    def job(self, job_id: str) -> s.JobOut:
        job = self.context.jobs.get(job_id)
        if job is None:
            raise NotFound(
                f"unknown job {job_id!r} (jobs are kept for the {JobManager.KEEP} "
                "most recent trainings)"
            )
        return mappers.job_out(job)

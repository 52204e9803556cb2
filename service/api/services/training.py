"""Training: queue a job that trains and stores a model, and report on jobs."""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from typing import Any

from service.api import mappers
from service.api import schemas as s
from service.api.jobs import Job, JobManager
from service.api.problems import Conflict, InvalidInput, NotFound
from service.api.services.context import ADVISOR_WAIT, DEFAULT_MODEL, ServiceContext
from service.demonstration import Demonstration
from service.domain import LEVELS
from service.episodes import FeatureSpace
from service.models import Track, eligible, train_model
from service.recognizer import IntentRecognizer
from service.runtime import work_folder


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
        levels = self.prepare(req)

        def work(job: Job) -> dict[str, Any]:
            return self.train(req, levels, lambda message: ctx.jobs.report(job, message))

        # Checked again with the job recorded under the store's lock, which every worker's
        # submissions take: of concurrent requests for one new model, exactly one is queued.
        with ctx.store.exclusive():
            self._vacant(req)
            job = ctx.jobs.submit(req.id, work, done)
        return mappers.job_out(job)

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
        if req.id == DEFAULT_MODEL:
            raise Conflict(
                "the id 'default' is reserved for the model trained from the bundled "
                "sample; choose another id"
            )
        self._vacant(req, remedy)
        for i, demo in enumerate(req.demonstrations):
            ctx.checks.limits(demo, f"demonstrations[{i}]")
        levels = list(req.levels) if req.levels else list(LEVELS)
        usable = [lv for lv in levels if any(eligible(d, lv) for d in req.demonstrations)]
        if not usable:
            raise InvalidInput(
                f"nothing to train at {', '.join(levels)}: the demonstrations need intent "
                "labels and segments (symbolic), relations (qualitative) or frames (metric)"
            )
        if req.learn_mln and set(usable) - {"symbolic"} and not _learnable(req.demonstrations):
            raise InvalidInput(
                "learn_mln: learning the MLNs needs demonstrations with labelled segments and "
                "per-frame relations, and these have none; train without it to use the "
                "service's MLNs"
            )
        # the Advisor gives the objects' O-PrO classes at every level
        ctx.checks.advisor_up()
        for i, demo in enumerate(req.demonstrations):
            if any(eligible(demo, lv) for lv in usable):
                ctx.checks.object_types(demo, f"demonstrations[{i}]")
        return usable

    def train(
        self,
        req: s.TrainRequest,
        levels: Sequence[str],
        progress: Callable[[str], None],
        *,
        track: Track | None = None,
        evaluate: bool = False,
    ) -> dict[str, Any]:
        """Train the model ``req`` asks for at ``levels`` (as :meth:`prepare` returned them),
        store it, and return what a job reports as its result. ``track`` wraps each level's
        demonstrations as they are read (a progress bar); ``evaluate`` also stores each
        level's cross-validated accuracy (:func:`cross_validation`). With ``req.learn_mln`` the
        MLNs are learned from the demonstrations' labelled segments first, infer the training
        trajectories below the symbolic level and are stored in the model, which is then
        recognised with them."""
        ctx = self.context
        ctx.advisor.wait(ADVISOR_WAIT)
        recognizer = self.recognizer_factory(req.method, req.contact_events)
        advisor, networks = ctx.advisor, None
        if req.learn_mln and any(level != "symbolic" for level in levels):
            networks = self._learn_networks(req.demonstrations, progress)
            advisor = ctx.networks_advisor(networks)[0]
        model = train_model(
            req.demonstrations,
            advisor,
            model_id=req.id,
            levels=levels,
            description=req.description,
            recognizer=recognizer,
            progress=progress,
            track=track,
        )
        if networks:
            model.networks = networks
            model.training["mln"] = {
                "learned_from": len(_learnable(req.demonstrations)),
                "sha256": {
                    name: hashlib.sha256(text.encode()).hexdigest()
                    for name, text in networks.items()
                },
            }
        if evaluate:
            model.training["evaluation"] = {
                level: cross_validation(
                    req.demonstrations, level, req.method, recognizer, progress, track is not None
                )
                for level in model.recognizers
            }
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

    def _learn_networks(
        self, demos: Sequence[Demonstration], progress: Callable[[str], None]
    ) -> dict[str, str]:
        """Both MLNs learned from ``demos``' labelled segments with relations (the texts of
        ``action.learned.mln`` and ``affordance.learned.mln``; :meth:`prepare` checked there
        are some)."""
        from service.advisor.mln.from_demonstrations import learn_apart  # serving needs none

        learnable = _learnable(demos)
        types = sorted({o.type for d in learnable for o in d.objects})
        properties = {t: self.context.advisor.object_knowledge(t)["mln_properties"] for t in types}
        progress(f"learning the MLNs from the labelled segments of {len(learnable)} demonstrations")
        with work_folder() as work:  # swept at the next start if this process is killed
            folder = work / "learned"
            learn_apart(learnable, properties, folder)
            return {
                name: (folder / f"{name}.learned.mln").read_text(encoding="utf-8")
                for name in ("action", "affordance")
            }

    def job(self, job_id: str) -> s.JobOut:
        job = self.context.jobs.get(job_id)
        if job is None:
            raise NotFound(
                f"unknown job {job_id!r} (jobs are kept for the {JobManager.KEEP} "
                "most recent trainings)"
            )
        return mappers.job_out(job)


def _learnable(demos: Sequence[Demonstration]) -> list[Demonstration]:
    """The demonstrations the MLNs learn from: labelled segments with per-frame relations."""
    return [d for d in demos if d.segments and d.relations]


def cross_validation(
    demos: Sequence[Demonstration],
    level: str,
    method: str,
    recognizer: Callable[[], IntentRecognizer],
    progress: Callable[[str], None],
    bars: bool,
) -> dict[str, Any]:
    """A level's accuracy under ``affirl evaluate``'s protocol: leave one subject out, or
    leave one demonstration out when the data has a single subject (and then says so)."""
    # imported here: the harness loads the ontology, which serving a model never needs
    from service.evaluation import evaluate
    from service.evaluation.options import EvaluationOptions

    try:
        result = evaluate(
            demos,
            EvaluationOptions(
                protocol="loso", level=level, method=method, recognizer=recognizer, progress=bars
            ),
        )
    except ValueError as exc:  # e.g. a single demonstration at this level
        progress(f"not cross-validated at the {level} level: {exc}")
        return {"requested": "loso", "protocol": None, "error": str(exc)}
    progress(
        f"cross-validated at the {level} level ({result.protocol}): "
        f"{result.accuracy:.1%} of {result.n} demonstrations"
    )
    return {
        "requested": "loso",
        "protocol": result.protocol,
        "method": method,
        "n": result.n,
        "skipped": result.skipped,
        "accuracy": result.accuracy,
        "baseline": {"name": result.baseline, "accuracy": result.baseline_accuracy},
        "folds": [{k: f[k] for k in ("test", "train", "n", "correct")} for f in result.folds],
        "notes": result.notes,
    }

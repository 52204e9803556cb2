"""Domain results -> the response schemas of :mod:`service.api.schemas`."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, TypeVar, get_args

import numpy as np

from service.api import schemas as s
from service.demonstration import Demonstration
from service.domain import (
    ActionAdvice,
    QDCBoundaries,
    SegmentSummary,
    StateAdvice,
    SymbolicTrajectory,
)
from service.episodes import FeatureSpace
from service.models import IntentModel
from service.recognizer import IntentRecognizer, Recognition
from service.store import Entry, Job, Listed
from service.worlds import World

_Name = TypeVar("_Name", bound=str)

LEVEL_NAMES: tuple[s.Level, ...] = get_args(s.Level)
METHOD_NAMES: tuple[s.Method, ...] = get_args(s.Method)


def _member(value: str, names: tuple[_Name, ...], what: str) -> _Name:
    """``value`` as the literal type of ``names`` (ValueError when it is none of them)."""
    for name in names:
        if name == value:
            return name
    raise ValueError(f"unknown {what} {value!r}; expected one of {', '.join(names)}")


def level_of(name: str) -> s.Level:
    """A level name of the domain code (a ``str``) as the API's :data:`schemas.Level`."""
    return _member(name, LEVEL_NAMES, "level")


def ms(seconds: float) -> float:
    return round(seconds * 1000.0, 3)


def plain(value: Any) -> Any:
    """numpy scalars and arrays, tuples and non-finite floats -> JSON-ready Python values."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


# -- /recognize ------------------------------------------------------------------------------
def ranked(
    ranking: Sequence[tuple[str, float]], ties: Sequence[Sequence[str]]
) -> list[s.RankedIntent]:
    """Competition ranking: intents tied with an earlier one share its rank."""
    group_of = {i: g for g in ties for i in g}
    out: list[s.RankedIntent] = []
    rank_of: dict[str, int] = {}
    for position, (intent, score) in enumerate(ranking, start=1):
        group = group_of.get(intent)
        rank = next((rank_of[o] for o in (group or ()) if o in rank_of), position)
        rank_of[intent] = rank
        out.append(s.RankedIntent(intent=intent, score=score, rank=rank))
    return out


def trajectory_out(trajectory: SymbolicTrajectory, open_end: bool = False) -> s.TrajectoryOut:
    """``open_end``: the last state is a stream's, still open (marked provisional)."""
    steps = []
    last = len(trajectory.steps) - 1
    for i, step in enumerate(trajectory.steps):
        steps.append(
            s.StepOut(
                start=step.start,
                end=step.end,
                action=step.action,
                affordances=dict(step.affordances),
                source=step.source,
                action_marginals=step.action_marginals,
                affordance_marginals=step.affordance_marginals,
                summary={o: vars(v) for o, v in step.summary.objects.items()}
                if step.summary
                else None,
                provisional=open_end and i == last,
            )
        )
    return s.TrajectoryOut(
        demonstration_id=trajectory.demonstration_id,
        level=trajectory.level,
        objects=dict(trajectory.objects),
        untouched=list(trajectory.untouched),
        steps=steps,
    )


def recognize_response(
    demo: Demonstration,
    model: IntentModel,
    level: str,
    model_level: str,
    recognition: Recognition,
    timing: s.Timing,
    open_end: bool = False,
) -> s.RecognizeResponse:
    ranking = recognition.ranking
    return s.RecognizeResponse(
        demonstration_id=demo.id,
        model=model.id,
        method=_member(ranking.method, METHOD_NAMES, "method"),
        level=level_of(level),
        model_level=level_of(model_level),
        intent=recognition.intent,
        best=list(ranking.best),
        confidence=recognition.confidence,
        decided=recognition.decided,
        undecided=recognition.undecided,
        none_of_these=recognition.none_of_these,
        ranking=ranked(ranking.ranked, ranking.ties),
        ties=[list(t) for t in ranking.ties],
        drivers=[
            s.Driver(feature=f, affordance=FeatureSpace().affordance_of(f), contribution=c)
            for f, c in ranking.drivers
        ],
        key_object=recognition.key_object,
        reward_weights=recognition.reward_weights,
        trajectory=trajectory_out(recognition.trajectory, open_end),
        details=plain(ranking.details),
        labelled_intent=demo.intent,
        warnings=[str(r) for r in demo.repairs],
        timing=timing,
    )


# -- /samples --------------------------------------------------------------------------------
def sample_summary(demo: Demonstration, size: int, world: World, model: str) -> s.SampleSummary:
    span = demo.frame_span()
    if span is None:  # labelled segments only: they are in time order
        segments = demo.segments or []
        span = (segments[0].start, segments[-1].end)
    return s.SampleSummary(
        id=demo.id,
        intent=demo.intent,
        subject=demo.subject,
        levels=[level_of(lv) for lv in demo.levels],
        objects=list(demo.objects),
        first_frame=span[0],
        last_frame=span[1],
        bytes=size,
        world=world.name,
        model=model,
    )


# -- /advice ---------------------------------------------------------------------------------
def boundaries_out(boundaries: QDCBoundaries) -> s.Boundaries:
    return s.Boundaries(
        unit=boundaries.unit, touch=boundaries.touch, near=boundaries.near, medium=boundaries.medium
    )


def state_advice_out(
    units: Mapping[str, StateAdvice], vocabulary: Sequence[str]
) -> s.StateAdviceResponse:
    return s.StateAdviceResponse(
        vocabulary=list(vocabulary),
        units={u: boundaries_out(a.boundaries) for u, a in units.items()},
    )


def action_advice_out(
    advice: ActionAdvice, summary: SegmentSummary, context: s.AdviceContext
) -> s.ActionAdviceResponse:
    return s.ActionAdviceResponse(
        action=advice.action,
        action_marginals=advice.action_marginals,
        affordances=advice.activated(),
        affordance_marginals=advice.affordance_marginals,
        segment={"start": summary.start, "end": summary.end},
        context=context,
        summary={o: vars(v) for o, v in summary.objects.items()},
        seconds=advice.seconds,
        cached=advice.cached,
    )


# -- /models and /jobs -----------------------------------------------------------------------
def weights_by_feature(recognizer: IntentRecognizer) -> dict[str, dict[str, float]]:
    """intent -> feature -> reward weight."""
    names = list(recognizer.feature_names_)
    return {i: dict(zip(names, w.tolist(), strict=True)) for i, w in recognizer.weights_.items()}


def model_list(listing: Sequence[Listed], default: str) -> s.ModelList:
    out = []
    for item in listing:
        stored = s.StoredInfo(**item.entry.as_dict())
        m = item.model
        if m is None:
            out.append(
                s.ModelSummary(
                    id=item.id, available=False, error=item.error, world=None, stored=stored
                )
            )
        else:
            out.append(
                s.ModelSummary(
                    id=m.id,
                    available=True,
                    error=None,
                    description=m.description,
                    created=m.created,
                    intents=m.intents,
                    levels=sorted(m.recognizers),
                    world=m.world.name,
                    stored=stored,
                )
            )
    return s.ModelList(models=out, default=default)


def model_detail(m: IntentModel, entry: Entry | None) -> s.ModelDetail:
    levels = {}
    for lv, rec in m.recognizers.items():
        levels[lv] = s.LevelDetail(
            method=rec.method,
            beta=rec.beta,
            gamma=rec.gamma,
            feature_names=list(rec.feature_names_),
            weights=weights_by_feature(rec),
            training=plain(rec.training_summary_),
        )
    return s.ModelDetail(
        id=m.id,
        description=m.description,
        created=m.created,
        intents=m.intents,
        world=m.world.name,
        levels=levels,
        training=plain(m.training),
        stored=s.StoredInfo(**entry.as_dict()) if entry else None,
    )


def job_out(job: Job) -> s.JobOut:
    return s.JobOut(
        id=job.id,
        kind="train",
        model=job.model,
        state=job.state,
        progress=list(job.progress),
        created=job.created,
        started=job.started,
        finished=job.finished,
        error=job.error,
        result=job.result,
        replica=job.replica or None,
        attempts=job.attempts,
    )

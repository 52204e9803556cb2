"""The Advisor's advices over HTTP (state, action, reward, intent) and its ontology."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, TypeVar

import numpy as np
from pydantic import ValidationError

from irl.camdp import CAMDP, EXIT
from service.api import mappers
from service.api import schemas as s
from service.api.problems import InvalidInput, Loc, invalid_from, unknown
from service.api.services.context import ServiceContext
from service.api.services.models import ModelService
from service.demonstration import Demonstration, MetricFrame, RelationFrame
from service.domain import LEVELS, ObjectSummary, SegmentSummary, SymbolicTrajectory
from service.episodes import FeatureSpace, build_episodes, fit_layout
from service.scae.engine import SCAE
from service.scae.summary import RelationTracks, span_summaries
from service.vocabulary import QDC

# A segment's frames are relations or metric frames, and the frame before it is the same kind.
FrameT = TypeVar("FrameT", RelationFrame, MetricFrame)


class AdviceService:
    def __init__(self, context: ServiceContext, models: ModelService) -> None:
        self.context = context
        self.models = models

    def _advice_demo(
        self,
        objects: Mapping[str, str],
        parts: Mapping[str, Any],
        moved: tuple[Loc, Loc] | None = None,
    ) -> Demonstration:
        """The request's objects and frames as a demonstration, for its consistency checks
        (pair entities, increasing frame numbers); ``moved`` places the faults found in a
        part at the request's field (see field_errors)."""
        checks = self.context.checks
        for part, items in parts.items():
            if isinstance(items, list):
                checks.frame_count(len(items), part, part)
        try:
            return Demonstration.model_validate(
                {
                    "id": "advice",
                    "objects": [{"id": o, "type": t} for o, t in objects.items()],
                    **parts,
                }
            )
        except ValidationError as exc:
            raise invalid_from(exc, move=moved) from None

    def _window(
        self,
        objects: Mapping[str, str],
        part: str,
        frames: Sequence[FrameT],
        before: FrameT | None,
        field: str,
        units: str,
    ) -> list[FrameT]:
        """A segment's checked frames (its ``part``, relations or metric frames) with the
        frame before it first, when the request gives one (in ``field``)."""
        self._advice_demo(objects, {part: list(frames), "units": units})
        if before is None:
            return list(frames)
        self._advice_demo(
            objects, {part: [before], "units": units}, (("body", part, 0), ("body", field))
        )
        if before.frame >= frames[0].frame:
            raise InvalidInput(
                f"{field}.frame: {before.frame} is not before the segment's first frame "
                f"({frames[0].frame})"
            )
        window = [before]
        window.extend(frames)
        return window

    def _segment_summary(
        self, req: s.ActionAdviceRequest, objects: Mapping[str, str]
    ) -> tuple[SegmentSummary, int | None]:
        """The segment's summary as SCAE summarises each state (span_summaries: over the
        segment's frames, the frame before it the "before" of its changes), and the number
        of that frame (None when the request gives none)."""
        ids = list(objects)
        before: RelationFrame | MetricFrame | None
        if req.relations is not None:
            segment = [r.frame for r in req.relations]
            before = req.previous_relations
            relations = self._window(
                objects, "relations", req.relations, before, "previous_relations", req.units
            )
        else:
            segment = [f.frame for f in req.frames or []]
            before = req.previous_frame
            frames = self._window(
                objects, "frames", req.frames or [], before, "previous_frame", req.units
            )
            relations = self.context.scae.abstract(frames, ids, req.units)
        tracks = RelationTracks.from_relations(relations, ids)
        (summary,) = span_summaries(tracks, [(segment[0], segment[-1])])
        assert summary is not None, "the span holds the segment's own frames"
        return summary, None if before is None else before.frame

    # -- /advice/action ----------------------------------------------------------------------
    def action_advice(self, req: s.ActionAdviceRequest) -> s.ActionAdviceResponse:
        ctx = self.context
        previous = req.previous_action
        world = self.context.world
        if previous is not None:
            if fault := world.action_fault(previous):
                raise InvalidInput(f"previous_action: {fault}")
            previous = world.normalise_action(previous)
        objects = self.context.checks.request_objects(req.objects)
        if req.summary is not None:
            if set(req.summary.objects) != set(objects):
                raise InvalidInput(
                    f"summary.objects must summarise exactly the objects ({', '.join(objects)})"
                )
            if req.summary.end < req.summary.start:
                raise InvalidInput("summary: end is before start")
            summary = SegmentSummary(
                req.summary.start,
                req.summary.end,
                {o: ObjectSummary(**req.summary.objects[o].model_dump()) for o in objects},
            )
            before = None
        else:
            summary, before = self._segment_summary(req, objects)
        advice = ctx.advisor.action_advice(objects, summary, previous)
        context = s.AdviceContext(previous_frame=before, previous_action=previous)
        return mappers.action_advice_out(advice, summary, context)

    # -- /advice/state -----------------------------------------------------------------------
    def state_advice(self) -> s.StateAdviceResponse:
        units = self.context.advisor.state_units()
        vocabulary = list(next(iter(units.values())).vocabulary) if units else list(QDC)
        return mappers.state_advice_out(units, vocabulary)

    def state(self, req: s.StateRequest) -> s.StateResponse:
        demo = self._advice_demo(
            self.context.checks.request_objects(req.objects),
            {"frames": list(req.frames), "units": req.units},
        )
        relations = self.context.scae.abstract(demo.frames or [], demo.object_ids, req.units)
        boundaries = self.context.advisor.state_advice(req.units).boundaries
        spans = SCAE(min_duration=req.min_duration).segment(demo, relations)
        return s.StateResponse(
            units=req.units,
            boundaries=mappers.boundaries_out(boundaries),
            relations=relations,
            segments=[s.Span(start=a, end=b) for a, b in spans],
        )

    # -- /advice/reward ----------------------------------------------------------------------
    def reward_advice(self, req: s.RewardAdviceRequest) -> s.RewardAdviceResponse:
        ctx = self.context
        if req.episode is not None:
            return self._reward_from_episode(req.episode, req.unsought)
        demos = list(req.demonstrations or [])
        intents = sorted({d.intent for d in demos if d.intent})
        if len(intents) > 1:
            raise InvalidInput(
                f"the reward advice is for demonstrations of one intent; these "
                f"are labelled {', '.join(intents)}"
            )
        trajectories: list[SymbolicTrajectory] = []
        for i, demo in enumerate(demos):
            where = f"demonstrations[{i}]"
            ctx.checks.limits(demo, where)
            demo = ctx.checks.in_world(demo, ctx.world, ("body", "demonstrations", i))
            level = req.level or SCAE.best_level(demo)
            if level != "symbolic":
                ctx.checks.object_types(demo, where)
            trajectories.append(ctx.scae.trajectory(demo.observed_at(level), level))
        space, keys = fit_layout(trajectories, FeatureSpace(world=ctx.world))
        episodes = build_episodes(trajectories, space, keys=keys)
        walks = [d for d in episodes.demos if d]
        if not walks:
            raise InvalidInput("no demonstration gave a trajectory with steps")
        w0 = ctx.advisor.reward_advice(episodes.mdp, walks[0], req.unsought)
        return s.RewardAdviceResponse(
            weights=dict(zip(space.names, w0.tolist(), strict=True)),
            demonstrations=len(demos),
            steps=len(walks[0]),
        )

    def _reward_from_episode(self, episode: s.Episode, unsought: float) -> s.RewardAdviceResponse:
        n_features = len(episode.feature_names)
        if len(set(episode.feature_names)) != n_features:
            raise InvalidInput("episode.feature_names has duplicates")
        self.context.checks.frame_count(len(episode.steps), "episode.steps", "steps")
        n_actions = len(episode.steps[0].features)
        for t, step in enumerate(episode.steps):
            if len(step.features) != n_actions:
                raise InvalidInput(
                    f"episode.steps[{t}].features has {len(step.features)} "
                    f"actions; steps[0] has {n_actions}"
                )
            if step.action >= n_actions:
                raise InvalidInput(
                    f"episode.steps[{t}].action {step.action} is not one of the {n_actions} actions"
                )
            bad = next((a for a, row in enumerate(step.features) if len(row) != n_features), None)
            if bad is not None:
                raise InvalidInput(
                    f"episode.steps[{t}].features[{bad}] does not have one value "
                    f"per feature ({n_features})"
                )
        # The steps' states, each once per step, form a CA-MDP just large enough for the
        # advice, which reads only the features of the trajectory's states (and their names,
        # to send them on to a remote Advisor).
        n_steps = len(episode.steps)
        mdp = CAMDP(
            states=tuple(range(n_steps)),
            actions=tuple(map(str, range(n_actions))),
            next_state=np.full((n_steps, n_actions), EXIT),
            features=np.array([step.features for step in episode.steps], dtype=float),
            feature_names=tuple(episode.feature_names),
            gamma=0.0,
        )
        walk = [(t, step.action) for t, step in enumerate(episode.steps)]
        w0 = self.context.advisor.reward_advice(mdp, walk, unsought)
        return s.RewardAdviceResponse(
            weights=dict(zip(episode.feature_names, w0.tolist(), strict=True)),
            demonstrations=1,
            steps=len(walk),
        )

    # -- /advice/intent ----------------------------------------------------------------------
    def intent_advice_for(self, model_id: str, level: str | None) -> s.IntentAdviceResponse:
        m = self.models.get(model_id, "model")
        if level is not None and level not in m.recognizers:
            raise unknown(f"level of model {m.id!r}", level, m.recognizers, "level")
        levels = [level] if level else [lv for lv in LEVELS if lv in m.recognizers]
        advisor = self.context.advisor
        out = {
            lv: s.IntentAdviceOut(
                **advisor.intent_advice(
                    m.recognizers[lv].weights_, m.recognizers[lv].feature_names_
                )
            )
            for lv in levels
        }
        return s.IntentAdviceResponse(model=m.id, levels=out)

    def intent_advice(self, req: s.IntentAdviceRequest) -> s.IntentAdviceOut:
        if len(set(req.criteria)) != len(req.criteria):
            raise InvalidInput("criteria has duplicates")
        weights = {i: np.asarray(w, dtype=float) for i, w in req.weights.items()}
        return s.IntentAdviceOut(**self.context.advisor.intent_advice(weights, req.criteria))

    # -- /ontology ---------------------------------------------------------------------------
    def object_types(self) -> s.ObjectTypes:
        advisor = self.context.advisor
        status = advisor.status()
        reasoned = bool(status.get("ontology", {}).get("reasoned", status.get("ready")))
        return s.ObjectTypes(types=advisor.object_types(), reasoned=reasoned)

    def object_knowledge(self, object_type: str) -> s.ObjectKnowledgeOut:
        return s.ObjectKnowledgeOut(**self.context.advisor.object_knowledge(object_type))

"""The Symbolic Conceptual Abstraction Engine (paper section 3.1.1 and 5.2.2).

SCAE turns a demonstration into a symbolic trajectory: metric frames become QDC relations
(with the Advisor's State advice), relations become symbolic states (maximal runs of
unchanged hand-object and object-object relations, over the objects the activity handles:
one standing by is no part of it), and each state gets its base action and
activated affordances, from the labels at the symbolic level or from the Advisor's Action
advice otherwise. SCAE never talks to pracmln or the ontology directly.
"""

from __future__ import annotations

from collections.abc import Hashable, MutableMapping, Sequence
from typing import cast

from service.demonstration import Demonstration, MetricFrame, RelationFrame
from service.domain import (
    LEVELS,
    Advisor,
    Level,
    SegmentSummary,
    SymbolicStep,
    SymbolicTrajectory,
)
from service.scae.qdc import abstract_frames
from service.scae.summary import RelationTracks, segment_spans, span_summaries

DEFAULT_MIN_DURATION = 10  # frames (a third of a second at CAD-120's 30 Hz)


class LevelUnavailable(ValueError):
    """The demonstration lacks the part the requested level needs."""


class SCAE:
    """Demonstrations -> symbolic trajectories. Without an Advisor only the symbolic level
    (labels) is available."""

    def __init__(
        self, advisor: Advisor | None = None, *, min_duration: int = DEFAULT_MIN_DURATION
    ) -> None:
        if min_duration < 1:
            raise ValueError("min_duration must be at least 1 frame")
        self.advisor = advisor
        self.min_duration = min_duration

    @staticmethod
    def best_level(demo: Demonstration) -> Level:
        """The most abstract level the demonstration carries."""
        if demo.segments:
            return "symbolic"
        return "qualitative" if demo.relations else "metric"

    def relations(self, demo: Demonstration, level: str = "qualitative") -> list[RelationFrame]:
        """Per-frame QDC relations: the demonstration's own (``qualitative``) or abstracted
        from its metric frames with the State advice's boundaries (``metric``)."""
        if level == "qualitative":
            if not demo.relations:
                raise LevelUnavailable(f"demonstration {demo.id!r} has no per-frame relations")
            return list(demo.relations)
        if level == "metric":
            if not demo.frames:
                raise LevelUnavailable(f"demonstration {demo.id!r} has no metric frames")
            return self.abstract(demo.frames, demo.object_ids, demo.units)
        raise ValueError(f"unknown level {level!r}; use symbolic, qualitative or metric")

    def abstract(
        self, frames: Sequence[MetricFrame], object_ids: Sequence[str], units: str
    ) -> list[RelationFrame]:
        """Metric frames (in ``units``) as per-frame QDC relations, with the boundaries of
        the Advisor's State advice; a frame's relations depend on that frame only."""
        if self.advisor is None:
            raise LevelUnavailable("abstracting metric frames needs the Advisor's State advice")
        boundaries = self.advisor.state_advice(units).boundaries
        return abstract_frames(frames, object_ids, boundaries)

    def segment(self, demo: Demonstration, relations: list[RelationFrame]) -> list[tuple[int, int]]:
        """The symbolic states (frame spans) of a relation stream."""
        return segment_spans(self._handled(demo, relations), self.min_duration)

    def states(
        self, demo: Demonstration, relations: list[RelationFrame]
    ) -> tuple[dict[str, str], list[SegmentSummary]]:
        """The objects the activity handles (id -> type) and the summaries of the symbolic
        states over them, as recognition asks the Advisor about them."""
        return self._states(demo, RelationTracks.from_relations(relations, demo.object_ids))

    def _states(
        self, demo: Demonstration, tracks: RelationTracks
    ) -> tuple[dict[str, str], list[SegmentSummary]]:
        objects, _, summaries = self._windows(demo, tracks.handled(self.min_duration), None)
        return objects, [s for s in summaries if s is not None]

    def windows(
        self,
        demo: Demonstration,
        relations: list[RelationFrame],
        spans: list[tuple[int, int]] | None = None,
    ) -> tuple[dict[str, str], list[tuple[int, int]], list[SegmentSummary | None]]:
        """How windows of frames become summaries, for every caller (recognition, learning
        the MLN): the objects the activity handles (id -> type), the frame spans (default:
        SCAE's symbolic states) and each span's summary over those objects, read against
        the frame before it (None for a span without relation frames)."""
        return self._windows(demo, self._handled(demo, relations), spans)

    def _windows(
        self, demo: Demonstration, tracks: RelationTracks, spans: list[tuple[int, int]] | None
    ) -> tuple[dict[str, str], list[tuple[int, int]], list[SegmentSummary | None]]:
        spans = segment_spans(tracks, self.min_duration) if spans is None else spans
        objects = {o: demo.object_types[o] for o in tracks.objects}
        return objects, spans, span_summaries(tracks, spans)

    def _handled(self, demo: Demonstration, relations: list[RelationFrame]) -> RelationTracks:
        """The relation tracks of the objects the activity handles (RelationTracks.handled)."""
        tracks = RelationTracks.from_relations(relations, demo.object_ids)
        return tracks.handled(self.min_duration)

    def trajectory(self, demo: Demonstration, level: str | None = None) -> SymbolicTrajectory:
        """The symbolic trajectory of ``demo`` at ``level`` (default: the best it has).

        ``symbolic`` uses the labelled segments only; ``qualitative`` uses only the per-frame
        relations; ``metric`` only the frames. Below the symbolic level no label is read.
        """
        chosen = level or self.best_level(demo)
        if chosen not in LEVELS:
            raise ValueError(f"unknown level {chosen!r}; use one of {', '.join(LEVELS)}")
        level = cast(Level, chosen)
        if level == "symbolic":
            if not demo.segments:
                raise LevelUnavailable(f"demonstration {demo.id!r} has no labelled segments")
            steps = tuple(
                SymbolicStep(s.start, s.end, s.action, dict(s.affordances), "label")
                for s in demo.segments
            )
            return SymbolicTrajectory(
                demo.id,
                level,
                demo.object_types,
                steps,
                demo.intent,
                classes=self._classes(demo.object_types),
            )
        relations = self.relations(demo, level)
        return self.trajectory_of_tracks(
            demo, level, RelationTracks.from_relations(relations, demo.object_ids)
        )

    def trajectory_of_tracks(
        self,
        demo: Demonstration,
        level: Level,
        tracks: RelationTracks,
        advised: MutableMapping[Hashable, SymbolicStep] | None = None,
    ) -> SymbolicTrajectory:
        """The trajectory below the symbolic level from the relation tracks of ``demo``'s
        objects. ``advised`` keeps the steps inferred for earlier, shorter versions of the
        same tracks (a stream's before its last chunk), by the query that gave them: a state
        with the same frames, summary, objects and previous action keeps its Action advice,
        so only the open end is asked again."""
        if self.advisor is None:
            raise LevelUnavailable("below the symbolic level SCAE needs an Advisor")
        objects, summaries = self._states(demo, tracks)
        if tracks.held_objects(self.min_duration):
            untouched = tuple(o for o in demo.object_ids if o not in objects)
        else:
            # no hand handles anything: the states are over every object (there is no other
            # choice) and every one is untouched, which the recognizer reads as no evidence
            untouched = tuple(demo.object_ids)
        return SymbolicTrajectory(
            demo.id,
            level,
            objects,
            self._infer_steps(objects, summaries, {} if advised is None else advised),
            demo.intent,
            untouched,
            self._classes(objects),
        )

    def _classes(self, objects: dict[str, str]) -> dict[str, str]:
        """Each object's use, from what O-PrO says its type offers (none without an
        Advisor)."""
        if self.advisor is None:
            return {}
        return {o: self.advisor.object_use(t) for o, t in objects.items()}

    def _infer_steps(
        self,
        objects: dict[str, str],
        summaries: list[SegmentSummary],
        advised: MutableMapping[Hashable, SymbolicStep],
    ) -> tuple[SymbolicStep, ...]:
        assert self.advisor is not None, "inference needs the Advisor (trajectory checks)"
        steps: list[SymbolicStep] = []
        previous: str | None = None
        handled = tuple(sorted(objects.items()))
        for summary in summaries:
            query = (handled, summary.start, summary.end, summary.key(), previous)
            step = advised.get(query)
            if step is None:
                advice = self.advisor.action_advice(objects, summary, previous)
                step = advised[query] = SymbolicStep(
                    summary.start,
                    summary.end,
                    advice.action,
                    advice.activated(),
                    "inference",
                    summary,
                    advice.action_marginals,
                    advice.affordance_marginals,
                )
            steps.append(step)
            previous = step.action
        return tuple(steps)

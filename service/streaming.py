"""Recognition that follows a demonstration as it arrives, chunk by chunk.

A :class:`StreamFollower` keeps what the chunks so far made: SCAE's relation tracks (a chunk's
frames are appended; metric frames are abstracted as they come, a frame's relations depend on
that frame only) or, at the symbolic level, the labelled segments (an action segmenter's, each
whole when it comes); the trajectory (a state whose summary and previous action did not change
keeps its Action advice: only the open end is asked again) and the last ranking (a chunk that
changes no step's action, affordances or summary changes no feature, so the ranking stands).
Until a chunk says the demonstration has ended, its end is only where observing has got to,
no choice of the demonstrator's (``SymbolicTrajectory.complete``); once ended, its ranking is
that of :meth:`IntentModel.recognize` on the whole demonstration.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable, Sequence

from service.demonstration import (
    LEVEL_PARTS,
    Demonstration,
    MetricFrame,
    RelationFrame,
    Repair,
    Segment,
    resolve_boundary_glitches,
)
from service.domain import Level, SymbolicStep, SymbolicTrajectory
from service.models import IntentModel
from service.recognizer import DECIDE_AT, Recognition
from service.scae.engine import SCAE
from service.scae.summary import RelationTracks

# What a chunk carries: the frames of a level below the symbolic one, or labelled segments.
Item = Segment | RelationFrame | MetricFrame


def first_frame(items: Sequence[Item]) -> int:
    """The number of the first frame ``items`` (a chunk's, not empty) are about."""
    first = items[0]
    return first.start if isinstance(first, Segment) else first.frame


class StreamFollower:
    """One demonstration followed as it arrives at ``level`` (symbolic: chunks of labelled
    segments; qualitative: of per-frame relations; metric: of skeleton and object frames).
    ``header`` is the demonstration without its chunks: its id, objects and units."""

    def __init__(self, header: Demonstration, level: Level, scae: SCAE) -> None:
        self.header = header
        self.level = level
        self.scae = scae
        self._tracks: RelationTracks | None = None
        self._segments: list[Segment] = []
        self._repairs: list[Repair] = []
        self._trajectory: SymbolicTrajectory | None = None
        self._advised: dict[Hashable, SymbolicStep] = {}
        self._ranked: tuple[Hashable, Recognition] | None = None

    @property
    def part(self) -> str:
        """The demonstration/v1 field this stream's chunks carry."""
        return LEVEL_PARTS[self.level]

    @property
    def unit(self) -> str:
        """What the stream counts: segments at the symbolic level, frames below it."""
        return "segments" if self.level == "symbolic" else "frames"

    @property
    def open_end(self) -> bool:
        """Whether a later chunk may still change the last state: below the symbolic level
        until the end (later frames may extend or cut it); never at the symbolic level,
        where a segment comes whole."""
        return not self.ended and self.level != "symbolic"

    @property
    def repairs(self) -> tuple[Repair, ...]:
        """What was changed in the stream's segments to resolve CAD-120's boundary glitch, as
        /recognize changes the whole demonstration (numbered as there)."""
        return tuple(self._repairs)

    def resolved(self, segments: Sequence[Segment]) -> tuple[list[Segment], list[Repair]]:
        """A chunk's ``segments``, the next after the stream's, with the boundary glitches
        resolved as validating the whole demonstration resolves them (across the chunk's
        first boundary too), and the repairs made, at their place in the whole."""
        seen = len(self._segments)
        resolved, repairs = resolve_boundary_glitches([*self._segments, *segments])
        return resolved[seen:], repairs

    @property
    def ended(self) -> bool:
        """Whether the demonstration has ended (a chunk said so): the stream is complete."""
        return self._trajectory is not None and self._trajectory.complete

    def extend(
        self, chunk: Demonstration | None, end: bool = False, repairs: Sequence[Repair] = ()
    ) -> None:
        """Append a chunk: ``header`` with the next frames (segments) in :attr:`part`
        (validated, following :attr:`last_frame` and, for segments, :meth:`resolved`, whose
        ``repairs`` they come with; the caller checks all three). ``end``: the demonstration
        ends with this chunk (which may have nothing else): its end is then the
        demonstrator's stopping, a choice the ranking weighs as /recognize does; until then
        it is only where observing has got to."""
        if self.level == "symbolic":
            self._extend_segments(list(chunk.segments or []) if chunk else [], end, repairs)
            return
        relations = self._relations(chunk) if chunk is not None else []
        if not relations:
            self._end(end)
            return
        chunk_tracks = RelationTracks.from_relations(relations, self.header.object_ids)
        tracks = chunk_tracks if self._tracks is None else self._tracks.extended(chunk_tracks)
        # the Advisor may time out: nothing changes until the whole chunk is taken in
        trajectory = self.scae.trajectory_of_tracks(self.header, self.level, tracks, self._advised)
        self._tracks = tracks
        self._trajectory = dataclasses.replace(trajectory, complete=end)

    def _extend_segments(
        self, segments: list[Segment], end: bool, repairs: Sequence[Repair]
    ) -> None:
        if not segments:
            self._end(end)
            return
        so_far = [*self._segments, *segments]
        # the trajectory /recognize makes of the whole demonstration's segments, so far
        trajectory = self.scae.trajectory(
            self.header.model_copy(update={"segments": so_far}), "symbolic"
        )
        self._segments = so_far
        self._repairs += repairs
        self._trajectory = dataclasses.replace(trajectory, complete=end)

    def _end(self, end: bool) -> None:
        if end and self._trajectory is not None:
            self._trajectory = dataclasses.replace(self._trajectory, complete=True)

    @property
    def frames_seen(self) -> int:
        """The frames taken (relations or metric frames); at the symbolic level the
        segments, each counted as one (as a demonstration's count against AFFIRL_MAX_FRAMES)."""
        if self.level == "symbolic":
            return len(self._segments)
        return 0 if self._tracks is None else len(self._tracks.frames)

    @property
    def last_frame(self) -> int | None:
        """The last frame taken: at the symbolic level, the last segment's end."""
        if self.level == "symbolic":
            return self._segments[-1].end if self._segments else None
        return None if self._tracks is None else int(self._tracks.frames[-1])

    def _relations(self, chunk: Demonstration) -> list[RelationFrame]:
        if self.level == "qualitative":
            return list(chunk.relations or [])
        return self.scae.abstract(chunk.frames or [], self.header.object_ids, self.header.units)

    @property
    def trajectory(self) -> SymbolicTrajectory | None:
        """The trajectory of the frames (segments) so far (None before the first); until the
        stream has ended, below the symbolic level, its last state is still open: later
        frames may extend it or cut it."""
        return self._trajectory

    def rank(
        self, model: IntentModel, model_level: str, method: str, decide_at: float = DECIDE_AT
    ) -> Recognition | None:
        """The ranking of the frames (segments) so far (None before the first) by
        ``model``'s recognizer of ``model_level``."""
        trajectory = self._trajectory
        if trajectory is None:
            return None
        key = (id(model), model_level, method, decide_at, _ranking_key(trajectory))
        if self._ranked is not None and self._ranked[0] == key:
            return dataclasses.replace(self._ranked[1], trajectory=trajectory)
        recognition = model.rank(trajectory, model_level, method=method, decide_at=decide_at)
        self._ranked = (key, recognition)
        return recognition


def _ranking_key(trajectory: SymbolicTrajectory) -> Hashable:
    """What the ranking of a trajectory depends on: everything but the frame numbers."""

    def marginals(table: dict | None) -> Hashable:
        if table is None:
            return None
        return tuple(
            sorted((k, marginals(v) if isinstance(v, dict) else v) for k, v in table.items())
        )

    return (
        trajectory.complete,
        tuple(sorted(trajectory.objects.items())),
        trajectory.untouched,
        tuple(sorted(trajectory.classes.items())),
        tuple(
            (
                step.action,
                tuple(sorted(step.affordances.items())),
                step.summary.key() if step.summary is not None else None,
                marginals(step.action_marginals),
                marginals(step.affordance_marginals),
            )
            for step in trajectory.steps
        ),
    )

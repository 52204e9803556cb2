"""Recognition that follows a demonstration as it arrives, chunk by chunk.

A :class:`StreamFollower` keeps what the frames so far made: SCAE's relation tracks (a chunk's
frames are appended; metric frames are abstracted as they come, a frame's relations depend on
that frame only), the trajectory (a state whose summary and previous action did not change
keeps its Action advice: only the open end is asked again) and the last ranking (a chunk that
changes no step's action, affordances or summary changes no feature, so the ranking stands).
Until a chunk says the demonstration has ended, its end is only where observing has got to,
no choice of the demonstrator's (``SymbolicTrajectory.complete``); once ended, its ranking is
that of :meth:`IntentModel.recognize` on the whole demonstration.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable

from service.demonstration import Demonstration, RelationFrame
from service.domain import Level, SymbolicStep, SymbolicTrajectory
from service.models import IntentModel
from service.recognizer import DECIDE_AT, Recognition
from service.scae.engine import SCAE, LevelUnavailable
from service.scae.summary import RelationTracks

STREAM_LEVELS: tuple[Level, ...] = ("qualitative", "metric")


class StreamFollower:
    """One demonstration followed as it arrives at ``level`` (qualitative: chunks of
    per-frame relations; metric: chunks of skeleton and object frames). ``header`` is the
    demonstration without frames: its id, objects and units."""

    def __init__(self, header: Demonstration, level: Level, scae: SCAE) -> None:
        if level not in STREAM_LEVELS:
            raise LevelUnavailable(
                f"a stream carries frames: level {level!r} is not one of {', '.join(STREAM_LEVELS)}"
                " (labelled segments are recognised whole by /recognize)"
            )
        self.header = header
        self.level = level
        self.scae = scae
        self._tracks: RelationTracks | None = None
        self._trajectory: SymbolicTrajectory | None = None
        self._advised: dict[Hashable, SymbolicStep] = {}
        self._ranked: tuple[Hashable, Recognition] | None = None

    @property
    def part(self) -> str:
        """The demonstration/v1 field this stream's chunks carry."""
        return "relations" if self.level == "qualitative" else "frames"

    @property
    def ended(self) -> bool:
        """Whether the demonstration has ended (a chunk said so): the stream is complete."""
        return self._trajectory is not None and self._trajectory.complete

    def extend(self, chunk: Demonstration | None, end: bool = False) -> None:
        """Append a chunk: ``header`` with the next frames in :attr:`part` (validated, and
        following :attr:`last_frame`; the caller checks both). ``end``: the demonstration
        ends with this chunk (which may have no frames): its end is then the demonstrator's
        stopping, a choice the ranking weighs as /recognize does; until then it is only where
        observing has got to."""
        relations = self._relations(chunk) if chunk is not None else []
        if not relations:
            if end and self._trajectory is not None:
                self._trajectory = dataclasses.replace(self._trajectory, complete=True)
            return
        chunk_tracks = RelationTracks.from_relations(relations, self.header.object_ids)
        tracks = chunk_tracks if self._tracks is None else self._tracks.extended(chunk_tracks)
        # the Advisor may time out: nothing changes until the whole chunk is taken in
        trajectory = self.scae.trajectory_of_tracks(self.header, self.level, tracks, self._advised)
        self._tracks = tracks
        self._trajectory = dataclasses.replace(trajectory, complete=end)

    @property
    def frames_seen(self) -> int:
        return 0 if self._tracks is None else len(self._tracks.frames)

    @property
    def last_frame(self) -> int | None:
        return None if self._tracks is None else int(self._tracks.frames[-1])

    def _relations(self, chunk: Demonstration) -> list[RelationFrame]:
        if self.level == "qualitative":
            return list(chunk.relations or [])
        return self.scae.abstract(chunk.frames or [], self.header.object_ids, self.header.units)

    @property
    def trajectory(self) -> SymbolicTrajectory | None:
        """The trajectory of the frames so far (None before the first); until the stream has
        ended its last state is still open: later frames may extend it or cut it."""
        return self._trajectory

    def rank(
        self, model: IntentModel, model_level: str, method: str, decide_at: float = DECIDE_AT
    ) -> Recognition | None:
        """The ranking of the frames so far (None before the first) by ``model``'s
        recognizer of ``model_level``."""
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

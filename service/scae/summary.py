"""Context-dependent summaries of qualitative relations (paper section 3.1.1).

Per frame, what matters for manipulation is how close the nearest hand is to each object, how
close the head is (eating, drinking) and which objects touch each other. Taking the nearer of
the two hands makes the summary the same for left- and right-handed demonstrators. A segment's
summary adds how those relations change across it: approach, retreat, contact made or broken.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from service.demonstration import RelationFrame
from service.domain import ObjectSummary, SegmentSummary
from service.vocabulary import HANDS, QDC

FAR = len(QDC) - 1
TOUCH = 0


@dataclass(frozen=True)
class RelationTracks:
    """Per-frame QDC ranks (0 = touch ... 3 = far) of the summarised relations.

    ``hand[t, i]`` nearest hand to object i, ``head[t, i]`` head to object i,
    ``between[t, k]`` object pair k (in ``pairs`` order). Untracked relations are far.
    """

    frames: np.ndarray
    objects: tuple[str, ...]
    pairs: tuple[tuple[str, str], ...]
    hand: np.ndarray
    head: np.ndarray
    between: np.ndarray

    @classmethod
    def from_relations(
        cls, relations: Sequence[RelationFrame], objects: Sequence[str]
    ) -> RelationTracks:
        rank = {label: i for i, label in enumerate(QDC)}
        pairs = tuple(combinations(objects, 2))
        n, m = len(relations), len(objects)
        tracks = {
            "hand": np.full((n, m), FAR, dtype=np.int8),
            "head": np.full((n, m), FAR, dtype=np.int8),
            "between": np.full((n, len(pairs)), FAR, dtype=np.int8),
        }
        column = {o: i for i, o in enumerate(objects)}
        pair_column = {frozenset(pair): k for k, pair in enumerate(pairs)}

        def target(key: str) -> tuple[str, int] | None:
            a, _, b = key.partition("|")
            for x, y in ((a, b), (b, a)):
                if y in column and (x in HANDS or x == "head"):
                    return ("hand" if x in HANDS else "head"), column[y]
            k = pair_column.get(frozenset((a, b)))
            return None if k is None else ("between", k)

        # Keys repeat in every frame: each is resolved once; the ranks are written at the end
        # (the nearer of the two hands wins, hence minimum).
        targets: dict[str, tuple[str, int] | None] = {}
        cells: dict[str, tuple[list[int], list[int], list[int]]] = {
            name: ([], [], []) for name in tracks
        }
        for t, rel in enumerate(relations):
            for key, label in rel.pairs.items():
                if key not in targets:
                    targets[key] = target(key)
                found = targets[key]
                if found is not None:
                    rows, cols, ranks = cells[found[0]]
                    rows.append(t)
                    cols.append(found[1])
                    ranks.append(rank[label])
        for name, (rows, cols, ranks) in cells.items():
            np.minimum.at(tracks[name], (rows, cols), np.asarray(ranks, dtype=np.int8))
        hand, head, between = tracks["hand"], tracks["head"], tracks["between"]
        frames = np.array([r.frame for r in relations], dtype=np.int64)
        return cls(frames, tuple(objects), pairs, hand, head, between)

    def extended(self, later: RelationTracks) -> RelationTracks:
        """These tracks followed by ``later``'s frames (the same objects): a frame's ranks
        depend on that frame only, so tracks grow chunk by chunk as a stream arrives."""
        if later.objects != self.objects:
            raise ValueError("tracks of different objects cannot be joined")
        return RelationTracks(
            np.concatenate([self.frames, later.frames]),
            self.objects,
            self.pairs,
            np.concatenate([self.hand, later.hand]),
            np.concatenate([self.head, later.head]),
            np.concatenate([self.between, later.between]),
        )

    def key_matrix(self) -> np.ndarray:
        """The relations whose changes delimit symbolic states: hand-object and object-object."""
        return np.concatenate([self.hand, self.between], axis=1)

    def handled(self, min_duration: int) -> RelationTracks:
        """The tracks of the objects the activity handles (all of them when it handles none):
        those a hand touches for ``min_duration`` frames in a row at least, and those that
        touch one of them as long (the plate a stack is built on). An object standing by is
        not part of the activity: left in, its relations would cut states and add its evidence
        to every action query (one far from everything changed most inferred actions of the
        sample's videos)."""

        def held(touching: np.ndarray) -> bool:
            return _longest_run(touching) >= min_duration

        taken = self.held_objects(min_duration)
        keep = taken | {
            o
            for k, pair in enumerate(self.pairs)
            if set(pair) & taken and held(self.between[:, k] == TOUCH)
            for o in pair
        }
        if not taken or len(keep) == len(self.objects):
            return self
        kept = [i for i, o in enumerate(self.objects) if o in keep]
        columns = [k for k, (a, b) in enumerate(self.pairs) if a in keep and b in keep]
        return RelationTracks(
            self.frames,
            tuple(self.objects[i] for i in kept),
            tuple(self.pairs[k] for k in columns),
            self.hand[:, kept],
            self.head[:, kept],
            self.between[:, columns],
        )

    def held_objects(self, min_duration: int) -> set[str]:
        """The objects a hand touches for ``min_duration`` frames in a row at least."""
        return {
            o
            for o, column in zip(self.objects, (self.hand == TOUCH).T, strict=True)
            if _longest_run(column) >= min_duration
        }

    def window(self, start: int, end: int) -> RelationTracks:
        """The frames in [start, end] (frame numbers, inclusive)."""
        keep = (self.frames >= start) & (self.frames <= end)
        return RelationTracks(
            self.frames[keep],
            self.objects,
            self.pairs,
            self.hand[keep],
            self.head[keep],
            self.between[keep],
        )


def summarise(tracks: RelationTracks, lead: int = 0) -> SegmentSummary:
    """Summarise a window of relation tracks (at least one frame after ``lead``).

    The first ``lead`` frames are the end of the previous segment: they only serve as the
    "before" of the changes (approach, contact made...), so a segment whose relations are
    constant, as SCAE's are, still tells how it was entered.
    """
    if len(tracks.frames) <= lead:
        raise ValueError("cannot summarise a segment without relation frames")
    objects = {}
    for i, obj in enumerate(tracks.objects):
        hand = tracks.hand[:, i]
        involved = [k for k, pair in enumerate(tracks.pairs) if obj in pair]
        touching = (
            (tracks.between[:, involved] == TOUCH).any(axis=1)
            if involved
            else np.zeros(len(hand), dtype=bool)
        )
        own = slice(lead, None)
        objects[obj] = ObjectSummary(
            hand_nearest=QDC[int(hand[own].min())],
            hand_start=QDC[int(hand[0])],
            hand_end=QDC[int(hand[-1])],
            head_nearest=QDC[int(tracks.head[own, i].min())],
            hand_contact_made=bool(hand[0] != TOUCH and (hand[1:] == TOUCH).any()),
            hand_contact_broken=bool(hand[0] == TOUCH and (hand[1:] != TOUCH).any()),
            approached=bool(hand[-1] < hand[0]),
            retreated=bool(hand[-1] > hand[0]),
            touches_object=bool(touching[own].mean() >= 0.5),
            object_contact_made=bool(not touching[0] and touching[-1]),
            object_contact_broken=bool(touching[0] and not touching[-1]),
        )
    return SegmentSummary(int(tracks.frames[lead]), int(tracks.frames[-1]), objects)


def span_summaries(
    tracks: RelationTracks, spans: Sequence[tuple[int, int]], entry_frames: int = 1
) -> list[SegmentSummary | None]:
    """The summary of each span (frame numbers, inclusive), each with the last
    ``entry_frames`` frames before it as the "before" of its changes (see :func:`summarise`).
    None for a span without relation frames."""
    out: list[SegmentSummary | None] = []
    for start, end in spans:
        inside = (tracks.frames >= start) & (tracks.frames <= end)
        if not inside.any():
            out.append(None)
            continue
        first = int(np.argmax(inside))
        lead = min(entry_frames, first)
        keep = np.zeros_like(inside)
        keep[first - lead :] = True
        keep &= tracks.frames <= end
        window = RelationTracks(
            tracks.frames[keep],
            tracks.objects,
            tracks.pairs,
            tracks.hand[keep],
            tracks.head[keep],
            tracks.between[keep],
        )
        out.append(summarise(window, lead))
    return out


def segment_spans(tracks: RelationTracks, min_duration: int) -> list[tuple[int, int]]:
    """Symbolic states as maximal runs of unchanged hand-object and object-object relations.

    Flicker is removed first: in each relation track a run shorter than ``min_duration``
    frames takes the value of the run before it. Runs shorter than ``min_duration`` left after
    that (changes in different tracks a few frames apart) join the previous state.
    """
    keys = tracks.key_matrix().copy()
    n = len(tracks.frames)
    if n == 0:
        return []
    for column in keys.T:
        _suppress_short_runs(column, min_duration)
    change = np.flatnonzero((keys[1:] != keys[:-1]).any(axis=1)) + 1
    starts = [0, *change.tolist()]
    ends = [*(change - 1).tolist(), n - 1]
    spans: list[list[int]] = []
    for s, e in zip(starts, ends, strict=True):
        if spans and e - s + 1 < min_duration:
            spans[-1][1] = e
        else:
            spans.append([s, e])
    if len(spans) > 1 and spans[0][1] - spans[0][0] + 1 < min_duration:
        spans[1][0] = spans[0][0]
        spans.pop(0)
    return [(int(tracks.frames[s]), int(tracks.frames[e])) for s, e in spans]


def _longest_run(flags: np.ndarray) -> int:
    """The length of the longest run of True in a boolean vector."""
    edges = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
    return int((np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)).max(initial=0))


def _suppress_short_runs(column: np.ndarray, min_duration: int) -> None:
    """In place: runs shorter than ``min_duration`` take the preceding run's value."""
    n = len(column)
    bounds = np.flatnonzero(np.diff(column)) + 1
    starts = np.concatenate([[0], bounds])
    ends = np.concatenate([bounds, [n]])
    for k, (s, e) in enumerate(zip(starts, ends, strict=True)):
        if e - s < min_duration and n > min_duration:
            column[s:e] = (
                column[s - 1] if s > 0 else column[e] if k + 1 < len(starts) else column[s]
            )

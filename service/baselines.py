"""A reference point that is not the paper's method: 1-nearest-neighbour over label sequences.

The issue this project answers notes that a plain nearest-neighbour classifier over the same
labels beats the paper's 60%. This one compares symbolic trajectories by the edit distance
between their step sequences (base action plus activated affordances per step); an intent
scores one minus its nearest training trajectory's normalised distance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from irl.hir.recognizer import Ranking, make_ranking
from service.scae.trajectory import SymbolicTrajectory


def _tokens(trajectory: SymbolicTrajectory) -> list[tuple]:
    return [(s.action, tuple(sorted(s.affordances.items()))) for s in trajectory.steps]


def edit_distance(a: Sequence, b: Sequence) -> int:
    row = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, y in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (x != y))
    return row[-1]


@dataclass(frozen=True)
class BaselineResult:
    ranking: Ranking


class NearestNeighbour:
    """``fit``/``rank`` like :class:`service.recognizer.IntentRecognizer`."""

    def fit(self, trajectories: Sequence[SymbolicTrajectory], intents: Sequence[str]
            ) -> NearestNeighbour:
        self.examples_ = [(_tokens(t), i) for t, i in zip(trajectories, intents, strict=True)]
        self.intents_ = sorted(set(intents))
        return self

    def rank(self, trajectory: SymbolicTrajectory, method: str | None = None) -> BaselineResult:
        tokens = _tokens(trajectory)
        best = dict.fromkeys(self.intents_, 0.0)
        for example, intent in self.examples_:
            similarity = 1 - edit_distance(tokens, example) / max(len(tokens), len(example), 1)
            best[intent] = max(best[intent], similarity)
        scores = np.array([best[i] for i in self.intents_])
        return BaselineResult(make_ranking("nearest-neighbour", self.intents_, scores))

"""Reference points that are not the paper's method: nearest-neighbour classifiers.

:class:`NearestNeighbour` (``--method nn``) compares SCAE's symbolic trajectories by the edit
distance between their step sequences (base action plus activated affordances per step); an
intent scores one minus its nearest training trajectory's normalised distance. The plain
baselines below it read the demonstration itself, without SCAE, the MLN or the IRL agent.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from irl.hir.ranking import Ranking, make_ranking
from service.demonstration import Demonstration, RelationFrame
from service.domain import SymbolicTrajectory
from service.vocabulary import HANDS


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
    confidence: None = None  # a baseline learns nothing of how sure it is
    undecided: str = "a baseline has no calibrated confidence"
    decided: bool = False
    none_of_these: bool = False  # a baseline always names one of its intents


class NearestNeighbour:
    """``fit``/``rank`` like :class:`service.recognizer.IntentRecognizer`."""

    def fit(
        self,
        trajectories: Sequence[SymbolicTrajectory],
        intents: Sequence[str],
        groups: Sequence[str] | None = None,  # what the recognizer calibrates by; unused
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


# -- plain baselines on the demonstration itself: no SCAE, no MLN, no IRL ----------------------
# What a user could pick instead of the system, and what every evaluation reports beside it:
# a cosine 1-nearest-neighbour over bags of the demonstration's labels (symbolic level) or of
# its relation statistics by object type (below it).

HEAD_AND_HANDS = frozenset({"head", *HANDS})


def label_bag(demo: Demonstration) -> Counter[str]:
    """Each labelled segment's ``action|affordances`` and each consecutive pair of them."""
    words = [f"{s.action}|{'/'.join(sorted(s.affordances.values()))}" for s in demo.segments or []]
    bag = Counter(words)
    bag.update(f"{a}>{b}" for a, b in zip(words, words[1:], strict=False))
    return bag


def relation_bag(demo: Demonstration, relations: Sequence[RelationFrame]) -> Counter[str]:
    """Per kind of pair (a head or hand, or an object by its type, on each side): the share of
    frames in each relation and the count of each change of relation; and the object types."""
    types = demo.object_types

    def kind(entity: str) -> str:
        return entity if entity in HEAD_AND_HANDS else f"obj:{types.get(entity, '?')}"

    series: dict[str, list[str]] = {}
    for frame in relations:
        for pair, relation in frame.pairs.items():
            series.setdefault(pair, []).append(relation)
    bag: Counter[str] = Counter()
    for pair, values in series.items():
        a, _, b = pair.partition("|")
        name = f"{kind(a)}-{kind(b)}"
        for relation, count in Counter(values).items():
            # a share of frames: Counter holds any number, typeshed says int
            bag[f"{name}:{relation}"] += count / len(values)  # type: ignore[assignment]
        runs = [v for i, v in enumerate(values) if i == 0 or v != values[i - 1]]
        bag.update(f"{name}:{p}>{q}" for p, q in zip(runs, runs[1:], strict=False))
    bag.update(f"has:{t}" for t in types.values())
    return bag


def cosine(a: Counter[str], b: Counter[str]) -> float:
    dot = sum(v * b.get(k, 0.0) for k, v in a.items())
    norms = math.sqrt(sum(v * v for v in a.values())) * math.sqrt(sum(v * v for v in b.values()))
    return dot / (norms + 1e-12)


class CosineNearestNeighbour:
    """The intent of the most cosine-similar training bag (the first one on ties)."""

    def fit(self, bags: Sequence[Counter[str]], intents: Sequence[str]) -> CosineNearestNeighbour:
        self.examples_ = list(zip(bags, intents, strict=True))
        return self

    def predict(self, bag: Counter[str]) -> str:
        return max(self.examples_, key=lambda example: cosine(bag, example[0]))[1]

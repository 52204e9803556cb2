"""Early recognition: the ranking of a demonstration seen only in part (``--early``).

A prefix is the first fraction of a demonstration's labelled segments (symbolic level) or of
its frames (below it, without labels); it goes through the fold's SCAE and model as the whole
demonstration does. A demonstration is decided from the smallest fraction from which every
larger one is ranked right.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, replace

from service.baselines import NearestNeighbour
from service.demonstration import Demonstration
from service.domain import SymbolicTrajectory
from service.episodes import observed_part
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE, LevelUnavailable
from service.worlds import World

EARLY_FRACTIONS = (0.1, 0.25, 0.5, 0.75, 1.0)


def head_count(items: Sequence, fraction: float) -> int:
    """How many of ``items`` the first ``fraction`` is: ceil(fraction * n), at least one of a
    non-empty sequence (rounded first, so 0.1 * 30 is 3 and not 4)."""
    return max(1, math.ceil(round(fraction * len(items), 6))) if items else 0


def prefix(demo: Demonstration, fraction: float) -> Demonstration:
    """What a robot has seen of ``demo`` when ``fraction`` of it has been observed: its first
    ceil(fraction * n) relation frames and metric frames, without labels (a partial video
    has no segments yet)."""
    return demo.without_labels().model_copy(
        update={
            name: items[: head_count(items, fraction)] if items else items
            for name in ("relations", "frames")
            if (items := getattr(demo, name)) is not None
        }
    )


def prefix_trajectories(
    full: SymbolicTrajectory,
    demo: Demonstration,
    level: str,
    scae: SCAE | None,
    fractions: Sequence[float],
    world: World,
) -> list[SymbolicTrajectory | None]:
    """The trajectory after each fraction of ``demo``: at the symbolic level its first
    labelled segments (:func:`~service.episodes.observed_part` in ``world``), below it the
    prefix's frames through the fold's SCAE and MLN (None where nothing can be inferred from
    so few frames). The whole demonstration is ``full``, the trajectory the plain evaluation
    ranks."""
    out: list[SymbolicTrajectory | None] = []
    for fraction in fractions:
        if fraction >= 1:
            out.append(full)
        elif level == "symbolic":
            out.append(observed_part(full, head_count(full.steps, fraction), world))
        else:
            assert scae is not None  # _trajectories keeps one per fold below the symbolic level
            try:
                seen = scae.trajectory(prefix(demo, fraction), level)
                out.append(replace(seen, complete=False))
            except LevelUnavailable:
                out.append(None)
    return out


@dataclass(frozen=True)
class EarlyAnswer:
    """What a recognition of a part answers: its top intent as the confusion matrix names it
    (None: nothing inferred), with its confidence and whether it is decided."""

    top: str | None
    confidence: float | None = None
    decided: bool = False


def top_of(
    model: IntentRecognizer | NearestNeighbour,
    method: str,
    trajectory: SymbolicTrajectory | None,
) -> EarlyAnswer:
    """The answer for ``trajectory``: its top intent named as the confusion matrix names it
    (``tie:a+b`` for a tie, which is not right); None for a prefix with no steps, which is
    not right either."""
    if trajectory is None or not trajectory.steps:
        return EarlyAnswer(None)
    recognition = model.rank(trajectory, method)
    ranking = recognition.ranking
    top = label_of(ranking.ranked[0][0], [b for b in ranking.best if b != ranking.ranked[0][0]])
    return EarlyAnswer(top, recognition.confidence, recognition.decided)


def label_of(predicted: str, tied_with: Sequence[str]) -> str:
    return "tie:" + "+".join(sorted([predicted, *tied_with])) if tied_with else predicted


def decided_fraction(fractions: Sequence[float], correct: Sequence[bool]) -> float | None:
    """The smallest of ``fractions`` from which every larger one is right (the top intent
    becomes right and stays right); None when the whole demonstration is ranked wrong."""
    decided = None
    for fraction, ok in reversed(list(zip(fractions, correct, strict=True))):
        if not ok:
            break
        decided = fraction
    return decided


def early_summary(
    fractions: Sequence[float], truth: dict[str, str], seen: dict[str, list[EarlyAnswer]]
) -> dict:
    """Accuracy at each fraction observed, the share of answers decided and how many of those
    are right, and the median fraction at which the top intent is right and stays right
    (:func:`decided_fraction`), over the demonstrations of ``truth`` (id -> intent), from
    ``seen`` (id -> the answer at each fraction). A demonstration ranked wrong on the whole of
    it counts as right from 1.0 in the median, and is counted in ``never_decided``."""
    right = {i: [a.top == truth[i] for a in seen[i]] for i in truth}
    steps = range(len(fractions))
    correct = [sum(right[i][j] for i in truth) for j in steps]
    decided = [sum(seen[i][j].decided for i in truth) for j in steps]
    decided_right = [sum(seen[i][j].decided and right[i][j] for i in truth) for j in steps]
    stays = [decided_fraction(fractions, right[i]) for i in truth]
    return {
        "fractions": list(fractions),
        "accuracy": [c / len(truth) if truth else 0.0 for c in correct],
        "correct": correct,
        "n": len(truth),
        "decided": decided,
        "decided_share": [d / len(truth) if truth else 0.0 for d in decided],
        "decided_accuracy": [
            r / d if d else None for r, d in zip(decided_right, decided, strict=True)
        ],
        "median_decided_fraction": (
            statistics.median(1.0 if d is None else d for d in stays) if stays else 1.0
        ),
        "never_decided": sum(d is None for d in stays),
        "per_demonstration": {
            i: [{"top": a.top, "confidence": a.confidence, "decided": a.decided} for a in seen[i]]
            for i in truth
        },
    }

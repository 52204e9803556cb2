"""How sure a ranking is: temperature-scaled confidence, its calibration error, and novelty.

A ranking's scores (the likelihood's posterior, AHP's priorities) order the intents; they do
not say how often the top one is right. A *temperature* ``T`` turns log-scores into
probabilities that do, ``p_i = softmax(log s_i / T)``, with ``T`` fitted by maximum likelihood
on rankings of demonstrations the ranking model did not learn from (Guo et al. 2017). One
parameter keeps the order of the intents and cannot overfit a few dozen predictions the way a
free-form map can.

Novelty: a demonstration of an intent the model does not have is explained poorly by every
intent's policy. Its *fit* is the best per-step log-likelihood over the intents; the
threshold under which it is "none of these" is the one that best separates held-out
demonstrations of known intents from those of intents left out of training
(:func:`novelty_threshold`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import minimize_scalar

__all__ = [
    "calibrated",
    "expected_calibration_error",
    "fit_temperature",
    "log_scores",
    "novelty_threshold",
    "reliability",
]

# Scores at or under this are treated as this (a zero AHP priority has no logarithm).
SCORE_FLOOR = 1e-12
TEMPERATURE_BOUNDS = (1e-2, 1e3)


def log_scores(scores: Sequence[float] | np.ndarray) -> np.ndarray:
    return np.asarray(np.log(np.maximum(np.asarray(scores, dtype=np.float64), SCORE_FLOOR)))


def calibrated(logs: np.ndarray, temperature: float) -> np.ndarray:
    """``softmax(logs / temperature)`` over the last axis."""
    z = np.asarray(logs, dtype=np.float64) / temperature
    z = z - z.max(axis=-1, keepdims=True)
    p = np.exp(z)
    return np.asarray(p / p.sum(axis=-1, keepdims=True))


def fit_temperature(logs: Sequence[np.ndarray], labels: Sequence[int]) -> float:
    """The temperature minimising the negative log-likelihood of ``labels`` (each an index
    into its row of ``logs``; rows may differ in length), searched in log space within
    :data:`TEMPERATURE_BOUNDS`."""
    if len(logs) != len(labels) or not logs:
        raise ValueError("need one label per row of log-scores, and at least one row")

    def nll(log_t: float) -> float:
        t = float(np.exp(log_t))
        return -sum(
            float(np.log(max(calibrated(row, t)[y], 1e-300)))
            for row, y in zip(logs, labels, strict=True)
        )

    low, high = np.log(TEMPERATURE_BOUNDS)
    found = minimize_scalar(nll, bounds=(low, high), method="bounded", options={"xatol": 1e-4})
    return float(np.exp(found.x))


def reliability(
    confidences: Sequence[float], correct: Sequence[bool], bins: int = 10
) -> list[dict[str, float]]:
    """Per equal-width confidence bin with answers in it: its count, mean confidence and
    share right (a reliability diagram's bars)."""
    conf = np.asarray(confidences, dtype=np.float64)
    right = np.asarray(correct, dtype=np.float64)
    edges = np.linspace(0.0, 1.0, bins + 1)
    which = np.clip(np.digitize(conf, edges[1:-1], right=True), 0, bins - 1)
    return [
        {
            "low": float(edges[b]),
            "high": float(edges[b + 1]),
            "n": int((which == b).sum()),
            "confidence": float(conf[which == b].mean()),
            "accuracy": float(right[which == b].mean()),
        }
        for b in range(bins)
        if (which == b).any()
    ]


def expected_calibration_error(
    confidences: Sequence[float], correct: Sequence[bool], bins: int = 10
) -> float:
    """``sum_b (n_b / n) |accuracy_b - confidence_b|`` over equal-width bins."""
    n = len(confidences)
    if n == 0:
        return 0.0
    return float(
        sum(
            b["n"] / n * abs(b["accuracy"] - b["confidence"])
            for b in reliability(confidences, correct, bins)
        )
    )


def novelty_threshold(known: Sequence[float], novel: Sequence[float]) -> float | None:
    """The fit under which a demonstration is answered "none of these": the midpoint between
    consecutive observed fits that maximises the balanced accuracy of keeping ``known`` fits
    (held-out demonstrations of intents the model has) and refusing ``novel`` ones (of intents
    left out of its training); ties go to the lowest threshold, which refuses the fewest known
    demonstrations. None without both kinds, or when no threshold beats refusing nothing."""
    known_fits = np.sort(np.asarray(known, dtype=np.float64))
    novel_fits = np.sort(np.asarray(novel, dtype=np.float64))
    if not known_fits.size or not novel_fits.size:
        return None
    values = np.unique(np.concatenate([known_fits, novel_fits]))
    candidates = (values[:-1] + values[1:]) / 2
    if not candidates.size:
        return None
    kept = 1.0 - np.searchsorted(known_fits, candidates, side="left") / known_fits.size
    refused = np.searchsorted(novel_fits, candidates, side="left") / novel_fits.size
    balanced = (kept + refused) / 2
    best = int(np.argmax(balanced))
    return float(candidates[best]) if balanced[best] > 0.5 else None

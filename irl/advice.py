"""The Advisor's numerical advice to the learner and the recognizer (paper section 5.2.1).

- Reward advice A_r: one-shot initial reward weights from an intent's first trajectory, where
  MLIRL starts (:func:`reward_advice`).
- Intent advice A_i: Saaty pairwise comparisons of the intents under each criterion (reward
  feature), from their learned weights, for the AHP ranking (:func:`intent_advice`).

Both are functions of arrays only; the Advisor hands them on.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from irl.camdp import CAMDP
from irl.hir import ahp


def reward_advice(
    mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
) -> np.ndarray:
    """One-shot initial reward weights from an intent's first trajectory.

    A feature the demonstrated actions activate gets how much more they activate it than the
    actions the demonstrator could have taken instead, averaged over the trajectory's states
    and scaled to a largest magnitude of 1 (the direction of steepest ascent of the
    trajectory's likelihood at zero reward). A feature the trajectory never activates gets
    ``unsought``: what the demonstrator did not seek, they are advised not to value, so
    evidence of it later counts against the intent.
    """
    n_features = mdp.features.shape[-1]
    if not first_trajectory:
        return np.zeros(n_features)
    s, a = np.asarray(first_trajectory).T
    demonstrated = mdp.features[s, a]
    w0 = (demonstrated - mdp.features[s].mean(axis=1)).mean(axis=0)
    scale = np.abs(w0).max()
    if scale > 0:
        w0 = w0 / scale
    return np.asarray(np.where(demonstrated.sum(axis=0) > 0, w0, unsought))


@dataclass(frozen=True)
class IntentAdvice:
    intents: tuple[str, ...]
    criteria: tuple[str, ...]
    pairwise: dict[str, np.ndarray]  # criterion -> intents x intents Saaty matrix
    priorities: np.ndarray  # intents x criteria (a_ij)
    consistency_ratios: dict[str, float]

    def as_dict(self) -> dict[str, Any]:
        return {
            "intents": list(self.intents),
            "criteria": list(self.criteria),
            "pairwise": {c: m.round(4).tolist() for c, m in self.pairwise.items()},
            "priorities": {
                i: dict(zip(self.criteria, row.round(6).tolist(), strict=True))
                for i, row in zip(self.intents, self.priorities, strict=True)
            },
            "consistency_ratios": self.consistency_ratios,
            "inconsistent": [c for c, cr in self.consistency_ratios.items() if cr > 0.1],
        }


def intent_advice(weights: Mapping[str, np.ndarray], criteria: Sequence[str]) -> IntentAdvice:
    """Saaty pairwise comparisons of the intents under each criterion (reward feature), from
    the intents' learned reward weights."""
    intents = tuple(weights)
    local, matrices, by_criterion = ahp.local_priorities(np.array([weights[i] for i in intents]))
    pairwise = dict(zip(criteria, matrices, strict=True))
    ratios = dict(zip(criteria, by_criterion, strict=True))
    return IntentAdvice(intents, tuple(criteria), pairwise, local, ratios)

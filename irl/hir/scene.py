"""How likely an intent makes a scene: which kinds of object a demonstration handles.

The reward explains what the demonstrator did with the objects before them; it says nothing of
which objects those are. A person taking medicine handles a medicine box, one having a meal
does not, whatever each does with a cup. Each intent's scene model is a product of Bernoulli
distributions, one per kind of object (an O-PrO class), with the chance that a demonstration of
the intent handles one, from its training demonstrations with Laplace's rule of succession (a
kind seen in none of an intent's k demonstrations still gets 1 / (k + 2)). Its log-likelihood
is added to the demonstration's, as the log of ``P(scene | intent)`` beside
``P(actions | states, intent)``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class SceneModel:
    """Per intent, the chance that a demonstration of it handles each kind of object."""

    kinds: tuple[str, ...]
    chances: Mapping[str, np.ndarray]  # intent -> P(kind handled | intent), in kinds' order

    @classmethod
    def fit(
        cls, kinds: Sequence[str], scenes: Sequence[set[str]], intents: Sequence[str]
    ) -> SceneModel:
        if len(scenes) != len(intents):
            raise ValueError("need one intent label per scene")
        kinds = tuple(kinds)
        presence = np.array([[k in scene for k in kinds] for scene in scenes], dtype=float)
        labels = np.asarray(intents)
        chances = {}
        for intent in sorted(set(intents)):
            rows = presence[labels == intent]
            chances[intent] = (rows.sum(axis=0) + 1) / (len(rows) + 2)
        return cls(kinds, chances)

    def log_likelihood(self, scene: set[str]) -> dict[str, float]:
        """``log P(scene | intent)`` for every intent; kinds the model does not know are not
        evidence for any intent."""
        present = np.array([k in scene for k in self.kinds])
        return {
            intent: float(np.log(np.where(present, p, 1 - p)).sum())
            for intent, p in self.chances.items()
        }

    def to_dict(self) -> dict[str, object]:
        return {
            "kinds": list(self.kinds),
            "chances": {i: p.tolist() for i, p in self.chances.items()},
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SceneModel:
        return cls(
            tuple(data["kinds"]),
            {i: np.asarray(p, dtype=float) for i, p in data["chances"].items()},
        )

"""Training every intent of the bundled sample at the symbolic level: the extended MLIRL of
:class:`~service.recognizer.IntentRecognizer` beside irl-maxent on the same CA-MDPs, wall time
and leave-one-demonstration-out accuracy (likelihood ranking for both)."""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from service.demonstration import Demonstration
from service.domain import SymbolicTrajectory
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE

from .maxent_peer import MaxEntRecognizer
from .timing import Timing


@dataclass
class TrainingResult:
    learner: str
    training: Timing
    correct: int
    n: int

    def row(self) -> str:
        return (
            f"{self.training.row()}\n{'':<72}leave-one-out accuracy "
            f"{self.correct}/{self.n} = {100 * self.correct / self.n:.1f}%"
        )


def _loo_correct(
    make: Callable[[], Any], trajectories: Sequence[SymbolicTrajectory], intents: Sequence[str]
) -> int:
    """Leave-one-demonstration-out. A held-out demonstration only ever trained its own
    intent's weights (each intent is learned from its own demonstrations alone), so a fold
    re-learns that intent and keeps the other intents' weights of the full fit."""
    full = make().fit(trajectories, intents)
    correct = 0
    for k, (held_out, intent) in enumerate(zip(trajectories, intents, strict=True)):
        rest = [
            t
            for j, (t, i) in enumerate(zip(trajectories, intents, strict=True))
            if i == intent and j != k
        ]
        fold = copy.copy(full)
        fold.weights_ = dict(full.weights_)
        if rest:
            fold.weights_[intent] = make().fit(rest, [intent] * len(rest)).weights_[intent]
        else:
            del fold.weights_[intent]
        correct += fold.predict([held_out])[0] == intent
    return correct


def compare(
    demos: Sequence[Demonstration], repeats: int = 3, progress: Callable[[str], None] = print
) -> list[TrainingResult]:
    labelled = [d for d in demos if d.segments and d.intent]
    scae = SCAE()
    trajectories = [
        scae.trajectory(d.model_copy(update={"intent": None}), "symbolic") for d in labelled
    ]
    intents = [d.labelled_intent for d in labelled]
    learners: list[tuple[str, Callable[[], Any], int]] = [
        # the learners beside each other: the peer calibrates no confidence, so neither does
        # ours here
        (
            "MLIRL (this system)",
            lambda: IntentRecognizer(method="likelihood", calibrate=False),
            repeats,
        ),
        ("irl-maxent MaxEnt IRL (peer)", MaxEntRecognizer, 1),
    ]
    results = []
    for name, make, runs in learners:
        progress(f"training every intent with {name} ...")
        samples = []
        for _ in range(runs):
            began = time.perf_counter()
            make().fit(trajectories, intents)
            samples.append(time.perf_counter() - began)
        progress(f"leave-one-out accuracy of {name} ...")
        correct = _loo_correct(make, trajectories, intents)
        results.append(
            TrainingResult(
                name,
                Timing.of(f"train all {len(set(intents))} intents, {name}", samples),
                correct,
                len(labelled),
            )
        )
    return results

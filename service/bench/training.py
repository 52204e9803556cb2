"""The extended MLIRL of :class:`~service.recognizer.IntentRecognizer` beside irl-maxent on
the same CA-MDPs at the symbolic level, across people: each learns every intent from one
person's demonstrations and is tested on the other's (likelihood ranking for both), wall
time of each training and the accuracy side by side."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from service.demonstration import Demonstration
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
            f"{self.training.row()}\n{'':<72}across people {self.correct}/{self.n} = "
            f"{100 * self.correct / self.n:.1f}%"
        )


def compare(
    demos: Sequence[Demonstration], repeats: int = 3, progress: Callable[[str], None] = print
) -> list[TrainingResult]:
    """Both learners, each trained on every person's labelled demonstrations but one and
    tested on that one's, for every person (``repeats`` trainings of ours per fold, one of
    the peer's, which takes a minute or more)."""
    labelled = [d for d in demos if d.segments and d.intent and d.subject]
    people = sorted({d.subject or "" for d in labelled})
    if len(people) < 2:
        raise ValueError("the comparison across people needs demonstrations of two people")
    scae = SCAE()
    seen = [(scae.trajectory(d.observed_at("symbolic"), "symbolic"), d) for d in labelled]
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
        samples, correct = [], 0
        for person in people:
            progress(f"{name}: learning from all but {person}, testing on {person} ...")
            train = [(t, d.labelled_intent) for t, d in seen if d.subject != person]
            tested = [(t, d.labelled_intent) for t, d in seen if d.subject == person]
            for _ in range(runs):
                began = time.perf_counter()
                model = make().fit([t for t, _ in train], [i for _, i in train])
                samples.append(time.perf_counter() - began)
            predicted = model.predict([t for t, _ in tested])
            correct += sum(p == i for p, (_, i) in zip(predicted, tested, strict=True))
        results.append(
            TrainingResult(
                name,
                Timing.of(f"train every intent on one person, {name}", samples),
                correct,
                len(seen),
            )
        )
    return results

"""What an evaluation found: the answers, the tables and the JSON of :class:`EvaluationResult`.

Accuracy per fold and per intent beside the baseline, the confusion, how sure the answers
were (calibration), and, when asked for, the answers after the first fractions of each test
demonstration (early), with an intent left out of training (open set) and with objects
swapped for others of the same use.
"""

from __future__ import annotations

import json
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from irl.hir.calibration import expected_calibration_error, reliability
from service.demonstration import Demonstration
from service.early import EARLY_FRACTIONS, EarlyAnswer, early_summary, label_of
from service.evaluation.folds import FoldPlan
from service.evaluation.options import EvaluationOptions
from service.recognizer import DECIDE_AT, IntentRecognizer

PROTOCOL_NAMES = {
    "loso": "leave one subject out",
    "lodo": "leave one demonstration out",
    "split": "trained on a separate set, tested on this one",
}
# the plain baseline every evaluation reports beside the method (service/baselines.py)
BASELINES = {
    "symbolic": "1-NN over label bags",
    "qualitative": "1-NN over relation statistics",
    "metric": "1-NN over relation statistics (QDC of the frames)",
}


@dataclass
class Prediction:
    id: str
    subject: str
    intent: str
    predicted: str
    tied_with: list[str]
    correct: bool
    scores: dict[str, float]
    # as /recognize answers: the calibrated probability that ``predicted`` is right, and
    # whether it is decided (and why not)
    confidence: float | None = None
    decided: bool = False
    undecided: str | None = None


@dataclass
class EvaluationResult:
    protocol: str
    level: str
    method: str
    n: int
    skipped: int
    accuracy: float
    per_intent: dict[str, dict[str, int]]
    confusion: dict[str, dict[str, int]]
    folds: list[dict]
    predictions: list[Prediction] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    synthetic: bool = False
    intent_weights: dict[str, dict[str, float]] = field(default_factory=dict)
    # with ``early``: the ranking after the first fractions of each test demonstration
    # (:func:`early_summary`)
    early: dict | None = None
    # the protocol asked for, when ``protocol`` is not it (loso on a single subject)
    requested: str | None = None
    # which demonstrations ``intent_weights`` were learned from (none of the folds' models)
    weights_from: str = ""
    # how sure the answers were and how often rightly (:func:`confidence_summary`)
    calibration: dict | None = None
    # with ``open_set``: each intent left out of training in turn (:func:`open_set_summary`)
    open_set: dict | None = None
    # with ``swap_objects``: the test demonstrations with objects of the same use swapped in
    swapped: dict | None = None

    @property
    def baseline(self) -> str:
        return BASELINES[self.level]

    @property
    def protocol_text(self) -> str:
        """The protocol used, in words, and the one asked for when it fell back."""
        used = f"{self.protocol} ({PROTOCOL_NAMES[self.protocol]})"
        if self.requested and self.requested != self.protocol:
            return f"{self.requested} requested; {used} used because the data has a single subject"
        return used

    @property
    def baseline_accuracy(self) -> float:
        return sum(f["baseline_correct"] for f in self.folds) / self.n if self.n else 0.0

    def table(self) -> str:
        """A plain-text report: the folds beside the baseline, then per-intent accuracy."""
        lines = [self._headline(), *self._fold_lines(), *self._swap_lines()]
        lines += [*self._open_set_lines(), *self._calibration_lines()]
        lines.append(f"{'intent':<22}{'n':>4}{'correct':>9}")
        for intent, row in sorted(self.per_intent.items()):
            lines.append(f"{intent:<22}{row['n']:>4}{row['correct']:>9}")
        lines += self._early_lines()
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)

    def _headline(self) -> str:
        tag = " [SYNTHETIC DATA]" if self.synthetic else ""
        correct = sum(p["correct"] for p in self.per_intent.values())
        baseline = sum(f["baseline_correct"] for f in self.folds)
        return (
            f"{self.protocol} / {self.level} / {self.method}{tag}: {correct}/{self.n} correct "
            f"= {100 * self.accuracy:.1f}%  (skipped {self.skipped}); baseline "
            f"({self.baseline}): {baseline}/{self.n} = {100 * self.baseline_accuracy:.1f}%"
        )

    def _fold_lines(self) -> list[str]:
        """A row per fold (not under lodo: a fold per demonstration)."""
        if self.protocol == "lodo":
            return []

        def cell(right: int, n: int) -> str:
            return f"{right}/{n} = {100 * right / n:5.1f}%" if n else "-"

        lines = [f"{'test':<12}{'trained on':<24}{self.method:>20}{'baseline':>20}"]
        for f in self.folds:
            lines.append(
                f"{f['test']:<12}{'+'.join(f['train']):<24}"
                f"{cell(f['correct'], f['n']):>20}"
                f"{cell(f['baseline_correct'], f['n']):>20}"
            )
        return lines

    def _swap_lines(self) -> list[str]:
        if not (self.swapped and self.swapped["n"]):
            return []
        w = self.swapped
        return [
            f"objects swapped for others of the same use: {w['correct_swapped']}/{w['n']} "
            f"right (as recorded {w['correct_as_recorded']}/{w['n']}; {w['changed']} "
            "answers changed)"
        ]

    def _open_set_lines(self) -> list[str]:
        if not (self.open_set and self.open_set["novel"]):
            return []
        o = self.open_set
        return [
            f"open set (each intent left out of training in turn): {o['none_of_these']}/"
            f"{o['novel']} = {o['none_of_these_share']:.1%} of a left-out intent's "
            f"demonstrations answered none of these; accuracy on the other intents "
            f"{o['accuracy_with_rule']:.1%} with that answer, {o['accuracy_without_rule']:.1%} "
            "without"
        ]

    def _calibration_lines(self) -> list[str]:
        if not (self.calibration and self.calibration["with_confidence"]):
            return []
        c = self.calibration
        share = c["decided_accuracy"]
        right = f"{c['decided_right']}/{c['decided']} = {share:.1%}" if share is not None else "-"
        return [
            f"confidence: expected calibration error {c['ece']:.3f}; decided "
            f"{c['decided']}/{self.n} = {c['decided_share']:.1%}, of which right {right} "
            f"(decided from confidence {c['decide_at']:.2f})"
        ]

    def _early_lines(self) -> list[str]:
        if not self.early:
            return []
        e = self.early
        return [
            f"{'observed':<12}" + "".join(f"{f:>8.0%}" for f in e["fractions"]),
            f"{'accuracy':<12}" + "".join(f"{a:>8.1%}" for a in e["accuracy"]),
            f"{'decided':<12}" + "".join(f"{a:>8.1%}" for a in e["decided_share"]),
            f"{'  right':<12}"
            + "".join("       -" if a is None else f"{a:>8.1%}" for a in e["decided_accuracy"]),
            f"median fraction observed when the top intent becomes right and stays right: "
            f"{e['median_decided_fraction']:.1%} ({e['never_decided']} "
            f"of {e['n']} wrong on the whole demonstration, counted as 100%)",
        ]

    def to_json(self) -> dict:
        return asdict(self) | {
            "baseline": {"name": self.baseline, "accuracy": self.baseline_accuracy}
        }


@dataclass(frozen=True)
class LeftOutAnswer:
    """A test demonstration answered by a model that left ``left_out`` out of training."""

    left_out: str
    intent: str
    none_of_these: bool
    top_right: bool


def open_set_summary(answers: Sequence[LeftOutAnswer]) -> dict:
    """Of the demonstrations of a left-out intent, the share answered "none of these"; of
    the others, the accuracy without the open-set rule (the top intent right) and with it
    (right and not answered "none of these")."""
    novel = [a for a in answers if a.intent == a.left_out]
    known = [a for a in answers if a.intent != a.left_out]
    by_intent: dict[str, list[LeftOutAnswer]] = defaultdict(list)
    for a in novel:
        by_intent[a.left_out].append(a)
    return {
        "novel": len(novel),
        "none_of_these": sum(a.none_of_these for a in novel),
        "none_of_these_share": sum(a.none_of_these for a in novel) / len(novel) if novel else None,
        "known": len(known),
        "accuracy_without_rule": sum(a.top_right for a in known) / len(known) if known else None,
        "accuracy_with_rule": (
            sum(a.top_right and not a.none_of_these for a in known) / len(known) if known else None
        ),
        "per_intent": {
            i: {"n": len(a), "none_of_these": sum(x.none_of_these for x in a)}
            for i, a in sorted(by_intent.items())
        },
    }


def confidence_summary(predictions: Sequence[Prediction], decide_at: float = DECIDE_AT) -> dict:
    """How sure the answers were and how often rightly: the expected calibration error of
    the top intent's confidence, its reliability bins, and the share of answers decided and
    right among those."""
    rated = [p for p in predictions if p.confidence is not None]
    decided = [p for p in predictions if p.decided]
    right = sum(p.correct for p in decided)
    confidences = [float(p.confidence or 0.0) for p in rated]
    correct = [p.correct for p in rated]
    return {
        "decide_at": decide_at,
        "with_confidence": len(rated),
        "ece": expected_calibration_error(confidences, correct) if rated else None,
        "reliability": reliability(confidences, correct),
        "decided": len(decided),
        "decided_share": len(decided) / len(predictions) if predictions else 0.0,
        "decided_right": right,
        "decided_accuracy": right / len(decided) if decided else None,
    }


def _weights_from(
    protocol: str, level: str, learned: Sequence[Demonstration], first_fold: dict[str, Any]
) -> str:
    """Which demonstrations the shown reward weights were learned from, in words: all the
    evaluated ones (the training set of a split), below the symbolic level as the first
    fold's MLN inferred them."""
    subjects = ", ".join(sorted({d.subject or "unknown" for d in learned}))
    if protocol == "split":
        text = f"learned from the {len(learned)} training demonstrations ({subjects})"
        mln = "the MLN learned from them"
    else:
        text = (
            f"learned from all {len(learned)} evaluated demonstrations ({subjects}), "
            "not from one fold's training set"
        )
        mln = (
            f"the MLN learned without {first_fold['test']}"
            if protocol == "loso"
            else f"the MLN learned without {first_fold['test']} and the rest of its MLN group"
        )
    return text if level == "symbolic" else f"{text}; trajectories inferred by {mln}"


@dataclass
class FoldOutcome:
    """What one fold found, for the summary."""

    predictions: list[Prediction]
    row: dict[str, Any]  # the fold's line of EvaluationResult.folds
    left_out: list[LeftOutAnswer] = field(default_factory=list)  # with open_set
    swaps: list[tuple[bool, bool]] = field(default_factory=list)  # (as recorded, swapped) right
    early: dict[str, list[EarlyAnswer]] = field(default_factory=dict)  # per test demonstration


def summarise(
    plan: FoldPlan,
    options: EvaluationOptions,
    outcomes: Sequence[FoldOutcome],
    notes: list[str],
    shown: IntentRecognizer,
    requested: str | None,
) -> EvaluationResult:
    """The result of the folds' ``outcomes``; ``shown`` is the model whose rewards it shows,
    ``requested`` the protocol asked for when the plan's is another."""
    predictions = [p for o in outcomes for p in o.predictions]
    rows = [o.row for o in outcomes]
    per_intent: dict[str, dict[str, int]] = defaultdict(lambda: {"n": 0, "correct": 0})
    confusion: dict[str, Counter[str]] = defaultdict(Counter)
    for p in predictions:
        per_intent[p.intent]["n"] += 1
        per_intent[p.intent]["correct"] += int(p.correct)
        confusion[p.intent][label_of(p.predicted, p.tied_with)] += 1
    n = len(predictions)
    result = EvaluationResult(
        plan.protocol,
        options.level,
        options.method,
        n,
        plan.skipped,
        sum(p.correct for p in predictions) / n if n else 0.0,
        dict(per_intent),
        {t: dict(c) for t, c in confusion.items()},
        rows,
        predictions,
        notes,
        options.synthetic,
        intent_weights(shown),
    )
    result.requested = requested
    learned = [plan.demos[i] for i in plan.learned_for_weights]
    result.weights_from = _weights_from(plan.protocol, options.level, learned, rows[0])
    result.calibration = confidence_summary(predictions)
    if options.open_set:
        result.open_set = open_set_summary([a for o in outcomes for a in o.left_out])
    if options.swap_objects:
        result.swapped = swaps_summary([s for o in outcomes for s in o.swaps])
    if options.early:
        truth = {p.id: p.intent for p in predictions}
        seen = {d: answers for o in outcomes for d, answers in o.early.items()}
        result.early = early_summary(EARLY_FRACTIONS, truth, seen)
    return result


def intent_weights(model: IntentRecognizer) -> dict[str, dict[str, float]]:
    """Each intent's reward weights by feature name, rounded for the report."""
    return {
        i: dict(zip(model.feature_names_, w.round(4).tolist(), strict=True))
        for i, w in model.weights_.items()
    }


def swaps_summary(swaps: Sequence[tuple[bool, bool]]) -> dict[str, int]:
    """Of the test demonstrations with objects swapped for others of the same use: how many,
    right as recorded, right swapped, and answers changed."""
    return {
        "n": len(swaps),
        "correct_as_recorded": sum(a for a, _ in swaps),
        "correct_swapped": sum(b for _, b in swaps),
        "changed": sum(a != b for a, b in swaps),
    }


def write_json(result: EvaluationResult, path: str | Path) -> None:
    Path(path).write_text(json.dumps(result.to_json(), indent=2))

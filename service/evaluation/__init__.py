"""The evaluation harness (``affirl evaluate``): cross-validated intent recognition.

Protocols: ``loso`` trains on every subject but one and tests on that one, for each subject;
with a single subject it falls back to leave-one-demonstration-out (``lodo``) and says so.

Levels: ``symbolic`` reads the ground-truth segments and labels (the paper's assumptions
2-4); ``qualitative`` reads only the per-frame relations and ``metric`` only the frames:
SCAE segments them and the MLN infers actions and affordances. Below the symbolic level the
MLN of a fold is learned from labelled segments of that fold's training demonstrations only
(under ``lodo``, from the other ``mln_folds`` groups of them, so a test demonstration's labels
are never read and the MLN is learned a handful of times rather than once per video); under
``split`` (``train=``), from the training set. Every result carries the plain baseline of its
level on the same folds (:mod:`service.baselines`).
"""

from __future__ import annotations

import json
import os
from collections import Counter, defaultdict
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from irl.hir.calibration import expected_calibration_error, reliability
from service.advisor.advisor import Advisor, unoffered_labels
from service.advisor.ontology import OntologyKB
from service.baselines import (
    CosineNearestNeighbour,
    NearestNeighbour,
    label_bag,
    relation_bag,
)
from service.demonstration import Demonstration
from service.domain import LEVELS, SymbolicTrajectory
from service.early import (
    EARLY_FRACTIONS,
    EarlyAnswer,
    early_summary,
    label_of,
    prefix_trajectories,
    top_of,
)
from service.fold_mlns import learn_folds, learned_advisor
from service.models import LEVEL_PARTS, eligible
from service.recognizer import DECIDE_AT, IntentRecognizer
from service.scae.engine import SCAE

PROTOCOLS = ("loso", "lodo")  # and "split", with a training set of its own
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
# the fractions of each test demonstration ``--early`` ranks (of its frames, or of its
# segments at the symbolic level); the last is the whole demonstration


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
    # with ``open_set``: each intent left out of training in turn (:func:`open_set`)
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
        tag = " [SYNTHETIC DATA]" if self.synthetic else ""
        correct = sum(p["correct"] for p in self.per_intent.values())
        baseline = sum(f["baseline_correct"] for f in self.folds)

        def cell(right: int, n: int) -> str:
            return f"{right}/{n} = {100 * right / n:5.1f}%" if n else "-"

        lines = [
            f"{self.protocol} / {self.level} / {self.method}{tag}: {correct}/{self.n} correct "
            f"= {100 * self.accuracy:.1f}%  (skipped {self.skipped}); baseline "
            f"({self.baseline}): {baseline}/{self.n} = {100 * self.baseline_accuracy:.1f}%",
        ]
        if self.protocol != "lodo":
            lines.append(f"{'test':<12}{'trained on':<24}{self.method:>20}{'baseline':>20}")
            for f in self.folds:
                lines.append(
                    f"{f['test']:<12}{'+'.join(f['train']):<24}"
                    f"{cell(f['correct'], f['n']):>20}"
                    f"{cell(f['baseline_correct'], f['n']):>20}"
                )
        if self.swapped and self.swapped["n"]:
            w = self.swapped
            lines.append(
                f"objects swapped for others of the same use: {w['correct_swapped']}/{w['n']} "
                f"right (as recorded {w['correct_as_recorded']}/{w['n']}; {w['changed']} "
                "answers changed)"
            )
        if self.open_set and self.open_set["novel"]:
            o = self.open_set
            lines.append(
                f"open set (each intent left out of training in turn): {o['none_of_these']}/"
                f"{o['novel']} = {o['none_of_these_share']:.1%} of a left-out intent's "
                f"demonstrations answered none of these; accuracy on the other intents "
                f"{o['accuracy_with_rule']:.1%} with that answer, {o['accuracy_without_rule']:.1%} "
                "without"
            )
        if self.calibration and self.calibration["with_confidence"]:
            c = self.calibration
            share = c["decided_accuracy"]
            lines.append(
                f"confidence: expected calibration error {c['ece']:.3f}; decided "
                f"{c['decided']}/{self.n} = {c['decided_share']:.1%}, of which right "
                + (
                    f"{c['decided_right']}/{c['decided']} = {share:.1%}"
                    if share is not None
                    else "-"
                )
                + f" (decided from confidence {c['decide_at']:.2f})"
            )
        lines.append(f"{'intent':<22}{'n':>4}{'correct':>9}")
        for intent, row in sorted(self.per_intent.items()):
            lines.append(f"{intent:<22}{row['n']:>4}{row['correct']:>9}")
        if self.early:
            lines.append(
                f"{'observed':<12}" + "".join(f"{f:>8.0%}" for f in self.early["fractions"])
            )
            lines.append(
                f"{'accuracy':<12}" + "".join(f"{a:>8.1%}" for a in self.early["accuracy"])
            )
            lines.append(
                f"{'decided':<12}" + "".join(f"{a:>8.1%}" for a in self.early["decided_share"])
            )
            lines.append(
                f"{'  right':<12}"
                + "".join(
                    "       -" if a is None else f"{a:>8.1%}"
                    for a in self.early["decided_accuracy"]
                )
            )
            lines.append(
                f"median fraction observed when the top intent becomes right and stays right: "
                f"{self.early['median_decided_fraction']:.1%} ({self.early['never_decided']} "
                f"of {self.early['n']} wrong on the whole demonstration, counted as 100%)"
            )
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)

    def to_json(self) -> dict:
        return asdict(self) | {
            "baseline": {"name": self.baseline, "accuracy": self.baseline_accuracy}
        }


def folds_of(demos: Sequence[Demonstration], protocol: str) -> tuple[str, list[list[int]]]:
    """The protocol actually used and the test indices of each fold."""
    if protocol not in PROTOCOLS:
        raise ValueError(f"unknown protocol {protocol!r}; use one of {PROTOCOLS}")
    subjects = sorted({d.subject or "unknown" for d in demos})
    if protocol == "loso" and len(subjects) > 1:
        return "loso", [
            [i for i, d in enumerate(demos) if (d.subject or "unknown") == s] for s in subjects
        ]
    return "lodo", [[i] for i in range(len(demos))]


def evaluate(
    demos: Sequence[Demonstration],
    *,
    protocol: str = "loso",
    level: str = "symbolic",
    method: str = "likelihood",
    ontology: OntologyKB | None = None,
    mln_folds: int = 5,
    recognizer: Callable[[], IntentRecognizer | NearestNeighbour] | None = None,
    progress: bool = True,
    synthetic: bool = False,
    cross_fit: bool = False,
    jobs: int | None = None,
    train: Sequence[Demonstration] | None = None,
    early: bool = False,
    open_set: bool = False,
    swap_objects: bool = False,
) -> EvaluationResult:
    """Cross-validated recognition accuracy of ``method`` at ``level``, with the plain
    nearest-neighbour baseline of the level (:func:`baseline_bag`) on the same folds.

    ``train``: learn from these demonstrations (the MLN too, below the symbolic level) and
    test on ``demos``, one fold (protocol ``split``), instead of cross-validating ``demos``.

    ``jobs``: below the symbolic level, how many folds' MLNs are learned at once, each in a
    process of its own (default: one per CPU).

    ``cross_fit``: below the symbolic level, infer each training demonstration's trajectory
    with an MLN that did not see its labels either (one more MLN per pair of groups), so the
    recognizer learns from trajectories as noisy as the test one's.

    ``early``: also rank every test demonstration after each of :data:`EARLY_FRACTIONS` of
    it (:func:`prefix`), with the fold's model learned from whole training demonstrations,
    into ``EvaluationResult.early`` (:func:`early_summary`); below the symbolic level each
    prefix is inferred by SCAE and the fold's MLN again, so this costs several inferences
    per test demonstration.

    ``open_set``: also, in every fold, leave each training intent out in turn and answer the
    fold's test demonstrations with that model: how many of the left-out intent's are
    answered "none of these", and the accuracy on the others with and without that answer
    (:func:`open_set_summary`).

    ``swap_objects``: also rank every test demonstration whose objects can be swapped for
    other types that offer the same affordances (:func:`same_use_swap`), preferring types
    the fold's training demonstrations of its intent did not use: a recognizer that changes
    its answer then has learned the objects, not the intent (``EvaluationResult.swapped``).
    """
    if level not in LEVELS:
        raise ValueError(f"unknown level {level!r}; use one of {LEVELS}")
    if jobs is not None and jobs < 1:
        raise ValueError(f"jobs must be at least 1 (got {jobs}); 1 learns one MLN at a time")
    if recognizer is None and method == "nn":
        recognizer = NearestNeighbour  # a baseline, not the paper's method
    make: Callable[[], IntentRecognizer | NearestNeighbour] = recognizer or (
        lambda: IntentRecognizer(method=method)
    )
    usable = [d for d in demos if eligible(d, level)]
    skipped = len(demos) - len(usable)
    notes = []
    if skipped:
        notes.append(
            f"{skipped} demonstrations lack an intent or the {LEVEL_PARTS[level]} the "
            f"{level} level needs and were not tested"
        )
    # Below the symbolic level a demonstration without the level's part but with labelled
    # segments still shows the recognizer what its intent does, from its labels (never tested)
    labelled_only = (
        []
        if level == "symbolic"
        else [
            d
            for d in (demos if train is None else train)
            if not eligible(d, level) and eligible(d, "symbolic")
        ]
    )
    if labelled_only:
        notes.append(
            f"{len(labelled_only)} training demonstrations without "
            f"{LEVEL_PARTS[level]} were learned from at the symbolic level (their "
            f"labels), each in the folds that do not test its subject"
        )
    if train is not None:
        training = [d for d in train if eligible(d, level)]
        if len(training) < len(train):
            notes.append(
                f"{len(train) - len(training)} training demonstrations lack an intent "
                f"or the {LEVEL_PARTS[level]} and were not learned from"
            )
        if not training or not usable:
            which = "training" if not training else "test"
            raise ValueError(
                f"no {which} demonstration carries an intent and the "
                f"{LEVEL_PARTS[level]} the {level} level needs"
            )
        shared = sorted({d.id for d in training} & {d.id for d in usable})
        if shared:
            notes.append(
                f"{len(shared)} test demonstrations are among the training ones "
                f"(first: {shared[0]}): those are not held out"
            )
        usable = training + usable
        used, folds = "split", [list(range(len(training), len(usable)))]
    elif len(usable) < 2:
        elsewhere = [
            f"--level {other} ({n})"
            for other in LEVELS
            if other != level and (n := sum(eligible(d, other) for d in demos)) >= 2
        ]
        hint = f"; these could be evaluated with {' or '.join(elsewhere)}" if elsewhere else ""
        raise ValueError(
            f"{len(usable)} of {len(demos)} demonstrations carry an intent and the "
            f"{LEVEL_PARTS[level]} the {level} level needs: nothing to cross-validate{hint}"
        )
    else:
        used, folds = folds_of(usable, protocol)
        if used != protocol:
            notes.append(
                "a single subject: leave-one-demonstration-out instead of leave-one-subject-out"
            )
    ontology = ontology or OntologyKB.load()
    if level != "symbolic":
        unoffered = unoffered_labels(usable, ontology)
        if unoffered:
            notes.append(
                f"{len(unoffered)} labelled affordances are ones O-PrO says the "
                f"object's type does not offer, so never inferred; first: "
                f"{unoffered[0]}"
            )
    # the committed Advisor, for what does not depend on a fold: the objects' O-PrO classes
    # of labelled trajectories and the State advice of the baseline's metric relations
    reader = SCAE(Advisor.load(ontology=ontology))
    trajectories, scaes = _trajectories(
        usable,
        folds,
        used,
        level,
        ontology,
        reader,
        mln_folds,
        progress,
        cross_fit,
        jobs or os.cpu_count() or 1,
    )
    from_labels = [reader.trajectory(d, "symbolic") for d in labelled_only]
    bags = baseline_bags(usable, level, reader)
    predictions: list[Prediction] = []
    left_out: list[LeftOutAnswer] = []
    swaps: list[tuple[bool, bool]] = []  # (right as recorded, right with objects swapped)
    seen: dict[str, list[EarlyAnswer]] = {}
    fold_rows = []
    bar = tqdm(
        total=sum(map(len, folds)),
        desc=f"{used}/{level}/{method}",
        disable=not progress,
        unit="demo",
    )
    for k, test in enumerate(folds):
        test_set = set(test)
        train_idx = [i for i in range(len(usable)) if i not in test_set]
        intents = [usable[i].labelled_intent for i in train_idx]
        tested = {usable[i].subject for i in test} if used == "loso" else set()
        extra = [j for j, d in enumerate(labelled_only) if d.subject not in tested]
        fold_training = (
            [trajectories[k][i] for i in train_idx] + [from_labels[j] for j in extra],
            intents + [labelled_only[j].labelled_intent for j in extra],
            [usable[i].subject or "unknown" for i in train_idx]
            + [labelled_only[j].subject or "unknown" for j in extra],
        )
        model = make().fit(*fold_training)
        used_types = _types_by_intent(
            [usable[i] for i in train_idx] + [labelled_only[j] for j in extra]
        )
        baseline = CosineNearestNeighbour().fit([bags[i] for i in train_idx], intents)
        correct = baseline_correct = 0
        for i in test:
            recognition = model.rank(trajectories[k][i], method)
            ranking = recognition.ranking
            best = ranking.best
            predicted = ranking.ranked[0][0]
            ok = best == (usable[i].intent,)
            if swap_objects:
                swapped = same_use_swap(usable[i], used_types, ontology)
                if swapped is not None:
                    seen_as = (
                        reader.trajectory(swapped, "symbolic")
                        if level == "symbolic"
                        else (scaes[k] or reader).trajectory(swapped.without_labels(), level)
                    )
                    swaps.append(
                        (ok, model.rank(seen_as, method).ranking.best == (usable[i].intent,))
                    )
            if early:
                seen[usable[i].id] = [
                    top_of(model, method, t)
                    for t in prefix_trajectories(
                        trajectories[k][i], usable[i], level, scaes[k], EARLY_FRACTIONS
                    )
                ]
            correct += ok
            baseline_correct += baseline.predict(bags[i]) == usable[i].intent
            predictions.append(
                Prediction(
                    usable[i].id,
                    usable[i].subject or "unknown",
                    usable[i].labelled_intent,
                    predicted,
                    [b for b in best if b != predicted],
                    ok,
                    ranking.scores,
                    recognition.confidence,
                    recognition.decided,
                    recognition.undecided,
                )
            )
            bar.update()
        if open_set:
            left_out += _left_out_answers(
                make,
                fold_training,
                [(trajectories[k][i], usable[i].labelled_intent) for i in test],
                method,
            )
        fold_rows.append(
            {
                "test": _fold_name(used, usable[test[0]]),
                "train": sorted(
                    {usable[i].subject or "unknown" for i in train_idx}
                    | {labelled_only[j].subject or "unknown" for j in extra}
                ),
                "n": len(test),
                "correct": correct,
                "accuracy": correct / len(test),
                "baseline_correct": baseline_correct,
                "baseline_accuracy": baseline_correct / len(test),
            }
        )
    bar.close()
    # The rewards to show: each intent learned from all the evaluated demonstrations (the
    # training ones of a split), by the evaluated recognizer (a baseline learns none, so the
    # default one shows them).
    shown = make()
    learned = range(len(usable)) if used != "split" else range(folds[0][0])
    final = (shown if isinstance(shown, IntentRecognizer) else IntentRecognizer()).fit(
        [trajectories[0][i] for i in learned], [usable[i].labelled_intent for i in learned]
    )
    result = _summarise(
        used, level, method, predictions, fold_rows, skipped, notes, synthetic, final
    )
    result.requested = protocol if train is None and used != protocol else None
    result.weights_from = _weights_from(used, level, [usable[i] for i in learned], fold_rows[0])
    result.calibration = confidence_summary(predictions)
    if open_set:
        result.open_set = open_set_summary(left_out)
    if swap_objects:
        result.swapped = {
            "n": len(swaps),
            "correct_as_recorded": sum(a for a, _ in swaps),
            "correct_swapped": sum(b for _, b in swaps),
            "changed": sum(a != b for a, b in swaps),
        }
    if early:
        truth = {p.id: p.intent for p in predictions}
        result.early = early_summary(EARLY_FRACTIONS, truth, seen)
    return result


def _types_by_intent(demos: Sequence[Demonstration]) -> dict[str, set[str]]:
    used: dict[str, set[str]] = defaultdict(set)
    for d in demos:
        used[d.labelled_intent] |= {o.type for o in d.objects}
    return used


def same_use_swap(
    demo: Demonstration, used: dict[str, set[str]], ontology: OntologyKB
) -> Demonstration | None:
    """``demo`` with each object's type replaced by another type O-PrO says offers the same
    affordances, one that the training demonstrations of its intent did not use when there
    is one (the first by name, so the swap is reproducible); None when no object has such a
    type."""
    offers = {t: ontology.object(t).affordances for t in ontology.known_types}
    seen = used.get(demo.labelled_intent, set())
    objects = []
    for o in demo.objects:
        alike = sorted(t for t in offers if t != o.type and offers[t] == offers.get(o.type))
        unused = [t for t in alike if t not in seen]
        objects.append(o.model_copy(update={"type": (unused or alike or [o.type])[0]}))
    if [o.type for o in objects] == [o.type for o in demo.objects]:
        return None
    return demo.model_copy(update={"objects": objects})


@dataclass(frozen=True)
class LeftOutAnswer:
    """A test demonstration answered by a model that left ``left_out`` out of training."""

    left_out: str
    intent: str
    none_of_these: bool
    top_right: bool


def _left_out_answers(
    make: Callable[[], IntentRecognizer | NearestNeighbour],
    training: tuple[list[SymbolicTrajectory], list[str], list[str]],
    tests: Sequence[tuple[SymbolicTrajectory, str]],
    method: str,
) -> list[LeftOutAnswer]:
    """The answers to ``tests`` of a model fitted without each training intent in turn."""
    trajectories, intents, groups = training
    answers = []
    for intent in sorted(set(intents)):
        kept = [i for i, y in enumerate(intents) if y != intent]
        if len({intents[i] for i in kept}) < 2:
            continue
        model = make().fit(
            [trajectories[i] for i in kept], [intents[i] for i in kept], [groups[i] for i in kept]
        )
        for trajectory, truth in tests:
            recognition = model.rank(trajectory, method)
            answers.append(
                LeftOutAnswer(
                    intent,
                    truth,
                    recognition.none_of_these,
                    recognition.ranking.best == (truth,),
                )
            )
    return answers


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


def _fold_name(protocol: str, first: Demonstration) -> str:
    return {"loso": first.subject or "unknown", "lodo": first.id}.get(protocol, "test set")


def baseline_bags(demos: Sequence[Demonstration], level: str, reader: SCAE) -> list[Counter[str]]:
    """What the level's plain baseline compares (:mod:`service.baselines`): label bags at
    the symbolic level, relation statistics below it (of the relations SCAE abstracts from
    the metric frames with the State advice, at the metric level)."""
    if level == "symbolic":
        return [label_bag(d) for d in demos]
    if level == "qualitative":
        return [relation_bag(d, d.relations or []) for d in demos]
    return [relation_bag(d, reader.relations(d, "metric")) for d in demos]


def _trajectories(
    usable: Sequence[Demonstration],
    folds: list[list[int]],
    protocol: str,
    level: str,
    ontology: OntologyKB,
    reader: SCAE,
    mln_folds: int,
    progress: bool,
    cross_fit: bool = False,
    jobs: int = 1,
) -> tuple[list[list[SymbolicTrajectory]], list[SCAE | None]]:
    """Per fold, the symbolic trajectory of every usable demonstration at ``level``, and the
    SCAE (with the MLN learned without the fold's test group) that inferred the test ones,
    to infer parts of them again (None at the symbolic level, which reads labels)."""
    if level == "symbolic":
        return [[reader.trajectory(d, "symbolic") for d in usable]] * len(folds), [None] * len(
            folds
        )
    # Each fold's MLN is learned from a group of training demonstrations: the other subjects
    # (loso), the other `mln_folds` groups of demonstrations (lodo), the training set (split).
    if protocol == "loso":
        groups = folds
    elif protocol == "split":
        in_test = set(folds[0])
        groups = [[i for i in range(len(usable)) if i not in in_test], folds[0]]
    else:
        n_groups = max(2, min(mln_folds, len(usable)))
        groups = [list(range(g, len(usable), n_groups)) for g in range(n_groups)]
    group_of = {i: g for g, members in enumerate(groups) for i in members}
    cross_fit = cross_fit and len(groups) >= 3  # two groups leave nothing to cross-fit on
    advisors: dict[frozenset[int], SCAE | None] = {}

    def training_without(held_out: frozenset[int]) -> list[Demonstration]:
        return [d for i, d in enumerate(usable) if group_of[i] not in held_out]

    def scae_without(held_out: frozenset[int]) -> SCAE | None:
        """SCAE with the MLN learned on every group but ``held_out`` (memoised; None when
        that leaves no labelled segment to learn from)."""
        if held_out not in advisors:
            try:
                advisors[held_out] = SCAE(learned_advisor(ontology, training_without(held_out)))
            except ValueError:
                advisors[held_out] = None
        return advisors[held_out]

    tested = sorted({group_of[fold[0]] for fold in folds})  # a split's training set is not
    held_outs = [frozenset({g}) for g in tested]
    if cross_fit:
        held_outs += [frozenset({g, h}) for g in tested for h in range(len(groups)) if h != g]
    learn_folds(ontology, [training_without(h) for h in held_outs], jobs, progress)
    per_group: dict[int, list[SymbolicTrajectory]] = {}
    own_of: dict[int, SCAE] = {}
    for g in tqdm(tested, desc=f"MLN per fold ({level})", disable=not progress, unit="fold"):
        # The test group's demonstrations are inferred by the MLN learned without them. So
        # that the recognizer learns from trajectories as noisy as those it is tested on,
        # each training demonstration is inferred by an MLN that did not see its labels
        # either (learned without its own group and the test group); with cross_fit=False,
        # or if nothing is left to learn from, by the test group's MLN, which saw them.
        own = scae_without(frozenset({g}))
        if own is None:
            raise ValueError("no labelled segments with relations to learn the MLN from")
        own_of[g] = own
        per_group[g] = []
        for i, d in enumerate(usable):
            scae = scae_without(frozenset({g, group_of[i]})) if cross_fit else None
            per_group[g].append((scae or own).trajectory(d.without_labels(), level))
    return (
        [per_group[group_of[fold[0]]] for fold in folds],
        [own_of[group_of[fold[0]]] for fold in folds],
    )


def _summarise(
    protocol: str,
    level: str,
    method: str,
    predictions: list[Prediction],
    folds: list[dict[str, Any]],
    skipped: int,
    notes: list[str],
    synthetic: bool,
    model: IntentRecognizer | None,
) -> EvaluationResult:
    per_intent: dict[str, dict[str, int]] = defaultdict(lambda: {"n": 0, "correct": 0})
    confusion: dict[str, Counter[str]] = defaultdict(Counter)
    for p in predictions:
        per_intent[p.intent]["n"] += 1
        per_intent[p.intent]["correct"] += int(p.correct)
        confusion[p.intent][label_of(p.predicted, p.tied_with)] += 1
    n = len(predictions)
    weights = {}
    if model is not None:
        weights = {
            i: dict(zip(model.feature_names_, w.round(4).tolist(), strict=True))
            for i, w in model.weights_.items()
        }
    return EvaluationResult(
        protocol,
        level,
        method,
        n,
        skipped,
        sum(p.correct for p in predictions) / n if n else 0.0,
        dict(per_intent),
        {t: dict(c) for t, c in confusion.items()},
        folds,
        predictions,
        notes,
        synthetic,
        weights,
    )


def write_json(result: EvaluationResult, path: str | Path) -> None:
    Path(path).write_text(json.dumps(result.to_json(), indent=2))

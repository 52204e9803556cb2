"""Which demonstrations an evaluation trains and tests on in each fold (:class:`FoldPlan`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from service.advisor.ontology import OntologyKB
from service.advisor.reasoner import unoffered_labels
from service.demonstration import Demonstration
from service.domain import LEVELS
from service.evaluation.options import EvaluationOptions
from service.models import LEVEL_PARTS, eligible

PROTOCOLS = ("loso", "lodo")  # and "split", with a training set of its own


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


@dataclass(frozen=True)
class FoldPlan:
    """The folds of an evaluation: each tests some of ``demos`` and trains on the others.

    ``demos`` are those evaluated (under ``split``, the training set first, then the test
    set); ``labelled_only`` are, below the symbolic level, demonstrations without the
    level's part but with labelled segments: each fold that does not test their subject also
    learns from their labels, and they are never tested.
    """

    protocol: str  # the one used: loso, lodo or split
    demos: list[Demonstration]
    tests: list[list[int]]  # per fold, the indices in ``demos`` it tests
    labelled_only: list[Demonstration]
    skipped: int  # demonstrations without an intent or the level's part
    notes: list[str]

    def training(self, fold: int) -> list[int]:
        """The indices in ``demos`` that ``fold`` learns from."""
        tested = set(self.tests[fold])
        return [i for i in range(len(self.demos)) if i not in tested]

    def labelled_only_in(self, fold: int) -> list[int]:
        """The indices in ``labelled_only`` that ``fold`` learns from: all but those of the
        subject it tests (under loso)."""
        tested = (
            {self.demos[i].subject for i in self.tests[fold]} if self.protocol == "loso" else set()
        )
        return [j for j, d in enumerate(self.labelled_only) if d.subject not in tested]

    def name(self, fold: int) -> str:
        """The subject a loso fold tests, the demonstration a lodo fold tests."""
        first = self.demos[self.tests[fold][0]]
        return {"loso": first.subject or "unknown", "lodo": first.id}.get(self.protocol, "test set")

    @property
    def learned_for_weights(self) -> range:
        """The demonstrations whose rewards the result shows: all evaluated (the training set
        of a split)."""
        return range(len(self.demos)) if self.protocol != "split" else range(self.tests[0][0])

    def mln_groups(self, mln_folds: int) -> list[list[int]]:
        """The groups of ``demos`` each fold's MLN is learned without one of: the subjects
        (loso), ``mln_folds`` groups of demonstrations (lodo), the training and test sets
        (split)."""
        if self.protocol == "loso":
            return self.tests
        if self.protocol == "split":
            in_test = set(self.tests[0])
            return [[i for i in range(len(self.demos)) if i not in in_test], self.tests[0]]
        n_groups = max(2, min(mln_folds, len(self.demos)))
        return [list(range(g, len(self.demos), n_groups)) for g in range(n_groups)]


def plan_folds(
    demos: Sequence[Demonstration],
    options: EvaluationOptions,
    train: Sequence[Demonstration] | None = None,
) -> FoldPlan:
    """The folds that test ``demos`` at ``options.level``: cross-validated under
    ``options.protocol``, or, with ``train``, one fold that learns from it (``split``)."""
    level = options.level
    usable = [d for d in demos if eligible(d, level)]
    skipped = len(demos) - len(usable)
    notes = []
    if skipped:
        notes.append(
            f"{skipped} demonstrations lack an intent or the {LEVEL_PARTS[level]} the "
            f"{level} level needs and were not tested"
        )
    labelled_only = _labelled_only(demos if train is None else train, level)
    if labelled_only:
        notes.append(
            f"{len(labelled_only)} training demonstrations without "
            f"{LEVEL_PARTS[level]} were learned from at the symbolic level (their "
            f"labels), each in the folds that do not test its subject"
        )
    if train is not None:
        evaluated, tests, split_notes = _split(train, usable, level)
        return FoldPlan("split", evaluated, tests, labelled_only, skipped, notes + split_notes)
    used, tests, fold_notes = _cross_validation(demos, usable, level, options.protocol)
    return FoldPlan(used, usable, tests, labelled_only, skipped, notes + fold_notes)


def _labelled_only(demos: Sequence[Demonstration], level: str) -> list[Demonstration]:
    """Below the symbolic level, the demonstrations without the level's part but with
    labelled segments: they still show the recognizer what their intent does (never
    tested)."""
    if level == "symbolic":
        return []
    return [d for d in demos if not eligible(d, level) and eligible(d, "symbolic")]


def _split(
    train: Sequence[Demonstration], usable: list[Demonstration], level: str
) -> tuple[list[Demonstration], list[list[int]], list[str]]:
    """The demonstrations of a split (the training ones, then the tested ones), its one
    fold, and its notes."""
    notes = []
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
    evaluated = training + usable
    return evaluated, [list(range(len(training), len(evaluated)))], notes


def _cross_validation(
    demos: Sequence[Demonstration], usable: list[Demonstration], level: str, protocol: str
) -> tuple[str, list[list[int]], list[str]]:
    """The protocol used, the folds and the notes of cross-validating ``usable``."""
    if len(usable) < 2:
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
    used, tests = folds_of(usable, protocol)
    if used == protocol:
        return used, tests, []
    return (
        used,
        tests,
        ["a single subject: leave-one-demonstration-out instead of leave-one-subject-out"],
    )


def unoffered_notes(plan: FoldPlan, level: str, ontology: OntologyKB) -> list[str]:
    """Below the symbolic level, a note on the labelled affordances O-PrO says the object's
    type does not offer, which the MLN therefore never infers."""
    if level == "symbolic":
        return []
    unoffered = unoffered_labels(plan.demos, ontology)
    if not unoffered:
        return []
    return [
        f"{len(unoffered)} labelled affordances are ones O-PrO says the "
        f"object's type does not offer, so never inferred; first: "
        f"{unoffered[0]}"
    ]

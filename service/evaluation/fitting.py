"""Each fold's work: its trajectories (below the symbolic level, as its own MLN infers them),
its recognizer fitted on its training demonstrations, and its test demonstrations ranked."""

from __future__ import annotations

import os
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from tqdm import tqdm

from service.advisor.in_process import InProcessAdvisor
from service.advisor.ontology import OntologyKB
from service.baselines import CosineNearestNeighbour, label_bag, relation_bag
from service.demonstration import Demonstration
from service.domain import SymbolicTrajectory
from service.early import EARLY_FRACTIONS, prefix_trajectories, top_of
from service.evaluation.fold_networks import HeldOutReaders, learn_folds
from service.evaluation.folds import FoldPlan
from service.evaluation.options import EvaluationOptions, Recognizer
from service.evaluation.summary import FoldOutcome, LeftOutAnswer, Prediction
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE

#: A fold's training set: trajectories, their intents and their groups (subjects).
TrainingSet = tuple[list[SymbolicTrajectory], list[str], list[str]]


@dataclass(frozen=True)
class FoldInputs:
    """What the folds read besides the plan."""

    plan: FoldPlan
    # per fold, the trajectory of every evaluated demonstration, and the SCAE (with the MLN
    # learned without the fold's test group) that inferred the test ones, to infer parts of
    # them again (None at the symbolic level, which reads labels)
    trajectories: list[list[SymbolicTrajectory]]
    readers: list[SCAE | None]
    from_labels: list[SymbolicTrajectory]  # of plan.labelled_only
    bags: list[Counter[str]]  # what the level's baseline compares, per evaluated demonstration
    reader: SCAE  # with the committed Advisor
    ontology: OntologyKB


def prepare_folds(plan: FoldPlan, options: EvaluationOptions, ontology: OntologyKB) -> FoldInputs:
    """The trajectories and baseline bags every fold reads."""
    # the committed Advisor, for what does not depend on a fold: the objects' O-PrO classes
    # of labelled trajectories and the State advice of the baseline's metric relations
    reader = SCAE(InProcessAdvisor.load(ontology=ontology))
    trajectories, readers = fold_trajectories(plan, options, ontology, reader)
    return FoldInputs(
        plan,
        trajectories,
        readers,
        [reader.trajectory(d, "symbolic") for d in plan.labelled_only],
        baseline_bags(plan.demos, options.level, reader),
        reader,
        ontology,
    )


def baseline_bags(demos: Sequence[Demonstration], level: str, reader: SCAE) -> list[Counter[str]]:
    """What the level's plain baseline compares (:mod:`service.baselines`): label bags at
    the symbolic level, relation statistics below it (of the relations SCAE abstracts from
    the metric frames with the State advice, at the metric level)."""
    if level == "symbolic":
        return [label_bag(d) for d in demos]
    if level == "qualitative":
        return [relation_bag(d, d.relations or []) for d in demos]
    return [relation_bag(d, reader.relations(d, "metric")) for d in demos]


def fold_trajectories(
    plan: FoldPlan, options: EvaluationOptions, ontology: OntologyKB, reader: SCAE
) -> tuple[list[list[SymbolicTrajectory]], list[SCAE | None]]:
    """Per fold, the symbolic trajectory of every evaluated demonstration at the level, and
    the SCAE that inferred the test ones (None at the symbolic level)."""
    level, n_folds = options.level, len(plan.tests)
    if level == "symbolic":
        return [[reader.trajectory(d, "symbolic") for d in plan.demos]] * n_folds, [None] * n_folds
    readers = HeldOutReaders(ontology, plan.demos, plan.mln_groups(options.mln_folds))
    # two groups leave nothing to cross-fit on
    cross_fit = options.cross_fit and len(readers.groups) >= 3
    tested = sorted({readers.group_of[test[0]] for test in plan.tests})  # not a split's training
    held_outs = [frozenset({g}) for g in tested]
    if cross_fit:
        held_outs += [
            frozenset({g, h}) for g in tested for h in range(len(readers.groups)) if h != g
        ]
    jobs = options.jobs or os.cpu_count() or 1
    learn_folds(ontology, [readers.training_without(h) for h in held_outs], jobs, options.progress)
    inferred = {
        g: _inferred_without(readers, g, level, cross_fit)
        for g in tqdm(
            tested, desc=f"MLN per fold ({level})", disable=not options.progress, unit="fold"
        )
    }
    groups = [readers.group_of[test[0]] for test in plan.tests]
    return [inferred[g][0] for g in groups], [inferred[g][1] for g in groups]


def _inferred_without(
    readers: HeldOutReaders, group: int, level: str, cross_fit: bool
) -> tuple[list[SymbolicTrajectory], SCAE]:
    """Every demonstration's trajectory in the fold that tests ``group``, and the SCAE with
    the MLN learned without that group.

    The test group's demonstrations are inferred by the MLN learned without them. So that
    the recognizer learns from trajectories as noisy as those it is tested on, each training
    demonstration is inferred by an MLN that did not see its labels either (learned without
    its own group and the test group); with ``cross_fit`` False, or if nothing is left to
    learn from, by the test group's MLN, which saw them."""
    own = readers.without(frozenset({group}))
    if own is None:
        raise ValueError("no labelled segments with relations to learn the MLN from")
    trajectories = []
    for i, d in enumerate(readers.demos):
        scae = readers.without(frozenset({group, readers.group_of[i]})) if cross_fit else None
        trajectories.append((scae or own).trajectory(d.without_labels(), level))
    return trajectories, own


def fit_fold(inputs: FoldInputs, fold: int, options: EvaluationOptions, bar: tqdm) -> FoldOutcome:
    """Fit the fold's recognizer and the baseline on its training demonstrations and rank its
    test demonstrations with both."""
    plan, trajectories = inputs.plan, inputs.trajectories[fold]
    train_idx, extra = plan.training(fold), plan.labelled_only_in(fold)
    training = _training_set(inputs, fold, train_idx, extra)
    model = options.make_recognizer().fit(*training)
    used_types = _types_by_intent(
        [plan.demos[i] for i in train_idx] + [plan.labelled_only[j] for j in extra]
    )
    intents = [plan.demos[i].labelled_intent for i in train_idx]
    baseline = CosineNearestNeighbour().fit([inputs.bags[i] for i in train_idx], intents)
    outcome = FoldOutcome([], {})
    baseline_correct = 0
    for i in plan.tests[fold]:
        demo = plan.demos[i]
        prediction = _predict(model, trajectories[i], demo, options.method)
        if options.swap_objects:
            swapped = _right_swapped(inputs, fold, model, demo, used_types, options)
            if swapped is not None:
                outcome.swaps.append((prediction.correct, swapped))
        if options.early:
            prefixes = prefix_trajectories(
                trajectories[i],
                demo,
                options.level,
                inputs.readers[fold],
                EARLY_FRACTIONS,
                options.world,
            )
            outcome.early[demo.id] = [top_of(model, options.method, t) for t in prefixes]
        baseline_correct += baseline.predict(inputs.bags[i]) == demo.intent
        outcome.predictions.append(prediction)
        bar.update()
    if options.open_set:
        tests = [(trajectories[i], plan.demos[i].labelled_intent) for i in plan.tests[fold]]
        outcome.left_out = _left_out_answers(options, training, tests)
    outcome.row = _fold_row(plan, fold, train_idx, extra, outcome.predictions, baseline_correct)
    return outcome


def _training_set(
    inputs: FoldInputs, fold: int, train_idx: list[int], extra: list[int]
) -> TrainingSet:
    """The fold's training demonstrations (their trajectories as the fold's MLN inferred
    them) and, after them, the labelled-only ones it learns from (their labels)."""
    plan = inputs.plan
    return (
        [inputs.trajectories[fold][i] for i in train_idx] + [inputs.from_labels[j] for j in extra],
        [plan.demos[i].labelled_intent for i in train_idx]
        + [plan.labelled_only[j].labelled_intent for j in extra],
        [plan.demos[i].subject or "unknown" for i in train_idx]
        + [plan.labelled_only[j].subject or "unknown" for j in extra],
    )


def _predict(
    model: Recognizer, trajectory: SymbolicTrajectory, demo: Demonstration, method: str
) -> Prediction:
    recognition = model.rank(trajectory, method)
    ranking = recognition.ranking
    best = ranking.best
    predicted = ranking.ranked[0][0]
    return Prediction(
        demo.id,
        demo.subject or "unknown",
        demo.labelled_intent,
        predicted,
        [b for b in best if b != predicted],
        best == (demo.intent,),
        ranking.scores,
        recognition.confidence,
        recognition.decided,
        recognition.undecided,
    )


def _fold_row(
    plan: FoldPlan,
    fold: int,
    train_idx: list[int],
    extra: list[int],
    predictions: list[Prediction],
    baseline_correct: int,
) -> dict[str, Any]:
    """The fold's line of the result's fold table."""
    n = len(plan.tests[fold])
    correct = sum(p.correct for p in predictions)
    return {
        "test": plan.name(fold),
        "train": sorted(
            {plan.demos[i].subject or "unknown" for i in train_idx}
            | {plan.labelled_only[j].subject or "unknown" for j in extra}
        ),
        "n": n,
        "correct": correct,
        "accuracy": correct / n,
        "baseline_correct": baseline_correct,
        "baseline_accuracy": baseline_correct / n,
    }


def _types_by_intent(demos: Sequence[Demonstration]) -> dict[str, set[str]]:
    used: dict[str, set[str]] = defaultdict(set)
    for d in demos:
        used[d.labelled_intent] |= {o.type for o in d.objects}
    return used


def _right_swapped(
    inputs: FoldInputs,
    fold: int,
    model: Recognizer,
    demo: Demonstration,
    used_types: dict[str, set[str]],
    options: EvaluationOptions,
) -> bool | None:
    """Whether the fold's model still answers ``demo`` right with its objects swapped for
    others of the same use (:func:`same_use_swap`); None when it has no such objects."""
    swapped = same_use_swap(demo, used_types, inputs.ontology)
    if swapped is None:
        return None
    if options.level == "symbolic":
        seen_as = inputs.reader.trajectory(swapped, "symbolic")
    else:
        reader = inputs.readers[fold] or inputs.reader
        seen_as = reader.trajectory(swapped.without_labels(), options.level)
    return model.rank(seen_as, options.method).ranking.best == (demo.intent,)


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


def _left_out_answers(
    options: EvaluationOptions,
    training: TrainingSet,
    tests: Sequence[tuple[SymbolicTrajectory, str]],
) -> list[LeftOutAnswer]:
    """The answers to ``tests`` of a model fitted without each training intent in turn."""
    trajectories, intents, groups = training
    answers = []
    for intent in sorted(set(intents)):
        kept = [i for i, y in enumerate(intents) if y != intent]
        if len({intents[i] for i in kept}) < 2:
            continue
        model = options.make_recognizer().fit(
            [trajectories[i] for i in kept], [intents[i] for i in kept], [groups[i] for i in kept]
        )
        for trajectory, truth in tests:
            recognition = model.rank(trajectory, options.method)
            answers.append(
                LeftOutAnswer(
                    intent,
                    truth,
                    recognition.none_of_these,
                    recognition.ranking.best == (truth,),
                )
            )
    return answers


def shown_model(inputs: FoldInputs, options: EvaluationOptions) -> IntentRecognizer:
    """The model whose rewards the result shows: each intent learned from all the evaluated
    demonstrations (the training ones of a split), by the evaluated recognizer (a baseline
    learns none, so the default one shows them)."""
    shown = options.make_recognizer()
    learned = inputs.plan.learned_for_weights
    demos = inputs.plan.demos
    if not isinstance(shown, IntentRecognizer):
        shown = IntentRecognizer(world=options.world.name)
    return shown.fit(
        [inputs.trajectories[0][i] for i in learned], [demos[i].labelled_intent for i in learned]
    )

"""How an evaluation runs: the protocol, the level, the method and what it reports besides."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from service.baselines import NearestNeighbour
from service.domain import LEVELS
from service.recognizer import IntentRecognizer
from service.worlds import World, load_world

Recognizer = IntentRecognizer | NearestNeighbour


@dataclass(frozen=True)
class EvaluationOptions:
    """The options of :func:`service.evaluation.evaluate`.

    ``protocol``: ``loso`` (leave one subject out; a single subject falls back to ``lodo``)
    or ``lodo`` (leave one demonstration out); ignored with a training set of its own.

    ``recognizer``: makes the recognizer each fold fits (default: the paper's
    :class:`IntentRecognizer` ranking by ``method``; the 1-NN baseline for ``method="nn"``).

    ``mln_folds``: under ``lodo``, below the symbolic level, the MLN is learned this many
    times, each on the other groups of demonstrations.

    ``cross_fit``: below the symbolic level, infer each training demonstration's trajectory
    with an MLN that did not see its labels either (one more MLN per pair of groups), so the
    recognizer learns from trajectories as noisy as the test one's.

    ``jobs``: below the symbolic level, how many folds' MLNs are learned at once, each in a
    process of its own (default: one per CPU).

    ``early``: also rank every test demonstration after each of
    :data:`~service.early.EARLY_FRACTIONS` of it, with the fold's model learned from whole
    training demonstrations (``EvaluationResult.early``); below the symbolic level each
    prefix is inferred by SCAE and the fold's MLN again, so this costs several inferences
    per test demonstration.

    ``open_set``: also, in every fold, leave each training intent out in turn and answer the
    fold's test demonstrations with that model: how many of the left-out intent's are
    answered "none of these", and the accuracy on the others with and without that answer.

    ``swap_objects``: also rank every test demonstration whose objects can be swapped for
    other types that offer the same affordances, preferring types the fold's training
    demonstrations of its intent did not use: a recognizer that changes its answer then has
    learned the objects, not the intent (``EvaluationResult.swapped``).

    ``synthetic``: the data is synthetic (the report says so). ``progress``: show progress
    bars. ``world``: the world the demonstrations are of (default: CAD-120).
    """

    protocol: str = "loso"
    level: str = "symbolic"
    method: str = "likelihood"
    recognizer: Callable[[], Recognizer] | None = None
    mln_folds: int = 5
    cross_fit: bool = False
    jobs: int | None = None
    early: bool = False
    open_set: bool = False
    swap_objects: bool = False
    synthetic: bool = False
    progress: bool = True
    world: World = field(default_factory=load_world)

    def __post_init__(self) -> None:
        if self.level not in LEVELS:
            raise ValueError(f"unknown level {self.level!r}; use one of {LEVELS}")
        if self.jobs is not None and self.jobs < 1:
            raise ValueError(
                f"jobs must be at least 1 (got {self.jobs}); 1 learns one MLN at a time"
            )

    def make_recognizer(self) -> Recognizer:
        """A new, unfitted recognizer of the kind evaluated."""
        if self.recognizer is not None:
            return self.recognizer()
        if self.method == "nn":
            return NearestNeighbour()  # a baseline, not the paper's method
        return IntentRecognizer(method=self.method, world=self.world.name)

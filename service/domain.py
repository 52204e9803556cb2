"""The shared types every stage of the pipeline speaks, at the bottom of the layers.

A demonstration (:mod:`service.demonstration`) goes through SCAE, which summarises its
relations per symbolic state (:class:`SegmentSummary`) with the State advice's boundaries
(:class:`QDCBoundaries`, :class:`StateAdvice`), asks the Advisor what each state's action and
affordances are (:class:`ActionAdvice`), and puts out a :class:`SymbolicTrajectory` that the
learner turns into rewards. These types import nothing of the stages.

:class:`Advisor` is the one interface to the Advisor that every stage uses, wherever the
Advisor runs: in this process (:class:`service.advisor.in_process.InProcessAdvisor`) or in
another affirl service (:class:`service.advisor.remote.RemoteAdvisor`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal, Protocol, get_args

import numpy as np

if TYPE_CHECKING:
    from irl.camdp import CAMDP

#: The ranking methods of the recognizer (``irl.hir.ranking``).
Method = Literal["likelihood", "ahp"]
METHODS: tuple[str, ...] = get_args(Method)
#: What a stored model may be called (the store's file names and the API's paths use it).
MODEL_ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,63}$"


@dataclass(frozen=True)
class QDCBoundaries:
    """Upper bounds of touch, near and medium; in the unit of the frames they apply to."""

    touch: float
    near: float
    medium: float
    unit: str

    def __post_init__(self) -> None:
        if not 0 < self.touch < self.near < self.medium:
            raise ValueError(
                f"QDC boundaries must satisfy 0 < touch < near < medium, got "
                f"{self.touch}, {self.near}, {self.medium}"
            )

    @property
    def bounds(self) -> np.ndarray:
        return np.array([self.touch, self.near, self.medium])

    def as_dict(self) -> dict[str, float | str]:
        return {"unit": self.unit, "touch": self.touch, "near": self.near, "medium": self.medium}


# Defaults: a hand within 10 cm of an object's reference point is in contact with it (CAD-120
# tracks give box centres, not surfaces), within 40 cm it is close enough to reach.
DEFAULT_BOUNDARIES: dict[str, QDCBoundaries] = {
    "m": QDCBoundaries(0.10, 0.40, 0.80, "m"),
    "mm": QDCBoundaries(100.0, 400.0, 800.0, "mm"),
    # Kinect image (f = 525 px) at 2-3 m: 10 cm at the table spans about 18-26 px.
    "px": QDCBoundaries(25.0, 100.0, 200.0, "px"),
}


@dataclass(frozen=True)
class StateAdvice:
    vocabulary: tuple[str, ...]
    boundaries: QDCBoundaries

    def as_dict(self) -> dict[str, Any]:
        return {"vocabulary": list(self.vocabulary), "boundaries": self.boundaries.as_dict()}


@dataclass(frozen=True)
class ActionAdvice:
    action_marginals: dict[str, float]
    affordance_marginals: dict[str, dict[str, float]]
    seconds: float
    cached: bool

    @property
    def action(self) -> str:
        return max(self.action_marginals, key=self.action_marginals.__getitem__)

    def copy(self, **changes: Any) -> ActionAdvice:
        """A copy with its own marginal dicts (cached advices are shared; callers may change
        what they get)."""
        return replace(
            self,
            action_marginals=dict(self.action_marginals),
            affordance_marginals={o: dict(m) for o, m in self.affordance_marginals.items()},
            **changes,
        )

    def activated(self) -> dict[str, str]:
        """Each object's most probable affordance."""
        return {o: max(m, key=m.__getitem__) for o, m in self.affordance_marginals.items()}


@dataclass(frozen=True)
class ObjectSummary:
    """What one object's relations did across a segment (QDC names)."""

    hand_nearest: str
    hand_start: str
    hand_end: str
    head_nearest: str
    hand_contact_made: bool
    hand_contact_broken: bool
    approached: bool
    retreated: bool
    touches_object: bool
    object_contact_made: bool
    object_contact_broken: bool


@dataclass(frozen=True)
class SegmentSummary:
    start: int
    end: int
    objects: dict[str, ObjectSummary]

    def key(self) -> tuple[Any, ...]:
        """A canonical, hashable form: equal summaries are the same symbolic state."""
        return tuple(sorted((o, tuple(vars(s).values())) for o, s in self.objects.items()))


Source = Literal["label", "inference"]
Level = Literal["symbolic", "qualitative", "metric"]
LEVELS: tuple[str, ...] = get_args(Level)


@dataclass(frozen=True)
class SymbolicStep:
    """One temporal segment: the symbolic state it spans and what was done in it.

    ``affordances`` maps object ids to the affordance activated in the segment. At the
    qualitative and metric levels the Advisor infers the action and the affordances (the
    marginals are kept); at the symbolic level they are the demonstration's labels.
    """

    start: int
    end: int
    action: str
    affordances: dict[str, str]
    source: Source
    summary: SegmentSummary | None = None
    action_marginals: dict[str, float] | None = None
    affordance_marginals: dict[str, dict[str, float]] | None = None


@dataclass(frozen=True)
class SymbolicTrajectory:
    demonstration_id: str
    level: Level
    objects: dict[str, str]
    steps: tuple[SymbolicStep, ...]
    intent: str | None = field(default=None, compare=False)
    # objects of the demonstration the activity does not handle (RelationTracks.handled),
    # left out of ``objects`` and the states
    untouched: tuple[str, ...] = ()
    # each object's use, what O-PrO says its type offers (``Offers(movable,placeable)``: the
    # Advisor's background knowledge), when SCAE had an Advisor
    classes: dict[str, str] = field(default_factory=dict)
    # False for what is seen of a demonstration still going on (an early recognition's prefix,
    # a stream before its last chunk): its end is where observing stopped, not the
    # demonstrator, so it is no choice of theirs
    complete: bool = True

    @property
    def actions(self) -> list[str]:
        return [s.action for s in self.steps]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (summaries included as nested dicts)."""
        return {
            "demonstration_id": self.demonstration_id,
            "level": self.level,
            "objects": dict(self.objects),
            "untouched": list(self.untouched),
            "classes": dict(self.classes),
            "steps": [
                {k: v for k, v in asdict(step).items() if v is not None} for step in self.steps
            ],
        }


class Advisor(Protocol):
    """The Advisor (paper section 5.2.1), as SCAE, the learner, the recognizer and the service
    ask it: the State and Action advice SCAE grounds states and actions with, the Reward and
    Intent advice of the learner and the ranking, and the ontology's knowledge of objects."""

    description: str

    def start(self) -> None:
        """Begin loading (may return before the Advisor is ready)."""

    def wait(self, timeout: float | None = None) -> bool:
        """Block until loading finished, successfully or not; False on time-out."""

    def status(self) -> dict[str, Any]:
        """``{"ready": bool, "state": ..., ...}``: how the Advisor is, for ``/ready``."""

    def state_advice(self, unit: str) -> StateAdvice:
        """The QDC vocabulary and boundaries for frames in ``unit``."""

    def state_units(self) -> dict[str, StateAdvice]:
        """The State advice of every unit it has boundaries for."""

    def action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        """The marginals of a state's base action and of each object's affordance."""

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray:
        """One-shot reward weights from an intent's first trajectory (MLIRL's start)."""

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]:
        """AHP's pairwise judgements of the intents under each criterion."""

    def object_types(self) -> list[str]:
        """The object types the ontology describes."""

    def object_knowledge(self, object_type: str) -> dict[str, Any]:
        """What the ontology knows of a type (raises ``UnknownObjectType``)."""

    def object_use(self, object_type: str) -> str:
        """What the reward features call an object of that type: the affordances it offers."""

    def with_networks(self, networks: Mapping[str, str]) -> Advisor:
        """This Advisor with other learned MLNs (a model's: ``.learned.mln`` texts by
        network, action and affordance) instead of its own."""

    def close(self) -> None:
        """Release what it holds (a connection pool)."""

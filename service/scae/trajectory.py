"""SCAE's output: a symbolic trajectory of states, actions and activated affordances."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Literal

from service.scae.summary import SegmentSummary

Source = Literal["label", "inference"]
Level = Literal["symbolic", "qualitative", "metric"]
LEVELS: tuple[str, ...] = ("symbolic", "qualitative", "metric")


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
    # each object's O-PrO class (the Advisor's background knowledge), when SCAE had an Advisor
    classes: dict[str, str] = field(default_factory=dict)

    @property
    def actions(self) -> list[str]:
        return [s.action for s in self.steps]

    def to_dict(self) -> dict:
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

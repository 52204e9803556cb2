"""Intent models: one fitted recognizer per abstraction level, trained from demonstrations.

A demonstration is recognised at the most abstract level it carries that the model has a
recognizer for, so trajectories built from labels are compared with labels and those built
by SCAE and the MLN with the same (a metric demonstration, whose relations SCAE computes,
uses the qualitative recognizer when the model has no metric one).
:meth:`IntentModel.recognize` is the one recognition path: ``/recognize``, the streams,
``affirl recognize`` and the page's answers all go through it (a stream, whose trajectory
grows chunk by chunk, through its second half, :meth:`IntentModel.rank`).
"""

from __future__ import annotations

import datetime as dt
import functools
import hashlib
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from service.demonstration import LEVEL_PARTS, Demonstration
from service.domain import LEVELS, Advisor, SymbolicTrajectory
from service.errors import ModelLevelUnavailable
from service.recognizer import DECIDE_AT, IntentRecognizer, Recognition
from service.scae.engine import SCAE
from service.worlds import DEFAULT_WORLD, World, load_world

FALLBACK = {
    "metric": ("metric", "qualitative"),
    "qualitative": ("qualitative",),
    "symbolic": ("symbolic",),
}
FORMAT = "intent-model/v1"
# wraps the demonstrations a level reads, with a description of the pass (a progress bar)
Track = Callable[[Sequence[Demonstration], str], Iterable[Demonstration]]


def eligible(demo: Demonstration, level: str) -> bool:
    """A labelled demonstration that carries what ``level`` needs."""
    return bool(demo.intent) and bool(getattr(demo, LEVEL_PARTS[level]))


@dataclass(frozen=True)
class ModelRecognition:
    """A recognition by a model: the level the demonstration was read at, the recognizer's
    level, the recognition, and how long SCAE took to abstract the demonstration."""

    level: str
    model_level: str
    recognition: Recognition
    abstraction_seconds: float


@dataclass
class IntentModel:
    id: str
    recognizers: dict[str, IntentRecognizer]
    training: dict = field(default_factory=dict)
    description: str = ""
    created: str = field(default_factory=lambda: dt.datetime.now(dt.UTC).isoformat())
    # the model's own learned MLNs (.learned.mln texts by network: action, affordance), when
    # it was trained with them; None: the service's
    networks: dict[str, str] | None = None
    # the Advisor the model reads demonstrations below the symbolic level with (one with the
    # model's own MLNs when it has some); None: the symbolic level only
    advisor: Advisor | None = field(default=None, repr=False, compare=False)

    @functools.cached_property
    def scae(self) -> SCAE:
        """SCAE over the Advisor with the model's own MLNs, when it has some (made at the
        first recognition that needs it: the Advisor may still be loading when the model
        is)."""
        if self.networks and self.advisor is not None:
            return SCAE(self.advisor.with_networks(self.networks))
        return SCAE(self.advisor)

    @property
    def world(self) -> World:
        """The world the model was learned in (its recognizers'), whose names a
        demonstration it reads must use."""
        return load_world(next(iter(self.recognizers.values())).world)

    @property
    def intents(self) -> list[str]:
        return sorted({i for r in self.recognizers.values() for i in r.weights_})

    def level_for(self, demo: Demonstration, level: str | None = None) -> tuple[str, str]:
        """(demonstration level, recognizer level) used for ``demo`` at ``level``; by
        default the most abstract level the demonstration carries that the model can
        recognise (a model trained on relations only still serves a demonstration with
        labels too)."""
        if level is None:
            for carried in (lv for lv in LEVELS if lv in demo.levels):
                if any(c in self.recognizers for c in FALLBACK[carried]):
                    return self.level_for(demo, carried)
        level = level or SCAE.best_level(demo)
        for candidate in FALLBACK[level]:
            if candidate in self.recognizers:
                return level, candidate
        raise ModelLevelUnavailable(self.id, level, self.recognizers)

    def recognize(
        self,
        demo: Demonstration,
        *,
        level: str | None = None,
        method: str | None = None,
        decide_at: float = DECIDE_AT,
        explain: bool = False,
    ) -> ModelRecognition:
        """The model's intents ranked for ``demo`` read at ``level`` (default:
        :meth:`level_for`), by ``method`` (default: each recognizer's own); its intent label
        is never read, and below the symbolic level no label is. ``explain``: also the
        demonstration's own reward weights (:meth:`IntentRecognizer.rank`). A demonstration
        that names what the model's world lacks raises
        :class:`~service.errors.OutsideWorld`."""
        demo = self.world.admit(demo)
        demo_level, model_level = self.level_for(demo, level)
        began = time.perf_counter()
        trajectory = self.scae.trajectory(demo.observed_at(demo_level), demo_level)
        abstracted = time.perf_counter() - began
        recognition = self.rank(
            trajectory, model_level, method=method, decide_at=decide_at, explain=explain
        )
        return ModelRecognition(demo_level, model_level, recognition, abstracted)

    def rank(
        self,
        trajectory: SymbolicTrajectory,
        model_level: str,
        *,
        method: str | None = None,
        decide_at: float = DECIDE_AT,
        explain: bool = False,
    ) -> Recognition:
        """The intents ranked for a trajectory SCAE made, by the recognizer of
        ``model_level``."""
        return self.recognizers[model_level].rank(trajectory, method, decide_at, explain=explain)

    def to_dict(self) -> dict:
        return {
            "format": FORMAT,
            "id": self.id,
            "created": self.created,
            "description": self.description,
            "training": self.training,
            "levels": {lv: r.to_dict() for lv, r in self.recognizers.items()},
            **({"networks": self.networks} if self.networks else {}),
        }

    @staticmethod
    def world_in(data: dict) -> str:
        """The name of the world a stored model (:meth:`to_dict`) was learned in (models
        stored before worlds were data are CAD-120's)."""
        levels = list(data.get("levels", {}).values())
        return str(levels[0]["params"].get("world", DEFAULT_WORLD)) if levels else DEFAULT_WORLD

    @classmethod
    def from_dict(cls, data: dict, advisor: Advisor | None = None) -> IntentModel:
        """The stored model ``data``, reading with ``advisor`` (see :attr:`advisor`)."""
        if data.get("format") != FORMAT:
            raise ValueError(f"not an {FORMAT} document (format: {data.get('format')!r})")
        unknown = set(data["levels"]) - set(LEVELS)
        if unknown:
            raise ValueError(f"unknown levels {sorted(unknown)} in model {data.get('id')!r}")
        return cls(
            id=data["id"],
            recognizers={
                lv: IntentRecognizer.from_dict(r, advisor) for lv, r in data["levels"].items()
            },
            training=data.get("training", {}),
            description=data.get("description", ""),
            created=data.get("created", ""),
            networks=data.get("networks"),
            advisor=advisor,
        )


def train_model(
    demos: Sequence[Demonstration],
    advisor: Advisor | None,
    *,
    model_id: str,
    levels: Sequence[str] = LEVELS,
    description: str = "",
    recognizer: IntentRecognizer | None = None,
    progress: Callable[[str], None] | None = None,
    track: Track | None = None,
    world: World | None = None,
) -> IntentModel:
    """Fit a recognizer at every requested level the demonstrations support.

    Without an Advisor only the symbolic level can be trained. Below the symbolic level the
    training trajectories come from SCAE and the Advisor's MLN, as at recognition time.
    ``track`` wraps each level's demonstrations as SCAE reads them (e.g. in a progress bar).
    ``recognizer``: the parameters of every level's recognizer (an unfitted one), which asks
    ``advisor`` for its Reward advice. ``world``: the world the demonstrations are of (default:
    the recognizer's, else CAD-120); one that names what it lacks raises
    :class:`~service.errors.OutsideWorld`.
    """
    scae = SCAE(advisor)
    params = (recognizer or IntentRecognizer()).get_params()
    world = world or load_world(params["world"])
    params["world"] = world.name
    demos = [world.admit(d) for d in demos]
    recognizers: dict[str, IntentRecognizer] = {}
    by_level: dict[str, dict[str, Any]] = {}
    summary = {
        "world": {"name": world.name, "digest": world.digest},
        "demonstrations": len(demos),
        "data_sha256": data_fingerprint(demos),
        "levels": by_level,
    }
    for level in levels:
        usable = [d for d in demos if eligible(d, level)]
        if not usable or (level != "symbolic" and advisor is None):
            continue
        if progress:
            progress(f"training the {level} level on {len(usable)} demonstrations")
        read = track(usable, f"{level} level") if track else usable
        trajectories = [
            scae.trajectory(d if level == "symbolic" else d.without_labels(), level) for d in read
        ]
        # demonstrations without the level's part still show what their intent does, from
        # their labels (as `affirl evaluate` learns from them)
        from_labels = (
            []
            if level == "symbolic"
            else [d for d in demos if not eligible(d, level) and eligible(d, "symbolic")]
        )
        trajectories += [scae.trajectory(d, "symbolic") for d in from_labels]
        trained = [d.labelled_intent for d in (*usable, *from_labels)]
        # the confidence is calibrated holding out one subject at a time
        subjects = [d.subject or "unknown" for d in (*usable, *from_labels)]
        recognizers[level] = IntentRecognizer(**params, advisor=advisor).fit(
            trajectories, trained, subjects
        )
        left_out = _left_out(demos, set(trained), level)
        if progress and left_out:
            progress(
                f"left out of the {level} level: "
                + "; ".join(f"{intent} ({why})" for intent, why in left_out.items())
            )
        by_level[level] = {
            "demonstrations": len(usable),
            "from_labels": len(from_labels),
            "intents": sorted(set(trained)),
            "demonstrations_per_intent": dict(sorted(Counter(trained).items())),
            "left_out": left_out,
            "subjects": sorted({d.subject or "unknown" for d in usable}),
        }
    if not recognizers:
        raise ValueError(
            "nothing to train: the demonstrations need intent labels and segments (symbolic), "
            "relations (qualitative) or frames (metric)"
        )
    return IntentModel(model_id, recognizers, summary, description, advisor=advisor)


def data_fingerprint(demos: Sequence[Demonstration]) -> str:
    """The SHA-256 of a training set, over each demonstration's JSON in sorted order, so the
    same demonstrations give the same fingerprint in whatever order they were read or sent."""
    digest = hashlib.sha256(b"training-data/v1")
    for document in sorted(d.model_dump_json(by_alias=True, exclude_none=True) for d in demos):
        digest.update(hashlib.sha256(document.encode()).digest())
    return digest.hexdigest()


def _left_out(demos: Sequence[Demonstration], trained: set[str], level: str) -> dict[str, str]:
    """The intents of ``demos`` a level was not trained on, each with why."""
    labelled = Counter(d.intent for d in demos if d.intent)
    return {
        intent: f"none of its {n} demonstrations has the {LEVEL_PARTS[level]} the {level} "
        "level learns from"
        for intent, n in sorted(labelled.items())
        if intent not in trained
    }

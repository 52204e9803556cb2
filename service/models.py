"""Intent models: one fitted recognizer per abstraction level, trained from demonstrations.

A demonstration is recognised at the most abstract level it carries, by the recognizer
trained at that level, so trajectories built from labels are compared with labels and those
built by SCAE and the MLN with the same (a metric demonstration, whose relations SCAE
computes, uses the qualitative recognizer when the model has no metric one).
"""

from __future__ import annotations

import datetime as dt
import functools
import hashlib
import json
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from service.demonstration import LEVEL_PARTS, Demonstration
from service.domain import LEVELS
from service.errors import ModelLevelUnavailable
from service.recognizer import IntentRecognizer, Recognition
from service.scae.engine import SCAE, Advice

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


def networks_digest(networks: Mapping[str, str]) -> str:
    """A short digest of learned MLN texts (by network name)."""
    return hashlib.sha256(json.dumps(dict(networks), sort_keys=True).encode()).hexdigest()[:20]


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

    @functools.cached_property
    def networks_digest(self) -> str | None:
        """What tells the model's own MLNs from others' (None without any): computed once,
        as recognition asks for it on every request."""
        return networks_digest(self.networks) if self.networks else None

    @property
    def intents(self) -> list[str]:
        return sorted({i for r in self.recognizers.values() for i in r.weights_})

    def level_for(self, demo: Demonstration, level: str | None = None) -> tuple[str, str]:
        """(demonstration level, recognizer level) used for ``demo``."""
        level = level or SCAE.best_level(demo)
        for candidate in FALLBACK[level]:
            if candidate in self.recognizers:
                return level, candidate
        raise ModelLevelUnavailable(self.id, level, self.recognizers)

    def recognize(
        self,
        demo: Demonstration,
        scae: SCAE,
        *,
        method: str | None = None,
        level: str | None = None,
    ) -> Recognition:
        demo_level, model_level = self.level_for(demo, level)
        trajectory = scae.trajectory(demo, demo_level)
        return self.recognizers[model_level].rank(trajectory, method)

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

    @classmethod
    def from_dict(cls, data: dict) -> IntentModel:
        if data.get("format") != FORMAT:
            raise ValueError(f"not an {FORMAT} document (format: {data.get('format')!r})")
        unknown = set(data["levels"]) - set(LEVELS)
        if unknown:
            raise ValueError(f"unknown levels {sorted(unknown)} in model {data.get('id')!r}")
        return cls(
            id=data["id"],
            recognizers={lv: IntentRecognizer.from_dict(r) for lv, r in data["levels"].items()},
            training=data.get("training", {}),
            description=data.get("description", ""),
            created=data.get("created", ""),
            networks=data.get("networks"),
        )


def train_model(
    demos: Sequence[Demonstration],
    advisor: Advice | None,
    *,
    model_id: str,
    levels: Sequence[str] = LEVELS,
    description: str = "",
    recognizer: Callable[[], IntentRecognizer] = IntentRecognizer,
    progress: Callable[[str], None] | None = None,
    track: Track | None = None,
) -> IntentModel:
    """Fit a recognizer at every requested level the demonstrations support.

    Without an Advisor only the symbolic level can be trained. Below the symbolic level the
    training trajectories come from SCAE and the Advisor's MLN, as at recognition time.
    ``track`` wraps each level's demonstrations as SCAE reads them (e.g. in a progress bar).
    """
    scae = SCAE(advisor)
    recognizers: dict[str, IntentRecognizer] = {}
    by_level: dict[str, dict[str, Any]] = {}
    summary = {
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
        recognizers[level] = recognizer().fit(trajectories, trained, subjects)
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
    return IntentModel(model_id, recognizers, summary, description)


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

"""Training a model: the one function that ``POST /models``, ``affirl train`` and the
default model are trained through, with or without the model's own MLNs and a
cross-validation of each level."""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from service.demonstration import Demonstration
from service.domain import LEVELS, Advisor
from service.episodes import FeatureSpace
from service.models import IntentModel, Track, eligible, train_model
from service.recognizer import IntentRecognizer
from service.runtime import work_folder
from service.worlds import World, load_world


@dataclass(frozen=True)
class TrainingOptions:
    """What to train: the model's id and description, the levels (those the
    demonstrations support), the ranking method, whether the reward counts contact events,
    whether the model learns its own MLNs from the demonstrations' labelled segments first
    (``learn_mln``), and whether each level is cross-validated (``evaluate``)."""

    model_id: str
    levels: Sequence[str] = field(default_factory=lambda: list(LEVELS))
    description: str = ""
    method: str = "likelihood"
    contact_events: bool = True
    learn_mln: bool = False
    evaluate: bool = False
    world: World = field(default_factory=load_world)  # the world the demonstrations are of


def trainable_levels(demos: Sequence[Demonstration], options: TrainingOptions) -> list[str]:
    """The levels of ``options`` the demonstrations can train; ValueError saying what is
    missing when there is none, or when the MLNs are to be learned from nothing."""
    levels = list(options.levels)
    usable = [lv for lv in levels if any(eligible(d, lv) for d in demos)]
    if not usable:
        raise ValueError(
            f"nothing to train at {', '.join(levels)}: the demonstrations need intent "
            "labels and segments (symbolic), relations (qualitative) or frames (metric)"
        )
    if options.learn_mln and set(usable) - {"symbolic"} and not learnable(demos):
        raise ValueError(
            "learn_mln: learning the MLNs needs demonstrations with labelled segments and "
            "per-frame relations, and these have none; train without it to use the "
            "service's MLNs"
        )
    return usable


def train(
    demos: Sequence[Demonstration],
    advisor: Advisor | None,
    options: TrainingOptions,
    progress: Callable[[str], None],
    track: Track | None = None,
) -> IntentModel:
    """The model ``options`` ask for, trained from ``demos`` at the levels they support
    (:func:`trainable_levels`), not stored. ``track`` wraps each level's demonstrations as
    they are read (a progress bar). With ``learn_mln`` the MLNs are learned from the
    demonstrations' labelled segments first, infer the training trajectories below the
    symbolic level and are kept in the model, which is then recognised with them."""
    world = options.world
    demos = [world.admit(d) for d in demos]  # the world's names, its aliases read
    levels = trainable_levels(demos, options)
    features = (
        FeatureSpace(world=world)
        if options.contact_events
        else FeatureSpace(world=world, events=())
    )
    recognizer = IntentRecognizer(method=options.method, features=features, world=world.name)

    def fit(reader: Advisor | None) -> IntentModel:
        return train_model(
            demos,
            reader,
            model_id=options.model_id,
            levels=levels,
            description=options.description,
            recognizer=recognizer,
            progress=progress,
            track=track,
            world=world,
        )

    if options.learn_mln and advisor is not None and set(levels) - {"symbolic"}:
        with work_folder() as work:  # swept at the next start if this process is killed
            networks = _learn_networks(demos, advisor, work / "learned", progress)
        model = fit(advisor.with_networks(networks))
        # the model reads with its networks through the Advisor it is served with
        model.networks, model.advisor = networks, advisor
        model.training["mln"] = {
            "learned_from": len(learnable(demos)),
            "sha256": {
                name: hashlib.sha256(text.encode()).hexdigest() for name, text in networks.items()
            },
        }
    else:
        model = fit(advisor)
    if options.evaluate:
        model.training["evaluation"] = {
            level: cross_validation(demos, level, recognizer, progress, track is not None)
            for level in model.recognizers
        }
    return model


def learnable(demos: Sequence[Demonstration]) -> list[Demonstration]:
    """The demonstrations the MLNs learn from: labelled segments with per-frame relations."""
    return [d for d in demos if d.segments and d.relations]


def _learn_networks(
    demos: Sequence[Demonstration],
    advisor: Advisor,
    folder: Path,
    progress: Callable[[str], None],
) -> dict[str, str]:
    """Both MLNs learned from ``demos``' labelled segments with relations into ``folder``;
    their texts (``action.learned.mln`` and ``affordance.learned.mln``) by network."""
    from service.advisor.mln.from_demonstrations import learn_apart  # serving needs none

    chosen = learnable(demos)
    types = sorted({o.type for d in chosen for o in d.objects})
    properties = {t: advisor.object_knowledge(t)["mln_properties"] for t in types}
    progress(f"learning the MLNs from the labelled segments of {len(chosen)} demonstrations")
    learn_apart(chosen, properties, folder)
    return {
        name: (folder / f"{name}.learned.mln").read_text(encoding="utf-8")
        for name in ("action", "affordance")
    }


def cross_validation(
    demos: Sequence[Demonstration],
    level: str,
    recognizer: IntentRecognizer,
    progress: Callable[[str], None],
    bars: bool,
) -> dict[str, Any]:
    """A level's accuracy under ``affirl evaluate``'s protocol: leave one subject out, or
    leave one demonstration out when the data has a single subject (and then says so)."""
    # imported here: the harness loads the ontology, which serving a model never needs
    from service.evaluation import evaluate
    from service.evaluation.options import EvaluationOptions

    params = recognizer.get_params()
    try:
        result = evaluate(
            demos,
            EvaluationOptions(
                protocol="loso",
                level=level,
                method=recognizer.method,
                recognizer=lambda: IntentRecognizer(**params),
                progress=bars,
            ),
        )
    except ValueError as exc:  # e.g. a single demonstration at this level
        progress(f"not cross-validated at the {level} level: {exc}")
        return {"requested": "loso", "protocol": None, "error": str(exc)}
    progress(
        f"cross-validated at the {level} level ({result.protocol}): "
        f"{result.accuracy:.1%} of {result.n} demonstrations"
    )
    return {
        "requested": "loso",
        "protocol": result.protocol,
        "method": recognizer.method,
        "n": result.n,
        "skipped": result.skipped,
        "accuracy": result.accuracy,
        "baseline": {"name": result.baseline, "accuracy": result.baseline_accuracy},
        "folds": [{k: f[k] for k in ("test", "train", "n", "correct")} for f in result.folds],
        "notes": result.notes,
    }

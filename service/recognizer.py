"""The Human Intent Recognizer: per-intent MLIRL reward weights, then a ranking.

An estimator in scikit-learn's style: parameters in ``__init__``, ``fit`` on symbolic
trajectories (SCAE's output) labelled with intents, ``predict``/``rank`` on new ones. It
gets the Reward advice (MLIRL's starting point) from the advisor it is given and computes
the Intent advice (AHP's pairwise judgements) with ``irl``, where everything numerical
happens.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from irl import advice
from irl.advice import IntentAdvice
from irl.camdp import CAMDP
from irl.hir.ranking import Ranking, rank_by_ahp, rank_by_likelihood
from irl.hir.scene import SceneModel
from irl.mlirl import MLIRL, Backup
from service.domain import METHODS, SymbolicTrajectory
from service.episodes import Episodes, FeatureSpace, KeyObjects, build_episodes, fit_layout


class RewardAdvisor(Protocol):
    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]]
    ) -> np.ndarray: ...


@dataclass(frozen=True)
class Recognition:
    ranking: Ranking
    trajectory: SymbolicTrajectory
    reward_weights: dict[str, float]  # the demonstration's own MLIRL weights
    seconds: float
    key_object: str | None  # the object the "key:" features are about
    undecided: str | None = None  # why the ranking does not decide, if it does not

    @property
    def intent(self) -> str:
        return self.ranking.ranked[0][0]


class IntentRecognizer:
    """Learn one affordance-weighted reward per intent; rank intents for new trajectories.

    Parameters:
        method: ``likelihood`` (posterior under each intent's Boltzmann policy) or ``ahp``.
        beta: Boltzmann temperature of the demonstrator model (eq. 6).
        gamma: discount of the CA-MDP.
        l2: ridge penalty pulling the weights towards the Reward advice (keeps features that
            few demonstrations touch near their advised value).
        features: the reward feature space (affordances and observed events, by the O-PrO
            class of the object, by its role, key object or other, and by order, by
            default); fitted on trajectories without relations (labels only) it has no
            events, on trajectories whose objects' classes are unknown roles only
            (``space_``). Which object is a demonstration's key object is learned from the
            training demonstrations' order, by object type (``key_objects_``), so
            recognition does not depend on the order a demonstration lists its objects in.
        scene: whether the ranking weighs in how likely each intent makes the
            demonstration's scene, the O-PrO classes of the objects it handles
            (:mod:`irl.hir.scene`, ``scene_``; only where the trajectories say their objects'
            classes).
        reward_advisor: what gives the Reward advice (anything with a ``reward_advice`` of
            the signature of :func:`irl.advice.reward_advice`, e.g. a remote Advisor's
            client); default: :func:`irl.advice.reward_advice` itself, which is what the
            in-process Advisor hands on.
    """

    def __init__(
        self,
        *,
        method: str = "likelihood",
        beta: float = 2.0,
        gamma: float = 0.9,
        l2: float = 0.1,
        features: FeatureSpace | None = None,
        tol: float = 1e-6,
        max_iter: int = 200,
        random_state: int = 0,
        reward_advisor: RewardAdvisor | None = None,
        backup: Backup = "boltzmann",
        scene: bool = True,
    ) -> None:
        self.method = method
        self.beta = beta
        self.gamma = gamma
        self.l2 = l2
        self.features = features
        self.tol = tol
        self.max_iter = max_iter
        self.random_state = random_state
        self.reward_advisor = reward_advisor
        self.backup = backup
        self.scene = scene

    def _learner(self) -> MLIRL:
        return MLIRL(
            beta=self.beta,
            gamma=self.gamma,
            l2=self.l2,
            tol=self.tol,
            max_iter=self.max_iter,
            random_state=self.random_state,
            backup=self.backup,
        )

    def _fit_weights(self, episodes: Episodes) -> np.ndarray:
        demos = [d for d in episodes.demos if d]
        advise = self.reward_advisor.reward_advice if self.reward_advisor else advice.reward_advice
        w0 = advise(episodes.mdp, demos[0])
        return self._learner().fit(episodes.mdp, demos, w0=w0).weights_

    def fit(
        self, trajectories: Sequence[SymbolicTrajectory], intents: Sequence[str]
    ) -> IntentRecognizer:
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}; use one of {METHODS}")
        if len(trajectories) != len(intents):
            raise ValueError("need one intent label per trajectory")
        by_intent: dict[str, list[SymbolicTrajectory]] = defaultdict(list)
        # In a canonical order, so the model does not depend on the order the demonstrations
        # come in: the Reward advice starts from an intent's first one, and the feature space
        # lists the features in the order it meets them.
        labelled = sorted(
            zip(trajectories, intents, strict=True), key=lambda pair: pair[0].demonstration_id
        )
        for trajectory, intent in labelled:
            if trajectory.steps:
                by_intent[intent].append(trajectory)
        if not by_intent:
            raise ValueError("no trajectory with steps to learn from")
        self.space_, self.key_objects_ = fit_layout(
            [t for ts in by_intent.values() for t in ts], self.features or FeatureSpace()
        )
        self.weights_: dict[str, np.ndarray] = {}
        self.training_summary_: dict[str, dict] = {}
        for intent in sorted(by_intent):
            episodes = build_episodes(
                by_intent[intent], self.space_, self.gamma, keys=self.key_objects_
            )
            self.weights_[intent] = self._fit_weights(episodes)
            self.training_summary_[intent] = {
                "demonstrations": len(by_intent[intent]),
                "states": episodes.mdp.n_states,
                "steps": sum(len(d) for d in episodes.demos),
            }
        self.feature_names_ = self.space_.names
        self.scene_: SceneModel | None = None
        if self.scene and self.space_.classes:
            fitted = [(t, intent) for intent, ts in by_intent.items() for t in ts]
            self.scene_ = SceneModel.fit(
                self.space_.classes,
                [_scene(t) for t, _ in fitted],
                [intent for _, intent in fitted],
            )
        self.intent_advice_: IntentAdvice = advice.intent_advice(self.weights_, self.feature_names_)
        return self

    def rank(self, trajectory: SymbolicTrajectory, method: str | None = None) -> Recognition:
        method = method or self.method
        if method not in METHODS:
            raise ValueError(f"unknown method {method!r}; use one of {METHODS}")
        if not trajectory.steps:
            raise ValueError(f"trajectory of {trajectory.demonstration_id!r} has no steps")
        began = time.perf_counter()
        # The reward is over features, so the MDP this demonstration needs is built on the fly.
        episodes = build_episodes([trajectory], self.space_, self.gamma, keys=self.key_objects_)
        own = self._fit_weights(episodes)
        scene = self.scene_.log_likelihood(_scene(trajectory)) if self.scene_ else None
        if method == "likelihood":
            ranking = rank_by_likelihood(
                episodes.mdp, episodes.demos[0], self.weights_, self.beta, self.backup, scene
            )
        else:
            judgements = self.intent_advice_
            ranking = rank_by_ahp(
                self.weights_,
                own,
                self.feature_names_,
                judgements.priorities,
                judgements.consistency_ratios,
                scene,
            )
        weights = dict(zip(self.feature_names_, own.round(6).tolist(), strict=True))
        return Recognition(
            ranking,
            trajectory,
            weights,
            time.perf_counter() - began,
            self.key_objects_.of(trajectory),
            _undecided(ranking, trajectory, episodes),
        )

    def predict(self, trajectories: Sequence[SymbolicTrajectory]) -> list[str]:
        return [self.rank(t).intent for t in trajectories]

    # -- persistence ------------------------------------------------------------------------
    def get_params(self) -> dict:
        return {
            "method": self.method,
            "beta": self.beta,
            "gamma": self.gamma,
            "l2": self.l2,
            "tol": self.tol,
            "max_iter": self.max_iter,
            "random_state": self.random_state,
            "backup": self.backup,
            "scene": self.scene,
            "features": self.features,
        }

    def to_dict(self) -> dict:
        """Parameters (the feature space as fitted) and fitted weights as plain JSON-ready
        data."""
        space = self.space_
        features = {
            "affordances": list(space.affordances),
            "ordered": space.ordered,
            "events": list(space.events),
            "classes": list(space.classes),
            "by_role": space.by_role,
        }
        return {
            "params": self.get_params() | {"features": features},
            "weights": {i: w.tolist() for i, w in self.weights_.items()},
            "feature_names": list(self.feature_names_),
            "key_objects": dict(self.key_objects_.strengths),
            "scene": self.scene_.to_dict() if self.scene_ else None,
            "training": self.training_summary_,
        }

    @classmethod
    def from_dict(cls, data: dict) -> IntentRecognizer:
        params = dict(data["params"])
        features = params.pop("features")
        # models stored before contact events (object classes) could be features have none
        classes = tuple(features.get("classes", ()))
        space = FeatureSpace(
            tuple(features["affordances"]),
            features["ordered"],
            tuple(features.get("events", ())),
            bool(classes),
            features.get("by_role", True),
            classes,
        )
        model = cls(features=space, **params)
        model.space_ = space
        model.feature_names_ = tuple(data["feature_names"])
        if model.feature_names_ != space.names:
            raise ValueError("stored feature names do not match the stored feature space")
        model.weights_ = {i: np.asarray(w, dtype=float) for i, w in data["weights"].items()}
        model.training_summary_ = data.get("training", {})
        # models stored before the key object was learned took each demonstration's first
        model.key_objects_ = KeyObjects(dict(data.get("key_objects", {})))
        # models stored before scenes were weighed in have none
        model.scene_ = SceneModel.from_dict(data["scene"]) if data.get("scene") else None
        model.intent_advice_ = advice.intent_advice(model.weights_, model.feature_names_)
        return model


def _scene(trajectory: SymbolicTrajectory) -> set[str]:
    """The O-PrO classes of the objects a trajectory handles."""
    return set(trajectory.classes.values())


# Jeffreys' scale: a likelihood ratio under 10^0.5 is "not worth more than a bare mention".
BARE_MENTION = 10**0.5


def _undecided(ranking: Ranking, trajectory: SymbolicTrajectory, episodes: Episodes) -> str | None:
    """Why the evidence does not decide the intent, or None when it does: intents tie, no hand
    handles any object, no step activates an affordance or an event, or (likelihood) the top
    intent is less than :data:`BARE_MENTION` times as probable as the next."""
    if len(ranking.best) > 1:
        return f"{', '.join(ranking.best)} tie for first place"
    if trajectory.level != "symbolic" and set(trajectory.objects) <= set(trajectory.untouched):
        return "no hand handles any object"
    s, a = np.asarray(episodes.demos[0], dtype=np.int64).reshape(-1, 2).T
    if not episodes.mdp.features[s, a].any():
        return "no step activates an affordance or an event"
    scores = [score for _, score in ranking.ranked]
    if ranking.method == "likelihood" and len(scores) > 1 and scores[0] < BARE_MENTION * scores[1]:
        return (
            f"{ranking.ranked[0][0]} is only {scores[0] / max(scores[1], 1e-300):.2f} times as "
            f"probable as {ranking.ranked[1][0]} (under 10^0.5: not worth more than a mention)"
        )
    return None

"""The Human Intent Recognizer: per-intent MLIRL reward weights, then a ranking.

An estimator in scikit-learn's style: parameters in ``__init__``, ``fit`` on symbolic
trajectories (SCAE's output) labelled with intents, ``predict``/``rank`` on new ones. It
gets the Reward advice (MLIRL's starting point) from the Advisor it is given; everything
numerical happens in ``irl``. (The Intent advice, the Advisor's pairwise judgements of the
intents under each criterion, explains a model's weights at ``/advice/intent``; the AHP
ranking judges the intents under the demonstration's own decisions, :mod:`irl.hir.ranking`.)
"""

from __future__ import annotations

import hashlib
import math
import time
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from irl import advice
from irl.camdp import CAMDP
from irl.discriminative import Problem, fit_jointly
from irl.hir.calibration import calibrated, fit_temperature, log_scores, novelty_threshold
from irl.hir.ranking import Ranking, rank_by_ahp, rank_by_likelihood
from irl.hir.scene import SceneModel
from irl.mlirl import MLIRL
from irl.solver import Backup, log_policies
from service.domain import METHODS, Advisor, SymbolicTrajectory
from service.episodes import (
    Episodes,
    FeatureSpace,
    KeyObjects,
    build_episodes,
    fit_layout,
    observed_part,
    reads_labels,
)
from service.worlds import DEFAULT_WORLD, World, load_world

# How many MLIRL fits a process remembers (IntentRecognizer._fit_weights): an evaluation's
# folds, their calibration folds and open-set models share most of theirs; a fit is the
# weights of the features its intent meets, a few hundred floats.
MAX_REMEMBERED_FITS = 4096
_FITS: dict[str, np.ndarray] = {}
# The confidence from which an answer is decided, unless the caller says otherwise
# (AFFIRL_DECIDE_AT in the service).
DECIDE_AT = 0.9
# Fewer held-out rankings than this do not calibrate a confidence: the model then decides
# nothing, and says why.
MIN_HELD_OUT = 8
# The parts of each held-out training demonstration the confidence of a part (an early
# recognition, a stream before its end) is calibrated on, by states observed: the length of
# a demonstration still going on is not known.
PART_FRACTIONS = (0.25, 0.5, 0.75)


@dataclass(frozen=True)
class Calibration:
    """What a model learned about how sure its rankings are, from rankings of its training
    demonstrations by models that did not learn from them (:meth:`IntentRecognizer.fit`).

    ``temperatures``: per method, the temperature of whole demonstrations and of parts of
    them (:mod:`irl.hir.calibration`); ``novelty``: the fit (best per-step log-likelihood over
    the intents) under which a demonstration is of none of the model's intents, None when it
    could not be chosen; ``held_out``: how many held-out whole demonstrations it learned
    from; ``scheme``: how they were held out, in words."""

    temperatures: dict[str, dict[str, float]]
    novelty: float | None
    held_out: int
    scheme: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "temperatures": self.temperatures,
            "novelty": self.novelty,
            "held_out": self.held_out,
            "scheme": self.scheme,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Calibration:
        return cls(
            {m: dict(t) for m, t in data["temperatures"].items()},
            data.get("novelty"),
            int(data["held_out"]),
            str(data["scheme"]),
        )


@dataclass(frozen=True)
class Recognition:
    ranking: Ranking
    trajectory: SymbolicTrajectory
    # the demonstration's own MLIRL weights, when the ranking was asked to explain itself
    reward_weights: dict[str, float] | None
    seconds: float
    key_object: str | None  # the object the "key:" features are about
    undecided: str | None = None  # why the ranking does not decide, if it does not
    # the calibrated probability that the top intent is right (None: the model has no
    # calibration)
    confidence: float | None = None
    # the best per-step log-likelihood of the demonstration's actions over the intents
    fit: float | None = None
    none_of_these: bool = False  # the demonstration fits none of the model's intents

    @property
    def intent(self) -> str:
        return self.ranking.ranked[0][0]

    @property
    def decided(self) -> bool:
        return self.undecided is None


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
            classes); None: below the symbolic level, and from labels in a world whose
            labels name every object a step acts on, for the reason the symbolic features
            count objects by role only elsewhere (:func:`service.episodes.space_for`).
        discriminative: when given, the ridge of a joint refinement of the intents'
            weights after MLIRL, so that each training demonstration's own intent ranks it
            first (:mod:`irl.discriminative`); None: each intent's MLIRL weights as they are.
        calibrate: learn how sure the rankings are (``calibration_``) from rankings of the
            training demonstrations by models that did not learn from them: leave one
            group (subject) out when ``fit`` is given two groups or more, else
            :data:`CALIBRATION_FOLDS` folds of demonstrations; and the fit under which a
            demonstration is of none of the intents.
        advisor: the Advisor that gives the Reward advice MLIRL starts from; None (a
            recognizer of labelled demonstrations trained without one): the Reward advice
            the Advisor would give, :func:`irl.advice.reward_advice`, computed here.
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
        advisor: Advisor | None = None,
        backup: Backup = "boltzmann",
        scene: bool | None = None,
        discriminative: float | None = None,
        calibrate: bool = True,
        world: str = DEFAULT_WORLD,
    ) -> None:
        self.method = method
        self.beta = beta
        self.gamma = gamma
        self.l2 = l2
        self.features = features
        self.tol = tol
        self.max_iter = max_iter
        self.random_state = random_state
        self.advisor = advisor
        self.backup = backup
        self.scene = scene
        self.discriminative = discriminative
        self.calibrate = calibrate
        self.world = world  # the name of the world whose names the features are of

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
        """MLIRL's weights for the episodes, from the Reward advice, solved over the features
        the episodes' CA-MDP has: a feature no state-action pair activates has no gradient
        but the ridge's, which holds it at its advised value, so this is the optimum over
        every feature at a fraction of the cost.

        Those weights are a function of the CA-MDP's transitions and met features, the
        demonstrations, their advice and the learner's parameters alone, and the same intent
        is learned from the same demonstrations many times over (each calibration fold's
        model and, in an evaluation, each model with another intent left out, for either
        ranking method; a feature space with more object classes only adds features the
        intent does not meet): a fit is remembered by a digest of those (:data:`_FITS`)."""
        demos = [d for d in episodes.demos if d]
        advise = self.advisor.reward_advice if self.advisor else advice.reward_advice
        w0 = advise(episodes.mdp, demos[0])
        weights = w0.copy()
        met = np.flatnonzero(episodes.mdp.features.any(axis=(0, 1)))
        if not met.size:
            return weights
        mdp = episodes.mdp.restricted(met)
        key = self._fit_digest(mdp, demos, w0[met])
        if key not in _FITS:
            if len(_FITS) >= MAX_REMEMBERED_FITS:
                _FITS.pop(next(iter(_FITS)), None)  # the oldest (None: another thread's)
            _FITS[key] = self._learner().fit(mdp, demos, w0=w0[met]).weights_
        weights[met] = _FITS[key]
        return weights

    def _fit_digest(self, mdp: CAMDP, demos: list[list[tuple[int, int]]], w0: np.ndarray) -> str:
        """What determines MLIRL's weights on ``mdp`` from ``w0``, as a digest."""
        h = hashlib.sha256()
        learner = (self.beta, self.gamma, self.l2, self.tol, self.max_iter, self.random_state)
        h.update(repr((learner, self.backup, mdp.gamma, mdp.features.shape)).encode())
        for array in (mdp.features, mdp.next_state, w0):
            h.update(np.ascontiguousarray(array).tobytes())
        for demo in demos:
            h.update(np.asarray(demo, dtype=np.int64).tobytes() + b"|")
        return h.hexdigest()

    def fit(
        self,
        trajectories: Sequence[SymbolicTrajectory],
        intents: Sequence[str],
        groups: Sequence[str] | None = None,
    ) -> IntentRecognizer:
        """Learn each intent's reward from its trajectories; with ``calibrate``, also how
        sure the rankings are, holding out each of ``groups`` (the trajectories' subjects)
        in turn, or folds of trajectories when there are fewer than two groups."""
        if groups is not None and len(groups) != len(trajectories):
            raise ValueError("need one group per trajectory")
        self._fit_rewards(trajectories, intents)
        self.calibration_: Calibration | None = None
        if self.calibrate:
            self.calibration_ = self._calibrated(
                list(trajectories), list(intents), list(groups) if groups else None
            )
        return self

    def _fit_rewards(
        self, trajectories: Sequence[SymbolicTrajectory], intents: Sequence[str]
    ) -> None:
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
        fitted_on = [t for ts in by_intent.values() for t in ts]
        self.space_, self.key_objects_ = fit_layout(
            fitted_on, self.features or FeatureSpace(world=load_world(self.world))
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
        # Labels that name every object a step acts on (World.names_every_object) say which
        # objects a demonstration handles as surely as SCAE's tracks do, so its scene is
        # evidence there too
        weigh_scene = (
            self.scene
            if self.scene is not None
            else not reads_labels(fitted_on) or self.space_.world.names_every_object
        )
        if weigh_scene and self.space_.classes:
            fitted = [(t, intent) for intent, ts in by_intent.items() for t in ts]
            self.scene_ = SceneModel.fit(
                self.space_.classes,
                [_scene(t) for t, _ in fitted],
                [intent for _, intent in fitted],
            )
        if self.discriminative:
            self.weights_ = self._refined([p for p in labelled if p[0].steps])

    def _refined(self, labelled: Sequence[tuple[SymbolicTrajectory, str]]) -> dict[str, np.ndarray]:
        """The MLIRL weights refined jointly, so that each training demonstration's own
        intent ranks it first (:mod:`irl.discriminative`)."""
        intents = sorted(self.weights_)
        problems = []
        for trajectory, intent in labelled:
            episodes = build_episodes([trajectory], self.space_, self.gamma, keys=self.key_objects_)
            scene = self.scene_.log_likelihood(_scene(trajectory)) if self.scene_ else None
            problems.append(
                Problem(
                    episodes.mdp,
                    episodes.demos[0],
                    intents.index(intent),
                    np.array([scene[i] for i in intents]) if scene else None,
                )
            )
        refined = fit_jointly(
            problems,
            np.array([self.weights_[i] for i in intents]),
            self.beta,
            ridge=float(self.discriminative or 0),
            backup=self.backup,
        )
        return dict(zip(intents, refined, strict=True))

    def rank(
        self,
        trajectory: SymbolicTrajectory,
        method: str | None = None,
        decide_at: float = DECIDE_AT,
        *,
        explain: bool = False,
    ) -> Recognition:
        """The intents ranked for ``trajectory``, with the calibrated confidence of the top
        one; decided when nothing stands in the way and the confidence is at least
        ``decide_at``. ``explain``: also the demonstration's own MLIRL reward weights (a
        reward fitted to it alone, beside the intents'), which cost more than the ranking."""
        method = method or self.method
        if method not in METHODS:
            raise ValueError(f"unknown method {method!r}; use one of {METHODS}")
        if not trajectory.steps:
            raise ValueError(f"trajectory of {trajectory.demonstration_id!r} has no steps")
        began = time.perf_counter()
        episodes, rankings = self._rankings(trajectory, (method,))
        ranking = rankings[method]
        fit = max(_fits(ranking).values())
        confidence = self._confidence(ranking, trajectory.complete)
        novelty = self.calibration_.novelty if self.calibration_ else None
        none_of_these = novelty is not None and fit < novelty
        weights = None
        if explain:
            own = self._fit_weights(episodes)
            weights = dict(zip(self.feature_names_, own.round(6).tolist(), strict=True))
        return Recognition(
            ranking,
            trajectory,
            weights,
            time.perf_counter() - began,
            self.key_objects_.of(trajectory, self.space_.world.idle_affordance),
            _undecided(
                ranking, trajectory, episodes, confidence, decide_at, none_of_these, fit, novelty
            ),
            confidence,
            fit,
            none_of_these,
        )

    def _rankings(
        self, trajectory: SymbolicTrajectory, methods: Sequence[str]
    ) -> tuple[Episodes, dict[str, Ranking]]:
        """The CA-MDP of ``trajectory`` and its ranking by each of ``methods``, from the same
        log-policies of the intents."""
        # The reward is over features, so the MDP this demonstration needs is built on the fly.
        episodes = build_episodes([trajectory], self.space_, self.gamma, keys=self.key_objects_)
        scene = self.scene_.log_likelihood(_scene(trajectory)) if self.scene_ else None
        mdp, demo = episodes.mdp, episodes.demos[0]
        log_pis = log_policies(mdp, list(self.weights_.values()), self.beta, backup=self.backup)
        rank_by = {"likelihood": rank_by_likelihood, "ahp": rank_by_ahp}
        return episodes, {
            m: rank_by[m](mdp, demo, self.weights_, self.beta, self.backup, scene, log_pis=log_pis)
            for m in methods
        }

    def _confidence(self, ranking: Ranking, complete: bool) -> float | None:
        """The calibrated probability that the ranking's top intent is right."""
        if self.calibration_ is None:
            return None
        temperature = self.calibration_.temperatures[ranking.method][
            "whole" if complete else "partial"
        ]
        return float(calibrated(_log_scores(ranking), temperature)[0])

    def predict(self, trajectories: Sequence[SymbolicTrajectory]) -> list[str]:
        return [self.rank(t).intent for t in trajectories]

    # -- calibration ------------------------------------------------------------------------
    def _calibrated(
        self,
        trajectories: list[SymbolicTrajectory],
        intents: list[str],
        groups: list[str] | None,
    ) -> Calibration | None:
        """How sure the rankings are, learned from rankings of each training trajectory (and
        of its parts) by a model fitted without it; and the novelty threshold, from the fits
        of those trajectories under their own intent (known) and under the others only (as
        if their intent had been left out of training)."""
        labelled = [(t, y) for t, y in zip(trajectories, intents, strict=True) if t.steps]
        folds, scheme = _held_out_folds(
            [t.demonstration_id for t, _ in labelled],
            [groups[i] for i, t in enumerate(trajectories) if t.steps] if groups else None,
        )
        rows: dict[tuple[str, str], list[tuple[np.ndarray, int]]] = defaultdict(list)
        known: list[float] = []
        novel: list[float] = []
        for held in folds:
            rest = [labelled[i] for i in range(len(labelled)) if i not in held]
            if len({y for _, y in rest}) < 2:
                continue
            model = self._uncalibrated().fit(*_unzip(rest))
            for i in held:
                trajectory, intent = labelled[i]
                if intent not in model.weights_:
                    continue
                for part in (trajectory, *_parts(trajectory, self.space_.world)):
                    kind = "whole" if part.complete else "partial"
                    _, rankings = model._rankings(part, METHODS)
                    for method, ranking in rankings.items():
                        ranked = [name for name, _ in ranking.ranked]
                        rows[(method, kind)].append((_log_scores(ranking), ranked.index(intent)))
                        if kind == "whole" and method == "likelihood":
                            # Each intent's reward is learned from its own demonstrations
                            # alone (unless refined jointly), so the fit under the other
                            # intents is the fit a model that never learned this intent
                            # would find.
                            per_step = _fits(ranking)
                            known.append(max(per_step.values()))
                            novel.append(max(v for n, v in per_step.items() if n != intent))
        held_out = len(rows[("likelihood", "whole")])
        if held_out < MIN_HELD_OUT or not rows[("likelihood", "partial")]:
            return None
        temperatures = {
            method: {
                kind: round(fit_temperature(*_unzip(rows[(method, kind)])), 6)
                for kind in ("whole", "partial")
            }
            for method in METHODS
        }
        threshold = novelty_threshold(known, novel)
        return Calibration(
            temperatures, None if threshold is None else round(threshold, 6), held_out, scheme
        )

    def _uncalibrated(self) -> IntentRecognizer:
        return IntentRecognizer(**(self.get_params() | {"calibrate": False}), advisor=self.advisor)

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
            "discriminative": self.discriminative,
            "calibrate": self.calibrate,
            "world": self.world,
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
            "transitions": space.transitions,
        }
        return {
            "params": self.get_params() | {"features": features},
            "weights": {i: w.tolist() for i, w in self.weights_.items()},
            "feature_names": list(self.feature_names_),
            "key_objects": dict(self.key_objects_.strengths),
            "scene": self.scene_.to_dict() if self.scene_ else None,
            "calibration": self.calibration_.to_dict() if self.calibration_ else None,
            "training": self.training_summary_,
        }

    @classmethod
    def from_dict(cls, data: dict, advisor: Advisor | None = None) -> IntentRecognizer:
        """A stored recognizer (:meth:`to_dict`) that asks ``advisor`` for its Reward
        advice."""
        params = dict(data["params"])
        features = params.pop("features")
        # models stored before contact events (object classes) could be features have none
        classes = tuple(features.get("classes", ()))
        # models stored before worlds were data are CAD-120's
        params.setdefault("world", DEFAULT_WORLD)
        space = FeatureSpace(
            world=load_world(params["world"]),
            affordances=tuple(features["affordances"]),
            ordered=features["ordered"],
            events=tuple(features.get("events", ())),
            by_class=bool(classes),
            by_role=features.get("by_role", True),
            classes=classes,
            transitions=features.get("transitions", False),
        )
        model = cls(features=space, advisor=advisor, **params)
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
        # models stored before confidences were calibrated have none, and decide nothing
        calibration = data.get("calibration")
        model.calibration_ = Calibration.from_dict(calibration) if calibration else None
        return model


def _scene(trajectory: SymbolicTrajectory) -> set[str]:
    """The O-PrO classes of the objects a trajectory handles."""
    return set(trajectory.classes.values())


# Without subjects to hold out, the training demonstrations are held out in this many folds.
CALIBRATION_FOLDS = 3
# With more subjects than this, calibration holds out folds of subjects, not each in turn.
SUBJECT_FOLDS = 5


def _held_out_folds(ids: list[str], groups: list[str] | None) -> tuple[list[set[int]], str]:
    """Which trajectories each calibration fold holds out, and the scheme in words: each
    group (subject) in turn when there are two to SUBJECT_FOLDS of them, SUBJECT_FOLDS folds
    of whole groups when there are more (every SUBJECT_FOLDS-th subject by name: a subject
    never on both sides, and the cost of calibrating bounded however many people there
    are), else every CALIBRATION_FOLDS-th trajectory in the order of their ids (so the
    folds do not depend on the order given)."""
    if groups and len(set(groups)) > 1:
        names = sorted(set(groups))
        if len(names) <= SUBJECT_FOLDS:
            return (
                [{i for i, g in enumerate(groups) if g == name} for name in names],
                f"leave one subject out ({len(names)} subjects)",
            )
        fold_of = {name: k % SUBJECT_FOLDS for k, name in enumerate(names)}
        return (
            [{i for i, g in enumerate(groups) if fold_of[g] == k} for k in range(SUBJECT_FOLDS)],
            f"{SUBJECT_FOLDS} folds of subjects ({len(names)} subjects)",
        )
    order = sorted(range(len(ids)), key=lambda i: ids[i])
    folds = [set(order[k::CALIBRATION_FOLDS]) for k in range(CALIBRATION_FOLDS)]
    return [f for f in folds if f], f"{CALIBRATION_FOLDS} folds of demonstrations (one subject)"


def _parts(trajectory: SymbolicTrajectory, world: World) -> list[SymbolicTrajectory]:
    """What is seen of ``trajectory`` after each of PART_FRACTIONS of its states, as a
    demonstration still going on (:func:`~service.episodes.observed_part`)."""
    n = len(trajectory.steps)
    cuts = sorted({max(1, math.ceil(f * n)) for f in PART_FRACTIONS})
    return [observed_part(trajectory, k, world) for k in cuts]


def _unzip(pairs: Sequence[tuple[Any, Any]]) -> tuple[list[Any], list[Any]]:
    return [a for a, _ in pairs], [b for _, b in pairs]


def _fits(ranking: Ranking) -> dict[str, float]:
    """How well each intent's policy explains the demonstration's actions: their
    log-likelihood per step, as both rankings give it in their details."""
    steps = ranking.details["steps"]
    return {name: ll / steps for name, ll in ranking.details["log_likelihood"].items()}


def _log_scores(ranking: Ranking) -> np.ndarray:
    """The ranking's log-scores, best first: the log-posterior's terms (the actions' and the
    scene's log-likelihoods) or the log of AHP's priorities."""
    names = [name for name, _ in ranking.ranked]
    if ranking.method == "likelihood":
        actions = ranking.details["log_likelihood"]
        scene = ranking.details.get("scene_log_likelihood") or {}
        return np.array([actions[n] + scene.get(n, 0.0) for n in names])
    return log_scores([score for _, score in ranking.ranked])


def _undecided(
    ranking: Ranking,
    trajectory: SymbolicTrajectory,
    episodes: Episodes,
    confidence: float | None,
    decide_at: float,
    none_of_these: bool,
    fit: float,
    novelty: float | None,
) -> str | None:
    """Why the answer is not decided, or None when it is: intents tie, no hand handles any
    object, no step activates an affordance or an event, the demonstration fits none of the
    intents, the model has no calibrated confidence, or the confidence is under
    ``decide_at``."""
    if len(ranking.best) > 1:
        return f"{', '.join(ranking.best)} tie for first place"
    if trajectory.level != "symbolic" and set(trajectory.objects) <= set(trajectory.untouched):
        return "no hand handles any object"
    s, a = np.asarray(episodes.demos[0], dtype=np.int64).reshape(-1, 2).T
    if not episodes.mdp.features[s, a].any():
        return "no step activates an affordance or an event"
    if none_of_these:
        return (
            f"none of these: the demonstration fits none of the model's intents (its best "
            f"log-likelihood per step, {fit:.2f}, is under {novelty:.2f}, below which held-out "
            "demonstrations of intents left out of training fell)"
        )
    if confidence is None:
        return (
            "the model has no calibrated confidence: it was learned from too few "
            f"demonstrations to hold {MIN_HELD_OUT} out"
        )
    if confidence < decide_at:
        return (
            f"{ranking.ranked[0][0]} is right with probability {confidence:.2f}, under "
            f"{decide_at:.2f}"
        )
    return None

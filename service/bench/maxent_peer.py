"""A peer IRL implementation on the same CA-MDPs, for the benchmark: maximum-entropy IRL
(Ziebart et al. 2008) from the ``irl-maxent`` package on PyPI.

irl-maxent puts the reward on states and wants dense ``[from, to, action]`` transition
tables; the CA-MDP's reward is on (state, action) pairs. So every pair ``(s, a)`` becomes a
state of its own that carries ``phi(s, a)``: ``s --a--> (s, a) --0--> next_state[s, a]``, and
the CA-MDP's absorbing exit becomes the one terminal state. Recognition ranks intents by the
log-likelihood of the demonstrated actions under each intent's maximum-entropy policy, as the
``likelihood`` method does with the Boltzmann policy.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

import numpy as np
from irl_maxent import maxent
from irl_maxent import optimizer as optim
from irl_maxent.trajectory import Trajectory

from irl.camdp import CAMDP
from service.domain import SymbolicTrajectory
from service.episodes import FeatureSpace, build_episodes, fit_layout


def expand(mdp: CAMDP) -> tuple[np.ndarray, np.ndarray, int]:
    """Transition table ``[from, to, action]``, state features and the terminal state of the
    pair-expanded MDP: states ``0..S-1`` are the CA-MDP's, ``S + s*A + a`` the pair (s, a),
    and ``S + S*A`` the terminal."""
    n_s, n_a = mdp.n_states, mdp.n_actions
    n = n_s + n_s * n_a + 1
    terminal = n - 1
    p = np.zeros((n, n, n_a))
    features = np.zeros((n, mdp.n_features))
    for s in range(n_s):
        for a in range(n_a):
            pair = n_s + s * n_a + a
            p[s, pair, a] = 1.0
            nxt = mdp.next_state[s, a]
            p[pair, terminal if nxt < 0 else nxt, 0] = 1.0
            features[pair] = mdp.features[s, a]
    p[terminal, terminal, 0] = 1.0
    return p, features, terminal


def _trajectory(mdp: CAMDP, demo: Sequence[tuple[int, int]], terminal: int) -> Trajectory:
    n_s, n_a = mdp.n_states, mdp.n_actions
    transitions = []
    for s, a in demo:
        pair = n_s + s * n_a + a
        nxt = int(mdp.next_state[s, a])
        transitions += [(s, a, pair), (pair, 0, terminal if nxt < 0 else nxt)]
    return Trajectory(transitions)


class MaxEntRecognizer:
    """Per-intent maximum-entropy reward weights; intents ranked by likelihood.

    irl-maxent's own ``irl`` loops until the weights change by less than ``eps``, with no
    bound; this runs the same loop (its feature expectations, expected state visitation
    frequencies and exponentiated gradient ascent) for at most ``max_iter`` steps.
    """

    def __init__(
        self,
        *,
        features: FeatureSpace | None = None,
        gamma: float = 0.9,
        lr0: float = 0.2,
        eps: float = 1e-4,
        max_iter: int = 300,
    ) -> None:
        self.features = features
        self.gamma = gamma
        self.lr0 = lr0
        self.eps = eps
        self.max_iter = max_iter

    def _irl(self, mdp: CAMDP, demos: Sequence[Sequence[tuple[int, int]]]) -> np.ndarray:
        p, features, terminal = expand(mdp)
        trajectories = [_trajectory(mdp, d, terminal) for d in demos if d]
        e_features = maxent.feature_expectation_from_trajectories(features, trajectories)
        p_initial = maxent.initial_probabilities_from_trajectories(len(p), trajectories)
        theta = optim.Constant(1.0)(features.shape[1])
        step = optim.ExpSga(lr=optim.linear_decay(lr0=self.lr0))
        step.reset(theta)
        for _ in range(self.max_iter):
            before = theta.copy()
            svf = maxent.compute_expected_svf(p, p_initial, [terminal], features @ theta)
            step.step(e_features - features.T @ svf)
            if np.max(np.abs(theta - before)) < self.eps:
                break
        return theta

    def fit(
        self, trajectories: Sequence[SymbolicTrajectory], intents: Sequence[str]
    ) -> MaxEntRecognizer:
        by_intent: dict[str, list[SymbolicTrajectory]] = defaultdict(list)
        for trajectory, intent in zip(trajectories, intents, strict=True):
            if trajectory.steps:
                by_intent[intent].append(trajectory)
        # the recognizer's feature space and key objects for the same trajectories, so both
        # learn on one
        self.space_, self.key_objects_ = fit_layout(
            [t for ts in by_intent.values() for t in ts], self.features or FeatureSpace()
        )
        self.weights_ = {}
        for intent in sorted(by_intent):
            episodes = build_episodes(
                by_intent[intent], self.space_, self.gamma, keys=self.key_objects_
            )
            self.weights_[intent] = self._irl(episodes.mdp, episodes.demos)
        return self

    def log_likelihoods(self, trajectory: SymbolicTrajectory) -> dict[str, float]:
        episodes = build_episodes([trajectory], self.space_, self.gamma, keys=self.key_objects_)
        mdp, demo = episodes.mdp, episodes.demos[0]
        p, features, terminal = expand(mdp)
        out = {}
        for intent, theta in self.weights_.items():
            with np.errstate(divide="ignore", invalid="ignore"):
                policy = maxent.local_action_probabilities(p, [terminal], features @ theta)
            out[intent] = float(sum(np.log(max(policy[s, a], 1e-300)) for s, a in demo))
        return out

    def predict(self, trajectories: Sequence[SymbolicTrajectory]) -> list[str]:
        return [
            max(sorted(ll.items()), key=lambda kv: kv[1])[0]
            for ll in map(self.log_likelihoods, trajectories)
        ]

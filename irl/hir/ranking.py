"""Ranking intents for one demonstration (the HIR's last step), with ties kept as ties.

Two rankings over the same learned reward weights:

- ``likelihood``: the posterior over intents, uniform prior, from the log-likelihood of the
  demonstration's state-action pairs under each intent's Boltzmann policy (eq. 6-7);
- ``ahp``: the paper's section 5.4, ``R_i = sum_j a_ij w_j`` over
  the demonstration's decisions: ``a_ij`` from pairwise comparisons of how probable each
  intent's policy makes the action taken at decision ``j``, ``w_j`` how much the intents
  differ on it.

Either may weigh in how likely each intent makes the demonstration's scene (which kinds of
object it handles, :mod:`irl.hir.scene`): added to the log-likelihood, or multiplying the AHP
priorities (then renormalised). Both are of the intents' log-policies on the demonstration's
CA-MDP; ``log_pis`` gives them when the caller has already computed them
(:func:`irl.solver.log_policies`, in the order of ``weights``), as ranking one demonstration
both ways does.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from irl.camdp import CAMDP
from irl.hir import ahp
from irl.likelihood import demo_counts
from irl.solver import Backup, log_policies

TIE_RTOL = 1e-6
PROBABILITY_FLOOR = 1e-300


@dataclass(frozen=True)
class Ranking:
    """Intents best first with their scores; ``ties`` groups intents whose scores are equal
    within ``TIE_RTOL`` (a tie at the top means the demonstration does not decide)."""

    method: str
    ranked: tuple[tuple[str, float], ...]
    ties: tuple[tuple[str, ...], ...]
    drivers: tuple[tuple[str, float], ...]  # criterion -> contribution to the top score
    details: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def best(self) -> tuple[str, ...]:
        """The intent ranked first, or all intents tied for first place."""
        top = self.ranked[0][0]
        return next((group for group in self.ties if top in group), (top,))

    @property
    def scores(self) -> dict[str, float]:
        return dict(self.ranked)


def tie_groups(names: Sequence[str], scores: np.ndarray) -> tuple[tuple[str, ...], ...]:
    """Groups (of two or more) of names whose scores are equal within ``TIE_RTOL``."""
    order = np.argsort(-scores, kind="stable")
    scale = max(1.0, float(np.abs(scores).max()))
    groups: list[list[str]] = []
    for prev, cur in zip(order[:-1], order[1:], strict=True):
        if abs(scores[prev] - scores[cur]) <= TIE_RTOL * scale:
            if groups and groups[-1][-1] == names[prev]:
                groups[-1].append(names[cur])
            else:
                groups.append([names[prev], names[cur]])
    return tuple(tuple(g) for g in groups)


def make_ranking(
    method: str,
    names: Sequence[str],
    scores: np.ndarray,
    drivers: Sequence[tuple[str, float]] = (),
    details: dict[str, Any] | None = None,
) -> Ranking:
    """A ranking of ``names`` by ``scores`` (higher is better), ties grouped."""
    order = np.argsort(-scores, kind="stable")
    ranked = tuple((names[i], float(scores[i])) for i in order)
    return Ranking(method, ranked, tie_groups(names, scores), tuple(drivers), details or {})


def _top_drivers(
    names: Sequence[str], contributions: np.ndarray, k: int = 5
) -> tuple[tuple[str, float], ...]:
    order = np.argsort(-np.abs(contributions), kind="stable")[:k]
    return tuple((names[i], float(contributions[i])) for i in order if contributions[i] != 0)


def _log_policies(
    mdp: CAMDP,
    weights: Mapping[str, np.ndarray],
    beta: float,
    backup: Backup,
    given: np.ndarray | None,
) -> np.ndarray:
    """Each intent's log-policy on ``mdp`` in the order of ``weights``: ``given`` when the
    caller has them (both rankings of one demonstration need the same ones)."""
    if given is not None:
        return given
    return log_policies(mdp, list(weights.values()), beta, backup=backup)


def rank_by_likelihood(
    mdp: CAMDP,
    demo: Sequence[tuple[int, int]],
    weights: Mapping[str, np.ndarray],
    beta: float,
    backup: Backup = "boltzmann",
    scene: Mapping[str, float] | None = None,
    *,
    log_pis: np.ndarray | None = None,
) -> Ranking:
    """Posterior over intents (with ``scene``, the log-likelihood of the demonstration's
    scene under each intent, beside its actions'); drivers are the features whose reward
    under the winning intent most separates it from the runner-up along the demonstration."""
    intents = list(weights)
    counts = demo_counts(mdp, [demo])
    logpis = _log_policies(mdp, weights, beta, backup, log_pis)
    actions = np.array([float(np.sum(counts * log_pi)) for log_pi in logpis])
    ll = actions + (np.array([scene[i] for i in intents]) if scene else 0.0)
    posterior = np.exp(ll - ll.max())
    posterior /= posterior.sum()
    order = np.argsort(-ll, kind="stable")
    s, a = np.asarray(demo, dtype=np.int64).reshape(-1, 2).T
    visited = mdp.features[s, a].sum(axis=0)
    top = weights[intents[order[0]]]
    runner = weights[intents[order[1]]] if len(intents) > 1 else np.zeros_like(top)
    drivers = _top_drivers(mdp.feature_names, visited * (top - runner))
    details: dict[str, Any] = {
        "log_likelihood": dict(zip(intents, actions.tolist(), strict=True)),
        "steps": len(demo),
    }
    if scene:
        details["scene_log_likelihood"] = {i: scene[i] for i in intents}
    return make_ranking("likelihood", intents, posterior, drivers, details)


def rank_by_ahp(
    mdp: CAMDP,
    demo: Sequence[tuple[int, int]],
    weights: Mapping[str, np.ndarray],
    beta: float,
    backup: Backup = "boltzmann",
    scene: Mapping[str, float] | None = None,
    *,
    log_pis: np.ndarray | None = None,
) -> Ranking:
    """The paper's section 5.4, ``R_i = sum_j a_ij w_j``, with the demonstration's decisions
    as the criteria: on each demonstrated (state, action) the intents are compared pairwise
    (Saaty, :func:`irl.hir.ahp.local_priorities`) by the log-probability their Boltzmann
    policy gives the action taken (``a_ij``), and each decision weighs by how far apart the
    intents are on it (``w_j``: a decision every intent explains alike says nothing of which
    one it serves). The affordances enter through the rewards that make the policies; times
    each intent's likelihood of the ``scene`` when given. Drivers: the features of the
    decisions, each weighed by its decision's share of the top score."""
    intents = list(weights)
    s, a = np.asarray(demo, dtype=np.int64).reshape(-1, 2).T
    exact = _log_policies(mdp, weights, beta, backup, log_pis)[:, s, a]
    # compared on the scale of probabilities a float holds
    chosen = np.maximum(exact, np.log(PROBABILITY_FLOOR))
    spread = chosen.max(axis=0) - chosen.min(axis=0)
    decisions = [f"step {t}" for t in range(len(s))]
    local, _, by_decision = ahp.local_priorities(chosen)
    # The decisions' weights are their spreads, normalised: the principal eigenvector of
    # their own pairwise matrix would cost a T x T eigenproblem per demonstration (thousands
    # of steps), and ranked the bundled people's videos the same.
    criteria = spread / spread.sum() if spread.sum() > 0 else np.full(len(s), 1 / len(s))
    scores = local @ criteria
    ratios = dict(zip(decisions, by_decision, strict=True))
    details: dict[str, Any] = {
        "criteria_weights": dict(zip(decisions, criteria.tolist(), strict=True)),
        "consistency_ratios": ratios,
        "inconsistent": [d for d, cr in ratios.items() if cr > ahp.CR_THRESHOLD],
        # the actions' log-likelihood under each intent, as the likelihood ranking has it
        "log_likelihood": dict(zip(intents, exact.sum(axis=1).tolist(), strict=True)),
        "steps": len(s),
    }
    if scene:
        log_scene = np.array([scene[i] for i in intents])
        scores = scores * np.exp(log_scene - log_scene.max())
        scores = scores / scores.sum() if scores.sum() > 0 else scores
        details["scene_log_likelihood"] = {i: scene[i] for i in intents}
    best = int(np.argmax(scores))
    shares = local[best] * criteria
    contributions = shares @ mdp.features[s, a]
    return make_ranking(
        "ahp", intents, scores, _top_drivers(mdp.feature_names, contributions), details
    )

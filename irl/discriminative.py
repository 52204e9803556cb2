"""The intents' rewards refined jointly, so that each demonstration's own intent explains it best.

MLIRL (:mod:`irl.mlirl`) fits each intent's reward to that intent's demonstrations alone: a
reward that explains picking up well may explain arranging just as well, and nothing in the
fit says otherwise. Recognition asks another question -- which intent's policy makes this
demonstration most probable -- so the weights are refined on that question: the conditional
log-likelihood of the demonstrations' intents under the posterior over intents (a uniform
prior, each demonstration's state-action pairs under each intent's Boltzmann policy on the
demonstration's own CA-MDP, as :func:`irl.hir.ranking.rank_by_likelihood` ranks), with a
ridge that keeps every intent's weights near its MLIRL weights (the anchor, itself started
from the Advisor's Reward advice):

    J(W) = sum_d [ L_{y_d}(d) - log sum_i exp L_i(d) ] - (ridge / 2) sum_i ||w_i - anchor_i||^2

    dJ/dw_i = sum_d (1[y_d = i] - p_i(d)) dL_i(d)/dw_i - ridge (w_i - anchor_i)

where ``L_i(d)`` is the demonstration's log-likelihood under intent ``i`` and ``p_i(d)`` its
posterior. Maximised with L-BFGS-B on ``-J / D``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from irl.camdp import CAMDP
from irl.likelihood import log_likelihood_and_grad
from irl.solver import Backup, ValueIterationWarning

__all__ = ["Problem", "fit_jointly"]


@dataclass(frozen=True)
class Problem:
    """One labelled demonstration: its own CA-MDP, its (state, action) pairs, its intent's
    row in the weight matrix, and what the ranking adds to each intent's log-likelihood
    besides the actions' (the scene's, :mod:`irl.hir.scene`), if anything."""

    mdp: CAMDP
    demo: Sequence[tuple[int, int]]
    label: int
    offsets: np.ndarray | None = None


def fit_jointly(
    problems: Sequence[Problem],
    anchors: np.ndarray,
    beta: float,
    *,
    ridge: float = 1.0,
    backup: Backup = "boltzmann",
    max_iter: int = 100,
    tol: float = 1e-6,
) -> np.ndarray:
    """The ``(I, K)`` weights maximising ``J`` above, from ``anchors`` (``(I, K)``, one row per
    intent)."""
    if ridge <= 0:
        raise ValueError(f"ridge must be > 0 (it keeps the problem bounded), got {ridge}")
    anchors = np.asarray(anchors, dtype=np.float64)
    n_intents, n_features = anchors.shape
    if not problems:
        raise ValueError("no demonstration to refine the weights on")
    if any(not 0 <= p.label < n_intents for p in problems):
        raise ValueError(f"labels must index the {n_intents} rows of anchors")

    def objective(x: np.ndarray) -> tuple[float, np.ndarray]:
        weights = x.reshape(n_intents, n_features)
        total = 0.0
        grad = np.zeros_like(weights)
        lls = np.empty(n_intents)
        grads = np.empty((n_intents, n_features))
        for problem in problems:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ValueIterationWarning)
                for i in range(n_intents):
                    lls[i], grads[i] = log_likelihood_and_grad(
                        problem.mdp, [problem.demo], weights[i], beta, backup=backup
                    )
            scores = lls if problem.offsets is None else lls + problem.offsets
            top = scores.max()
            posterior = np.exp(scores - top)
            norm = posterior.sum()
            posterior /= norm
            total += scores[problem.label] - top - np.log(norm)
            coef = -posterior
            coef[problem.label] += 1.0
            grad += coef[:, None] * grads
        diff = weights - anchors
        total -= 0.5 * ridge * float((diff * diff).sum())
        grad -= ridge * diff
        return -total / len(problems), -grad.ravel() / len(problems)

    result = minimize(
        objective,
        anchors.ravel(),
        jac=True,
        method="L-BFGS-B",
        options={"maxiter": int(max_iter), "gtol": tol, "ftol": tol},
    )
    return np.asarray(result.x, dtype=np.float64).reshape(n_intents, n_features)

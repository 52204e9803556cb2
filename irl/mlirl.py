"""Extended maximum-likelihood IRL (Babes-Vroman et al. 2011; paper section 5.3, eq. 7).

MLIRL finds

    w_hat = argmax_w  log P(D | M, w) = argmax_w  sum_{(s, a) in D} log pi_w(a|s)

by gradient ascent, with ``pi_w`` the Boltzmann policy of the linear reward ``w . phi``
(:mod:`irl.solver`, the solver) and the likelihood and its gradient of
:mod:`irl.likelihood`; the estimator and the solver are apart, as in scikit-learn.

The "extension" of the paper is that the optimiser starts from the Advisor's one-shot Reward
advice ``A_r`` (``w0``) instead of a random vector, see :meth:`MLIRL.fit`.
"""

from __future__ import annotations

import warnings
from collections.abc import Hashable, Iterable
from typing import Any

import numpy as np
from scipy.optimize import minimize

from irl.camdp import CAMDP
from irl.likelihood import Demos, counts_log_likelihood, demo_counts, solution_log_likelihood
from irl.solver import (
    VI_MAX_ITER,
    VI_TOL,
    Backup,
    ValueIterationWarning,
    check_beta,
    check_weights,
    policy,
    soft_value_iteration,
)

__all__ = ["MLIRL"]


class MLIRL:
    """Maximum-likelihood IRL estimator (scikit-learn style).

    Maximises the penalised log-likelihood

        J(w) = sum_{(s,a) in D} log pi_w(a|s) - (l2 / 2) ||w - w_anchor||^2

    with L-BFGS-B on ``-J(w) / N`` (N = number of demonstrated steps; dividing by N leaves the
    maximiser unchanged and makes ``tol`` a per-step quantity).  ``w_anchor`` is the Reward
    advice ``w0`` when one is given -- the ridge then is a Gaussian prior centred on the
    Advisor's advice (MAP estimate) -- and 0 otherwise.  ``l2 = 0`` (default) is plain MLIRL.

    Args:
        beta: Boltzmann inverse temperature of eq. 6.
        gamma: discount; ``None`` uses each MDP's own ``gamma``.
        l2: ridge strength (see above), >= 0.
        tol: L-BFGS-B ``gtol`` and ``ftol`` on the per-step objective.
        max_iter: maximum L-BFGS-B iterations.
        random_state: seed (or Generator) of the random start used when ``w0`` is None.
        backup: ``"boltzmann"`` (Babes-Vroman, default) or ``"logsumexp"``.
        vi_tol, vi_max_iter: soft value-iteration tolerance and cap.

    Fitted attributes: ``weights_`` (K,), ``w0_`` (the start), ``log_likelihood_`` (total,
    unpenalised, at ``weights_``), ``n_iter_`` (L-BFGS-B iterations), ``n_fun_evals_``,
    ``converged_`` (L-BFGS-B success), ``message_``, ``vi_failures_`` (evaluations whose value
    iteration did not converge; a warning is issued if > 0), ``feature_names_in_``,
    ``n_features_in_``.
    """

    def __init__(
        self,
        beta: float = 1.0,
        gamma: float | None = None,
        l2: float = 0.0,
        tol: float = 1e-6,
        max_iter: int = 200,
        random_state: int | np.random.Generator | None = 0,
        backup: Backup = "boltzmann",
        vi_tol: float = VI_TOL,
        vi_max_iter: int = VI_MAX_ITER,
    ) -> None:
        self.beta = beta
        self.gamma = gamma
        self.l2 = l2
        self.tol = tol
        self.max_iter = max_iter
        self.random_state = random_state
        self.backup = backup
        self.vi_tol = vi_tol
        self.vi_max_iter = vi_max_iter

    # ------------------------------------------------------------------ fit
    def fit(self, mdp: CAMDP, demos: Demos, w0: np.ndarray | None = None) -> MLIRL:
        """Estimate the reward weights of ``demos`` (index pairs) on ``mdp``.

        ``w0`` is the Advisor's Reward advice ``A_r`` (start point and ridge anchor); when
        None the start is drawn from ``N(0, 1/K)`` with ``random_state`` (so ``|w| ~ 1`` for
        any K: a large random start would put the Boltzmann backup where it does not settle).
        """
        beta = check_beta(self.beta)
        if self.l2 < 0:
            raise ValueError(f"l2 must be >= 0, got {self.l2}")
        counts = demo_counts(mdp, demos)
        n_steps = float(counts.sum())
        if n_steps == 0:
            raise ValueError("no demonstrated (state, action) pairs to fit")
        n_k = mdp.n_features
        if w0 is None:
            rng = np.random.default_rng(self.random_state)
            start = rng.standard_normal(n_k) / np.sqrt(n_k)
            anchor = np.zeros(n_k)
        else:
            start = check_weights(mdp, w0).copy()
            anchor = start.copy()

        # The Boltzmann mean can have several fixed points: a warm start would make the
        # objective depend on the optimiser's path (hysteresis) and break the line search, so
        # each evaluation starts from V = 0.  The log-sum-exp fixed point is unique, so there
        # the previous evaluation's V is a safe warm start (local to this call).
        failures = [0]  # evaluations whose value iteration did not converge
        warm: list[np.ndarray | None] = [None]

        def objective(w: np.ndarray) -> tuple[float, np.ndarray]:
            with warnings.catch_warnings():
                # counted and reported once below instead of once per evaluation
                warnings.simplefilter("ignore", ValueIterationWarning)
                sol = soft_value_iteration(
                    mdp,
                    w,
                    beta,
                    gamma=self.gamma,
                    backup=self.backup,
                    grad=True,
                    vi_tol=self.vi_tol,
                    vi_max_iter=self.vi_max_iter,
                    v0=warm[0],
                )
            if self.backup == "logsumexp" and sol.converged:
                warm[0] = sol.v
            failures[0] += not sol.converged
            ll, g = solution_log_likelihood(sol, counts, beta, grad=True)
            assert g is not None
            diff = w - anchor
            f = -(ll - 0.5 * self.l2 * float(diff @ diff)) / n_steps
            return f, -(g - self.l2 * diff) / n_steps

        res = minimize(
            objective,
            start,
            jac=True,
            method="L-BFGS-B",
            options={"maxiter": int(self.max_iter), "gtol": self.tol, "ftol": self.tol},
        )
        self.w0_ = start
        self.weights_ = np.asarray(res.x, dtype=np.float64)
        self.n_iter_ = int(res.nit)
        self.n_fun_evals_ = int(res.nfev)
        self.vi_failures_ = failures[0]
        if failures[0]:
            warnings.warn(
                f"soft value iteration did not converge in {failures[0]} of {res.nfev} "
                f"likelihood evaluations (backup={self.backup!r}, beta={beta:g}); the fit may "
                "be unreliable -- consider backup='logsumexp', a smaller beta or l2 > 0",
                ValueIterationWarning,
                stacklevel=2,
            )
        self.converged_ = bool(res.success)
        self.message_ = str(res.message)
        self.feature_names_in_ = mdp.feature_names
        self.n_features_in_ = n_k
        self.log_likelihood_ = counts_log_likelihood(
            mdp, counts, self.weights_, beta, **self._solve_kwargs()
        )
        return self

    # -------------------------------------------------------------- helpers
    def _fitted_weights(self, mdp: CAMDP) -> np.ndarray:
        """``weights_`` reordered to ``mdp.feature_names`` (the reward is over named features)."""
        if not hasattr(self, "weights_"):
            raise RuntimeError("this MLIRL instance is not fitted yet; call fit() first")
        if mdp.feature_names == self.feature_names_in_:
            return self.weights_
        missing = set(mdp.feature_names) ^ set(self.feature_names_in_)
        if missing:
            raise ValueError(
                "feature names differ from those seen in fit: "
                f"{', '.join(sorted(map(str, missing)))}"
            )
        pos = {name: k for k, name in enumerate(self.feature_names_in_)}
        return self.weights_[[pos[name] for name in mdp.feature_names]]

    def _solve_kwargs(self) -> dict[str, Any]:
        return {
            "gamma": self.gamma,
            "backup": self.backup,
            "vi_tol": self.vi_tol,
            "vi_max_iter": self.vi_max_iter,
        }

    # ----------------------------------------------------------- inference
    def reward(self, mdp: CAMDP) -> np.ndarray:
        """Learned reward ``w . phi(s, a)`` on ``mdp`` as an ``(S, A)`` array."""
        return np.asarray(mdp.features @ self._fitted_weights(mdp))

    def predict_proba(self, mdp: CAMDP, states: Iterable[Hashable] | None = None) -> np.ndarray:
        """Boltzmann policy of the learned reward on ``mdp``.

        ``states`` are *symbolic* states (elements of ``mdp.states``); None gives all rows.
        Returns ``(len(states), A)``; each row is ``pi(. | s)``.
        """
        pi = policy(mdp, self._fitted_weights(mdp), self.beta, **self._solve_kwargs())
        if states is None:
            return pi
        return pi[[mdp.state_index(s) for s in states]]

    def score(self, mdp: CAMDP, demos: Demos) -> float:
        """Mean log-likelihood per demonstrated step of ``demos`` under the learned reward."""
        counts = demo_counts(mdp, demos)
        n_steps = float(counts.sum())
        if n_steps == 0:
            raise ValueError("no demonstrated (state, action) pairs to score")
        ll = counts_log_likelihood(
            mdp, counts, self._fitted_weights(mdp), self.beta, **self._solve_kwargs()
        )
        return ll / n_steps

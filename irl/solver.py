"""Soft value iteration: the Boltzmann-rational agent of a linear reward on a CA-MDP\\R
(paper section 5.3, eqs. 2, 5, 6), its policy and the policy's gradient in the weights.

The reward is linear in the CA-MDP\\R features (eq. 2),  ``r_w(s, a) = w . phi(s, a)``, and the
agent is modelled as Boltzmann-rational in the soft Q-values of that reward:

    Q_w(s, a)  = w . phi(s, a) + gamma * V_w(next(s, a)),        V_w(-1) = 0        (eq. 5)
    pi_w(a|s)  = exp(beta Q_w(s, a)) / sum_a' exp(beta Q_w(s, a'))                 (eq. 6)
    V_w(s)     = (x)_a Q_w(s, a)

where the backup "(x)" is, as in Babes-Vroman et al., the Boltzmann mean
``V(s) = sum_a pi_w(a|s) Q_w(s, a)`` (``backup="boltzmann"``, the default).  The alternative
``backup="logsumexp"`` uses ``V(s) = (1/beta) log sum_a exp(beta Q(s, a))``.

The gradient the likelihood needs is dQ/dw, obtained in forward mode alongside the values:

    dQ/dw(s, a) = phi(s, a) + gamma * dV/dw(next(s, a))
    dpi/dw(s, a) = beta pi(a|s) (dQ/dw(s, a) - sum_a' pi(a'|s) dQ/dw(s, a'))
    dV/dw(s)    = sum_a pi(a|s) dQ/dw(s, a) + sum_a Q(s, a) dpi/dw(s, a)        (Boltzmann)
                = sum_a pi(a|s) dQ/dw(s, a)                                       (logsumexp)

Solving eq. 5 (see :func:`soft_value_iteration`): sweeps ``V <- B(V)`` from ``V = 0``, handed
over to Newton steps on ``V = B(V)`` near the fixed point, stopping when the relative residual
``max|B(V) - V| / max(1, max|V|) <= vi_tol`` (default ``VI_TOL = 1e-10``); dV/dw, the fixed
point of the forward-mode recurrence above, is then obtained exactly by one sparse linear
solve.  The log-sum-exp backup is a gamma-contraction, so this always converges (cycles in the
transition graph are no problem).  The Boltzmann mean is *not* a non-expansion (Asadi &
Littman 2017): when ``beta * |Q|`` spreads are large it can have several fixed points or none
that attracts the sweeps (they 2-cycle).  The sweeps are then damped and Newton is tried; if
that fails too a :class:`ValueIterationWarning` is issued and the last iterate is used.  With
moderate rewards (``beta |w.phi| / (1 - gamma)`` of a few units) it converges like the other.

The likelihood of demonstrations under the policy is :mod:`irl.likelihood`'s, the estimator
that maximises it :mod:`irl.mlirl`'s.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

from irl.camdp import CAMDP

__all__ = [
    "VI_MAX_ITER",
    "VI_TOL",
    "Backup",
    "SoftSolution",
    "ValueIterationWarning",
    "check_beta",
    "check_weights",
    "log_policies",
    "log_policy",
    "log_policy_of",
    "policy",
    "soft_value_iteration",
]

#: Default value-iteration tolerance: relative residual ``max|B(V) - V| / max(1, max|V|)``.
VI_TOL = 1e-10
#: Default cap on plain value-iteration sweeps.
VI_MAX_ITER = 10_000
#: Sweeps hand over to Newton steps below this relative change ...
NEWTON_SWITCH = 1e-4
#: ... or when the change has not halved over this many sweeps.
STALL_WINDOW = 25
#: Cap on Newton steps.
NEWTON_MAX_ITER = 50
#: How many times the sweeps may hand over to Newton (it fails only far from a fixed point).
NEWTON_TRIES = 5
#: Smallest sweep damping factor (reached by halving when sweeps stall).
MIN_DAMPING = 1.0 / 64
#: Up to this many states ``I - dB/dV`` is solved dense: building a sparse matrix and its LU
#: costs more than a dense LAPACK solve on the CA-MDPs of a few demonstrations (tens of states).
DENSE_MAX_STATES = 400

Backup = Literal["boltzmann", "logsumexp"]


class ValueIterationWarning(RuntimeWarning):
    """Soft value iteration hit ``vi_max_iter`` before reaching ``vi_tol``."""


@dataclass(frozen=True)
class SoftSolution:
    """Result of :func:`soft_value_iteration` (all at the solved fixed point).

    ``q``, ``policy``, ``dq`` are computed from the returned ``v``/``dv``, so the gradient is
    the exact derivative of the returned values.
    """

    q: np.ndarray  # (S, A)
    v: np.ndarray  # (S,)
    policy: np.ndarray  # (S, A)
    dq: np.ndarray | None  # (S, A, K), None when the gradient was not requested
    dv: np.ndarray | None  # (S, K)
    n_iter: int  # sweeps (all attempts)
    n_newton: int  # Newton steps (all attempts)
    residual: float  # max|B(V) - V| / max(1, max|V|) at the returned V
    converged: bool


def _softmax_rows(x: np.ndarray) -> np.ndarray:
    # over the last axis (the actions); subtract the row max: exp never overflows and the
    # result is unchanged
    z = np.exp(x - x.max(axis=-1, keepdims=True))
    return np.asarray(z / z.sum(axis=-1, keepdims=True))


def _logsumexp_rows(x: np.ndarray) -> np.ndarray:
    m = x.max(axis=-1)
    return np.asarray(m + np.log(np.exp(x - m[..., None]).sum(axis=-1)))


def check_weights(mdp: CAMDP, w: np.ndarray) -> np.ndarray:
    w = np.asarray(w, dtype=np.float64)
    if w.shape != (mdp.n_features,):
        raise ValueError(f"w has shape {w.shape}, expected ({mdp.n_features},)")
    if not np.all(np.isfinite(w)):
        raise ValueError("w must be finite")
    return w


def check_beta(beta: float) -> float:
    beta = float(beta)
    if not (np.isfinite(beta) and beta > 0.0):
        raise ValueError(f"beta must be a positive finite number, got {beta}")
    return beta


class _Backup:
    """The soft Bellman backup ``B(V)(s) = (x)_a [r(s, a) + gamma V(next(s, a))]``.

    ``V`` is padded with a last entry fixed at 0 for the absorbing "left the MDP" state.
    ``r`` is ``(S, A)``, or ``(N, S, A)`` for N rewards backed up together (each row's
    arithmetic is the same as alone; ``V`` is then ``(N, S + 1)``).
    """

    def __init__(self, mdp: CAMDP, r: np.ndarray, beta: float, gamma: float, kind: Backup) -> None:
        if kind not in ("boltzmann", "logsumexp"):
            raise ValueError(f"backup must be 'boltzmann' or 'logsumexp', got {kind!r}")
        self.n_s = mdp.n_states
        self.r, self.beta, self.gamma, self.kind = r, beta, gamma, kind
        # -1 (left the MDP) points at the padding row n_s, which stays 0: V(-1) = 0
        self.nxt = np.where(mdp.next_state < 0, self.n_s, mdp.next_state)
        live = mdp.next_state >= 0
        self.rows = np.broadcast_to(np.arange(self.n_s)[:, None], live.shape)[live]
        self.cols = mdp.next_state[live]
        self.live = live

    def __call__(self, v_ext: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return ``(Q, pi, B(V))`` for the padded ``V``."""
        q = self.r + self.gamma * v_ext[..., self.nxt]
        pi = _softmax_rows(self.beta * q)
        if self.kind == "boltzmann":
            v = np.einsum("...a,...a->...", pi, q)
        else:
            v = _logsumexp_rows(self.beta * q) / self.beta
        return q, pi, v

    def backward_pass(self, levels: Sequence[np.ndarray]) -> np.ndarray:
        """The exact fixed point of an acyclic CA-MDP: each group's values from the groups
        after it (its successors), once, in order. Returns the padded ``V``."""
        v_ext = np.zeros((*self.r.shape[:-2], self.n_s + 1))
        for group in levels:
            q = self.r[..., group, :] + self.gamma * v_ext[..., self.nxt[group]]
            if self.kind == "boltzmann":
                v_ext[..., group] = np.einsum("...a,...a->...", _softmax_rows(self.beta * q), q)
            else:
                v_ext[..., group] = _logsumexp_rows(self.beta * q) / self.beta
        return v_ext

    def dv_dq(self, q: np.ndarray, pi: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``d B(V)(s) / d Q(s, a)``: ``pi (1 + beta (Q - V))`` (Boltzmann) or ``pi``."""
        if self.kind == "boltzmann":
            return np.asarray(pi * (1.0 + self.beta * (q - v[:, None])))
        return pi

    def i_minus_jacobian(self, d: np.ndarray) -> np.ndarray | sparse.csc_matrix:
        """``I - dB/dV`` with ``dB(V)(s)/dV(s') = gamma sum_{a: next(s,a)=s'} d(s, a)``,
        dense up to ``DENSE_MAX_STATES`` states and sparse above."""
        n = self.n_s
        weights = self.gamma * d[self.live]
        if n <= DENSE_MAX_STATES:
            jac = np.bincount(self.rows * n + self.cols, weights, minlength=n * n)
            return np.eye(n) - jac.reshape(n, n)
        jac = sparse.csr_matrix((weights, (self.rows, self.cols)), shape=(n, n))
        return sparse.csc_matrix(sparse.identity(n, format="csr") - jac)


def _linear_solve(a: np.ndarray | sparse.csc_matrix, b: np.ndarray) -> np.ndarray:
    try:
        if isinstance(a, np.ndarray):
            return np.linalg.solve(a, b)
        return np.asarray(splu(a).solve(b))
    except (RuntimeError, np.linalg.LinAlgError):
        # exactly singular: a bifurcation of the Boltzmann fixed point
        dense = a if isinstance(a, np.ndarray) else a.toarray()
        return np.asarray(np.linalg.lstsq(dense, b, rcond=None)[0])


def _rel(x: np.ndarray, scale: np.ndarray) -> float:
    return float(np.max(np.abs(x))) / max(1.0, float(np.max(np.abs(scale))))


def _newton(
    op: _Backup,
    v_ext: np.ndarray,
    q: np.ndarray,
    pi: np.ndarray,
    bv: np.ndarray,
    vi_tol: float,
) -> tuple[bool, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], int]:
    """Damped Newton on ``F(V) = B(V) - V`` from a point already close to the fixed point.

    Returns ``(converged, (v_ext, q, pi, bv), steps)``.
    """
    n_s = op.n_s
    v_ext = v_ext.copy()
    for step_no in range(1, NEWTON_MAX_ITER + 1):
        f = bv - v_ext[:n_s]
        step = _linear_solve(op.i_minus_jacobian(op.dv_dq(q, pi, bv)), f)
        # merit ||F||^2: the Newton step is a descent direction for it (not for the sup norm)
        alpha, base = 1.0, float(f @ f)
        while True:
            trial = v_ext.copy()
            trial[:n_s] += alpha * step
            tq, tpi, tbv = op(trial)
            tf = tbv - trial[:n_s]
            if float(tf @ tf) <= (1.0 - 2e-4 * alpha) * base:  # Armijo sufficient decrease
                break
            alpha *= 0.5
            if alpha < 1e-4:
                return False, (v_ext, q, pi, bv), step_no
        v_ext, q, pi, bv = trial, tq, tpi, tbv
        if _rel(bv - v_ext[:n_s], bv) <= vi_tol:
            return True, (v_ext, q, pi, bv), step_no
    return False, (v_ext, q, pi, bv), NEWTON_MAX_ITER


_State = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # (V padded, Q, pi, B(V))


def _fixed_point(
    op: _Backup, v_ext: np.ndarray, vi_tol: float, vi_max_iter: int
) -> tuple[int, int, float, _State]:
    """Damped sweeps with Newton hand-over; returns ``(sweeps, newton_steps, residual, state)``.

    Gives up early when the sweeps stall at the smallest damping after all Newton tries.
    """
    n_s = op.n_s
    v_ext = v_ext.copy()
    q, pi, bv = op(v_ext)
    residual = _rel(bv - v_ext[:n_s], bv)
    history = [residual]
    n_iter = n_newton = newton_tries = 0
    alpha = 1.0  # sweep damping: V <- (1 - alpha) V + alpha B(V) has the same fixed points
    while residual > vi_tol and n_iter < vi_max_iter:
        stalled = len(history) > STALL_WINDOW and residual > 0.5 * history[-1 - STALL_WINDOW]
        if (residual <= NEWTON_SWITCH or stalled) and newton_tries < NEWTON_TRIES:
            newton_tries += 1
            ok, (v_ext, q, pi, bv), steps = _newton(op, v_ext, q, pi, bv, vi_tol)
            n_newton += steps
            residual = _rel(bv - v_ext[:n_s], bv)  # Newton only accepts decreasing steps
            if ok:
                break
            history = [residual]
            stalled = False
        if stalled:
            if alpha <= MIN_DAMPING and newton_tries >= NEWTON_TRIES:
                break  # neither damping nor Newton gets closer: no attracting fixed point here
            # no contraction (the Boltzmann mean can cycle): damp harder
            alpha = max(0.5 * alpha, MIN_DAMPING)
            history = [residual]
        v_ext[:n_s] += alpha * (bv - v_ext[:n_s])
        q, pi, bv = op(v_ext)
        residual = _rel(bv - v_ext[:n_s], bv)
        history.append(residual)
        n_iter += 1
    return n_iter, n_newton, residual, (v_ext, q, pi, bv)


def soft_value_iteration(
    mdp: CAMDP,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
    grad: bool = True,
    vi_tol: float = VI_TOL,
    vi_max_iter: int = VI_MAX_ITER,
    v0: np.ndarray | None = None,
) -> SoftSolution:
    """Solve eqs. 5-6 for ``w`` (and dQ/dw when ``grad``), vectorised over states/actions.

    On an acyclic CA-MDP (``mdp.levels``, the usual case: demonstrations rarely revisit a
    symbolic state) the fixed point is unique and one backward pass over the states, each
    after its successors, gives it exactly. Otherwise ``V = B(V)`` is found by

    1. sweeps ``V <- V + alpha (B(V) - V)`` from ``v0`` (or 0), ``alpha = 1`` (plain value
       iteration, contracting at the rate ``gamma`` for a contraction).  When the residual has
       not halved over ``STALL_WINDOW`` sweeps (the Boltzmann mean can 2-cycle) ``alpha`` is
       halved, down to ``MIN_DAMPING`` -- damping keeps the fixed points and turns
       oscillation into convergence;
    2. Newton steps on ``F(V) = B(V) - V`` once the residual is below ``NEWTON_SWITCH`` or the
       sweeps stall: ``V <- V + t (I - dB/dV)^-1 F(V)`` with Armijo backtracking on
       ``||F||^2``, ``dB(V)(s)/dV(s') = gamma sum_{a: next(s,a)=s'} d(s, a)`` and
       ``d(s, a) = dB(V)(s)/dQ(s, a) = pi (1 + beta (Q - B(V)))`` (Boltzmann) or ``pi``
       (log-sum-exp); quadratic convergence to ``vi_tol`` in a few steps.

    Convergence means ``max|B(V) - V| <= vi_tol * max(1, max|B(V)|)``.  If a warm start fails
    the solve is retried from 0; if that fails a :class:`ValueIterationWarning` is issued and
    ``converged`` is False.

    The forward-mode derivative ``dV/dw = sum_a pi dQ/dw + sum_a Q dpi/dw = G + (dB/dV) dV/dw``
    with ``G(s) = sum_a d(s, a) phi(s, a)`` is a linear fixed point; at the solved ``V`` it is
    obtained exactly by one sparse solve ``(I - dB/dV) dV/dw = G`` (the limit of iterating the
    recurrence, without its truncation error), then ``dQ/dw = phi + gamma dV/dw(next)``.

    Args:
        mdp: the CA-MDP\\R.
        w: ``(K,)`` reward weights.
        beta: Boltzmann inverse temperature (> 0).
        gamma: overrides ``mdp.gamma`` when given.
        backup: ``"boltzmann"`` (``V = sum_a pi Q``) or ``"logsumexp"``.
        grad: also compute dQ/dw and dV/dw.
        vi_tol: relative residual tolerance (default ``VI_TOL = 1e-10``).
        vi_max_iter: cap on plain sweeps (Newton steps are capped at ``NEWTON_MAX_ITER``).
        v0: optional warm start for ``V`` (S,).
    """
    w = check_weights(mdp, w)
    beta = check_beta(beta)
    gamma = mdp.gamma if gamma is None else float(gamma)
    if not 0.0 <= gamma < 1.0:
        raise ValueError(f"gamma must be in [0, 1), got {gamma}")

    n_s = mdp.n_states
    op = _Backup(mdp, mdp.features @ w, beta, gamma, backup)  # r = w . phi (eq. 2)
    v_ext = np.zeros(n_s + 1)
    if v0 is not None:
        v_ext[:n_s] = np.asarray(v0, dtype=np.float64).reshape(n_s)

    if mdp.levels is not None:  # acyclic: exact in one backward pass, v0 not needed
        v_ext = op.backward_pass(mdp.levels)
        q, pi, bv = op(v_ext)
        n_iter, n_newton, residual = len(mdp.levels), 0, _rel(bv - v_ext[:n_s], bv)
    else:
        n_iter, n_newton, residual, (v_ext, q, pi, bv) = _fixed_point(
            op, v_ext, vi_tol, vi_max_iter
        )
    if residual > vi_tol and v0 is not None:
        # a warm start can sit in the basin of a cycle of the Boltzmann mean: retry cold
        cold = _fixed_point(op, np.zeros(n_s + 1), vi_tol, vi_max_iter)
        n_iter, n_newton = n_iter + cold[0], n_newton + cold[1]
        if cold[2] < residual:
            residual, (v_ext, q, pi, bv) = cold[2], cold[3]

    converged = residual <= vi_tol
    if not converged:
        warnings.warn(
            f"soft value iteration stopped at relative residual {residual:.3g} > tol={vi_tol:g} "
            f"({n_iter} sweeps, {n_newton} Newton steps, beta={beta:g}, backup={backup!r}); "
            "using the last iterate",
            ValueIterationWarning,
            stacklevel=2,
        )

    # report Q and pi of the returned V (not of B(V)), so that V, Q, pi, dQ are consistent
    v = v_ext[:n_s].copy()
    dq = dv = None
    if grad:
        d = op.dv_dq(q, pi, bv)
        g = np.einsum("sa,sak->sk", d, mdp.features)
        dv = _linear_solve(op.i_minus_jacobian(d), g).reshape(n_s, mdp.n_features)
        dv_ext = np.vstack([dv, np.zeros((1, mdp.n_features))])
        dq = mdp.features + gamma * dv_ext[op.nxt]
    return SoftSolution(
        q=q,
        v=v,
        policy=pi,
        dq=dq,
        dv=dv,
        n_iter=n_iter,
        n_newton=n_newton,
        residual=residual,
        converged=converged,
    )


def log_policy_of(q: np.ndarray, beta: float) -> np.ndarray:
    """``log pi(a|s)`` (eq. 6) of the soft Q-values ``q``, exact where the policy underflows."""
    z = beta * q
    return np.asarray(z - _logsumexp_rows(z)[..., None])


def policy(
    mdp: CAMDP,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
    vi_tol: float = VI_TOL,
    vi_max_iter: int = VI_MAX_ITER,
) -> np.ndarray:
    """Boltzmann policy ``pi_w(a|s)`` (eq. 6) as an ``(S, A)`` array (rows sum to 1)."""
    return soft_value_iteration(
        mdp,
        w,
        beta,
        gamma=gamma,
        backup=backup,
        grad=False,
        vi_tol=vi_tol,
        vi_max_iter=vi_max_iter,
    ).policy


def log_policy(
    mdp: CAMDP,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
    vi_tol: float = VI_TOL,
    vi_max_iter: int = VI_MAX_ITER,
) -> np.ndarray:
    """``log pi_w(a|s)`` as an ``(S, A)`` array, exact where ``policy`` underflows: the terms
    :func:`irl.likelihood.log_likelihood` sums."""
    sol = soft_value_iteration(
        mdp,
        w,
        beta,
        gamma=gamma,
        backup=backup,
        grad=False,
        vi_tol=vi_tol,
        vi_max_iter=vi_max_iter,
    )
    return log_policy_of(sol.q, float(beta))


def log_policies(
    mdp: CAMDP,
    weights: Sequence[np.ndarray],
    beta: float,
    *,
    backup: Backup = "boltzmann",
) -> np.ndarray:
    """``log pi_w(a|s)`` of every reward of ``weights`` at once, ``(N, S, A)``: as
    :func:`log_policy` gives each, in one backward pass for all on an acyclic CA-MDP (one
    solve per reward otherwise). Each reward's arithmetic is the same as alone, row by row,
    so the values are :func:`log_policy`'s."""
    levels = mdp.levels
    if levels is None or not weights:
        return np.array([log_policy(mdp, w, beta, backup=backup) for w in weights])
    beta = check_beta(beta)
    r = np.stack([mdp.features @ check_weights(mdp, w) for w in weights])  # (N, S, A)
    op = _Backup(mdp, r, beta, mdp.gamma, backup)
    q, _, _ = op(op.backward_pass(levels))
    return log_policy_of(q, beta)

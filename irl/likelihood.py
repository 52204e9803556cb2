"""The likelihood of demonstrations under the Boltzmann policy of a reward (eq. 7), its
gradient, and demonstrations sampled from that policy.

    L(w) = sum_{(s, a) in D} log pi_w(a|s),
    d log pi(a|s)/dw = beta (dQ/dw(s, a) - sum_a' pi(a'|s) dQ/dw(s, a'))

with ``pi_w`` and ``dQ/dw`` from :func:`irl.solver.soft_value_iteration`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from irl.camdp import CAMDP
from irl.solver import (
    VI_MAX_ITER,
    VI_TOL,
    Backup,
    SoftSolution,
    log_policy_of,
    policy,
    soft_value_iteration,
)

__all__ = [
    "Demos",
    "counts_log_likelihood",
    "demo_counts",
    "log_likelihood",
    "log_likelihood_and_grad",
    "sample_demos",
    "solution_log_likelihood",
]

#: What a set of demonstrations may be: an ``(N, 2)`` int array of ``(state, action)`` index
#: pairs, or a sequence of trajectories, each a sequence of such pairs (as ``CAMDP.encode``).
Demos = np.ndarray | Sequence[Sequence[tuple[int, int]]] | Sequence[tuple[int, int]]


def _as_pairs(mdp: CAMDP, demos: Demos) -> np.ndarray:
    """Flatten demonstrations to an ``(N, 2)`` int array of (state, action) indices."""
    if isinstance(demos, np.ndarray):
        pairs = demos
    else:
        chunks: list[np.ndarray] = []
        items = list(demos)
        # a flat list of (s, a) pairs, or a list of trajectories of pairs
        flat = bool(items) and all(
            len(x) == 2 and all(isinstance(i, int | np.integer) for i in x) for x in items
        )
        for traj in [items] if flat else items:
            chunks.append(np.asarray(list(traj), dtype=np.int64).reshape(-1, 2))
        pairs = np.concatenate(chunks) if chunks else np.empty((0, 2), dtype=np.int64)
    pairs = np.asarray(pairs)
    if pairs.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if not np.issubdtype(pairs.dtype, np.integer):
        raise TypeError("demonstrations must be integer (state, action) indices; use mdp.encode")
    pairs = pairs.reshape(-1, 2).astype(np.int64)
    bad = (
        (pairs[:, 0] < 0)
        | (pairs[:, 0] >= mdp.n_states)
        | (pairs[:, 1] < 0)
        | (pairs[:, 1] >= mdp.n_actions)
    )
    if np.any(bad):
        first = pairs[np.argmax(bad)]
        raise IndexError(
            f"demonstrated pair {tuple(int(x) for x in first)} is out of range for a CA-MDP "
            f"with {mdp.n_states} states and {mdp.n_actions} actions"
        )
    return pairs


def demo_counts(mdp: CAMDP, demos: Demos) -> np.ndarray:
    """``(S, A)`` counts of demonstrated (state, action) index pairs."""
    pairs = _as_pairs(mdp, demos)
    flat = np.bincount(
        pairs[:, 0] * mdp.n_actions + pairs[:, 1], minlength=mdp.n_states * mdp.n_actions
    )
    return flat.reshape(mdp.n_states, mdp.n_actions).astype(np.float64)


def solution_log_likelihood(
    sol: SoftSolution, counts: np.ndarray, beta: float, grad: bool
) -> tuple[float, np.ndarray | None]:
    """sum_{s,a} C(s,a) log pi(a|s) and its gradient beta sum C (dQ - sum_a' pi dQ)."""
    log_pi = log_policy_of(sol.q, beta)
    ll = float(np.sum(counts * log_pi))
    if not grad:
        return ll, None
    assert sol.dq is not None, "the solution was computed without its gradient"
    rows = np.flatnonzero(counts.sum(axis=1))  # only demonstrated states contribute
    c, dq, pi = counts[rows], sol.dq[rows], sol.policy[rows]
    dq_mean = np.einsum("sa,sak->sk", pi, dq)
    g = beta * (np.einsum("sa,sak->k", c, dq) - np.einsum("s,sk->k", c.sum(axis=1), dq_mean))
    return ll, g


def log_likelihood_and_grad(
    mdp: CAMDP,
    demos: Demos,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
    vi_tol: float = VI_TOL,
    vi_max_iter: int = VI_MAX_ITER,
) -> tuple[float, np.ndarray]:
    """``L(w) = sum_{(s,a) in D} log pi_w(a|s)`` (eq. 7) and ``dL/dw`` (K,)."""
    counts = demo_counts(mdp, demos)
    sol = soft_value_iteration(
        mdp,
        w,
        beta,
        gamma=gamma,
        backup=backup,
        grad=True,
        vi_tol=vi_tol,
        vi_max_iter=vi_max_iter,
    )
    ll, g = solution_log_likelihood(sol, counts, float(beta), grad=True)
    assert g is not None
    return ll, g


def log_likelihood(
    mdp: CAMDP,
    demos: Demos,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
    vi_tol: float = VI_TOL,
    vi_max_iter: int = VI_MAX_ITER,
) -> float:
    """``L(w) = sum_{(s,a) in D} log pi_w(a|s)`` (eq. 7), without the gradient."""
    return counts_log_likelihood(
        mdp,
        demo_counts(mdp, demos),
        w,
        beta,
        gamma=gamma,
        backup=backup,
        vi_tol=vi_tol,
        vi_max_iter=vi_max_iter,
    )


def counts_log_likelihood(
    mdp: CAMDP,
    counts: np.ndarray,
    w: np.ndarray,
    beta: float,
    *,
    gamma: float | None,
    backup: Backup,
    vi_tol: float,
    vi_max_iter: int,
) -> float:
    """``L(w)`` of demonstrations given as their ``(S, A)`` counts (:func:`demo_counts`)."""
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
    return solution_log_likelihood(sol, counts, float(beta), grad=False)[0]


def sample_demos(
    mdp: CAMDP,
    w: np.ndarray,
    beta: float,
    n_trajectories: int,
    max_length: int,
    *,
    random_state: int | np.random.Generator | None = 0,
    start_states: Sequence[int] | None = None,
    gamma: float | None = None,
    backup: Backup = "boltzmann",
) -> list[list[tuple[int, int]]]:
    """Sample trajectories of ``(s, a)`` index pairs from the Boltzmann policy of ``w``.

    A trajectory ends after ``max_length`` steps or when an action leaves the MDP (-1).
    Start states are uniform over all states unless ``start_states`` (indices) is given.
    All trajectories advance together, one vectorised draw per time step.
    """
    rng = np.random.default_rng(random_state)
    pi = policy(mdp, w, beta, gamma=gamma, backup=backup)
    cum = np.cumsum(pi, axis=1)
    pool = np.arange(mdp.n_states) if start_states is None else np.asarray(start_states)
    s = rng.choice(pool, size=n_trajectories)
    alive = np.ones(n_trajectories, dtype=bool)
    out: list[list[tuple[int, int]]] = [[] for _ in range(n_trajectories)]
    for _ in range(max_length):
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        u = rng.random(idx.size)
        # inverse-CDF draw; min() guards against a cumulative sum ending at 1 - eps
        a = np.minimum((cum[s[idx]] < u[:, None]).sum(axis=1), mdp.n_actions - 1)
        for k, si, ai in zip(idx.tolist(), s[idx].tolist(), a.tolist(), strict=True):
            out[k].append((si, ai))
        nxt = mdp.next_state[s[idx], a]
        alive[idx[nxt < 0]] = False
        s[idx] = np.where(nxt < 0, s[idx], nxt)
    return out

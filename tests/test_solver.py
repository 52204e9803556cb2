"""Tests of soft value iteration (irl.solver): the Bellman fixed point, its
gradient, the acyclic backward pass, dense and sparse solves."""

from __future__ import annotations

import numpy as np
import pytest

from irl.camdp import CAMDP
from irl.likelihood import log_likelihood, log_likelihood_and_grad, sample_demos
from irl.solver import Backup, log_policies, log_policy, soft_value_iteration


def random_mdp(
    n_s: int,
    n_a: int,
    n_k: int,
    seed: int,
    *,
    p_exit: float = 0.1,
    p_on: float = 0.4,
    gamma: float = 0.9,
) -> CAMDP:
    """Random deterministic MDP: successors uniform (so full of cycles), some exits."""
    rng = np.random.default_rng(seed)
    nxt = rng.integers(0, n_s, (n_s, n_a))
    nxt[rng.random((n_s, n_a)) < p_exit] = -1
    phi = (rng.random((n_s, n_a, n_k)) < p_on).astype(float)
    return CAMDP(
        states=tuple(f"s{i}" for i in range(n_s)),
        actions=tuple(f"a{j}" for j in range(n_a)),
        next_state=nxt,
        features=phi,
        feature_names=tuple(f"f{k}" for k in range(n_k)),
        gamma=gamma,
    )


def acyclic_mdp(n_s: int, n_a: int, n_k: int, seed: int) -> CAMDP:
    """Random MDP whose successors always have a higher index (a DAG), as demonstrations
    that never revisit a state give."""
    rng = np.random.default_rng(seed)
    nxt = np.array([[rng.integers(s + 1, n_s + 1) for _ in range(n_a)] for s in range(n_s)])
    nxt[nxt == n_s] = -1
    phi = (rng.random((n_s, n_a, n_k)) < 0.4).astype(float)
    return CAMDP(
        tuple(f"s{i}" for i in range(n_s)),
        tuple(f"a{j}" for j in range(n_a)),
        nxt,
        phi,
        tuple(f"f{k}" for k in range(n_k)),
        0.9,
    )


def bellman_residual(mdp: CAMDP, w: np.ndarray, beta: float, backup: Backup) -> float:
    sol = soft_value_iteration(mdp, w, beta, backup=backup, grad=False)
    v_ext = np.append(sol.v, 0.0)
    q = mdp.features @ w + mdp.gamma * v_ext[np.where(mdp.next_state < 0, -1, mdp.next_state)]
    if backup == "boltzmann":
        v = (sol.policy * q).sum(axis=1)
    else:
        v = np.log(np.exp(beta * q).sum(axis=1)) / beta
    return float(max(np.abs(q - sol.q).max(), np.abs(v - sol.v).max()))


# --------------------------------------------------------------------------- solver
@pytest.mark.parametrize("backup", ["boltzmann", "logsumexp"])
def test_solution_satisfies_soft_bellman_equation(backup: Backup) -> None:
    mdp = random_mdp(15, 4, 5, seed=1)
    w = np.random.default_rng(2).normal(size=5)
    assert bellman_residual(mdp, w, 1.5, backup) < 1e-8
    sol = soft_value_iteration(mdp, w, 1.5, backup=backup)
    assert sol.converged
    np.testing.assert_allclose(sol.policy.sum(axis=1), 1.0)


def test_oscillating_boltzmann_sweeps_still_solved() -> None:
    # On this MDP plain Boltzmann-mean sweeps 2-cycle (the operator is not a non-expansion);
    # damping + Newton must still find the fixed point.
    mdp = random_mdp(100, 10, 18, seed=7, p_on=0.3)
    w = np.random.default_rng(0).normal(size=18)
    v = np.zeros(101)
    nxt = np.where(mdp.next_state < 0, 100, mdp.next_state)
    r = mdp.features @ w
    for _ in range(300):
        q = r + mdp.gamma * v[nxt]
        p = np.exp(q - q.max(axis=1, keepdims=True))
        p /= p.sum(axis=1, keepdims=True)
        step = (p * q).sum(axis=1) - v[:100]
        v[:100] += step
    assert np.abs(step).max() > 1e-2  # plain iteration does not converge here
    sol = soft_value_iteration(mdp, w, 1.0)
    assert sol.converged and sol.n_newton > 0
    assert bellman_residual(mdp, w, 1.0, "boltzmann") < 1e-8


def test_gamma_zero_q_is_reward_and_exit_value_is_zero() -> None:
    mdp = random_mdp(6, 3, 2, seed=3, gamma=0.0)
    w = np.array([1.0, -2.0])
    sol = soft_value_iteration(mdp, w, 2.0)
    np.testing.assert_allclose(sol.q, mdp.features @ w)
    # all exits: Q = r exactly, whatever gamma
    all_exit = CAMDP(
        mdp.states, mdp.actions, np.full((6, 3), -1), mdp.features, mdp.feature_names, 0.9
    )
    np.testing.assert_allclose(soft_value_iteration(all_exit, w, 2.0).q, mdp.features @ w)


def test_acyclic_levels_order_every_successor_first() -> None:
    mdp = acyclic_mdp(12, 3, 4, seed=0)
    seen: set[int] = set()
    for group in mdp.levels:
        assert all(t in seen for s in group for t in mdp.next_state[s] if t >= 0)
        seen.update(group.tolist())
    assert seen == set(range(12))
    assert random_mdp(10, 3, 4, seed=0).levels is None  # uniform successors: cycles


@pytest.mark.parametrize("backup", ["boltzmann", "logsumexp"])
def test_backward_pass_on_a_dag_equals_value_iteration(backup: Backup) -> None:
    mdp = acyclic_mdp(15, 4, 5, seed=3)
    w = np.random.default_rng(3).normal(size=5)
    exact = soft_value_iteration(mdp, w, 2.0, backup=backup)
    iterated_mdp = acyclic_mdp(15, 4, 5, seed=3)
    iterated_mdp.__dict__["levels"] = None  # as if it had a cycle: the iterative solver
    iterated = soft_value_iteration(iterated_mdp, w, 2.0, backup=backup)
    assert exact.converged and exact.n_newton == 0 and exact.n_iter == len(mdp.levels)
    np.testing.assert_allclose(exact.v, iterated.v, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(exact.dq, iterated.dq, rtol=1e-7, atol=1e-7)
    demos = sample_demos(mdp, w, 2.0, 6, 8, random_state=1)
    ll, grad = log_likelihood_and_grad(mdp, demos, w, 2.0, backup=backup)
    h = 1e-5
    fd = np.array(
        [
            (
                log_likelihood(mdp, demos, w + h * e, 2.0, backup=backup)
                - log_likelihood(mdp, demos, w - h * e, 2.0, backup=backup)
            )
            / (2 * h)
            for e in np.eye(5)
        ]
    )
    assert np.max(np.abs(grad - fd)) <= 1e-5 * np.max(np.abs(fd))


def test_sparse_and_dense_solves_agree(monkeypatch) -> None:
    """Large CA-MDPs are solved with sparse LU, small ones dense: the same numbers."""
    from irl import solver

    mdp = random_mdp(30, 3, 4, seed=5)
    w = np.random.default_rng(5).normal(size=4)
    dense = soft_value_iteration(mdp, w, 1.5)
    monkeypatch.setattr(solver, "DENSE_MAX_STATES", 0)
    sparse = soft_value_iteration(mdp, w, 1.5)
    np.testing.assert_allclose(dense.v, sparse.v, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(dense.dq, sparse.dq, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("backup", ["boltzmann", "logsumexp"])
@pytest.mark.parametrize("make", [acyclic_mdp, random_mdp])
def test_the_policies_of_many_rewards_at_once_are_each_alone(make, backup: Backup) -> None:
    """One backward pass for every intent's reward gives each the very values (bit for bit)
    its own solve gives; a cyclic CA-MDP solves each reward in turn."""
    mdp = make(12, 4, 6, seed=3)
    rng = np.random.default_rng(5)
    weights = [rng.normal(size=6) for _ in range(9)]
    together = log_policies(mdp, weights, 2.0, backup=backup)
    alone = np.array([log_policy(mdp, w, 2.0, backup=backup) for w in weights])
    assert together.shape == (9, 12, 4)
    np.testing.assert_array_equal(together, alone)


def test_a_restricted_mdp_keeps_the_chosen_features_in_order() -> None:
    mdp = random_mdp(5, 3, 6, seed=1)
    kept = mdp.restricted(np.array([4, 1]))
    assert kept.feature_names == ("f4", "f1")
    np.testing.assert_array_equal(kept.features, mdp.features[:, :, [4, 1]])
    np.testing.assert_array_equal(kept.next_state, mdp.next_state)

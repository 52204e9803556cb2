"""Tests of extended MLIRL (irl.mlirl): gradient, solver, recovery, determinism, scoring."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from irl.camdp import CAMDP
from irl.mlirl import (
    MLIRL,
    Backup,
    demo_counts,
    log_likelihood,
    log_likelihood_and_grad,
    policy,
    sample_demos,
    soft_value_iteration,
)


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


# ------------------------------------------------------------------------- gradient
@pytest.mark.parametrize("backup", ["boltzmann", "logsumexp"])
@pytest.mark.parametrize("seed", [0, 1])
def test_gradient_matches_central_differences(backup: Backup, seed: int) -> None:
    mdp = random_mdp(10, 3, 4, seed=seed, p_exit=0.15)
    rng = np.random.default_rng(10 + seed)
    w = rng.normal(size=4)
    demos = sample_demos(mdp, rng.normal(size=4), 1.3, 8, 6, random_state=seed)
    assert any(mdp.next_state[s, a] >= 0 for t in demos for s, a in t)
    ll, grad = log_likelihood_and_grad(mdp, demos, w, 1.3, backup=backup)
    assert ll == pytest.approx(log_likelihood(mdp, demos, w, 1.3, backup=backup))
    h = 1e-5
    fd = np.array(
        [
            (
                log_likelihood(mdp, demos, w + h * e, 1.3, backup=backup)
                - log_likelihood(mdp, demos, w - h * e, 1.3, backup=backup)
            )
            / (2 * h)
            for e in np.eye(4)
        ]
    )
    assert np.max(np.abs(grad - fd)) <= 1e-5 * np.max(np.abs(fd))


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


def test_demo_formats_are_equivalent() -> None:
    mdp = random_mdp(8, 3, 3, seed=4)
    trajs = [[(0, 1), (2, 0)], [(3, 2)]]
    flat = [(0, 1), (2, 0), (3, 2)]
    arr = np.array(flat)
    w = np.array([0.5, -0.2, 1.0])
    lls = [log_likelihood(mdp, d, w, 1.0) for d in (trajs, flat, arr)]
    assert lls[0] == pytest.approx(lls[1]) == pytest.approx(lls[2])
    assert demo_counts(mdp, trajs).sum() == 3
    with pytest.raises(IndexError, match="out of range"):
        log_likelihood(mdp, [(8, 0)], w, 1.0)


# ------------------------------------------------------------------------- learning
TRUE_W = np.array([1.5, -1.0, 0.5, 2.0, -0.5])


@pytest.fixture(scope="module")
def world() -> tuple[CAMDP, list[list[tuple[int, int]]]]:
    mdp = random_mdp(20, 4, 5, seed=5)
    demos = sample_demos(mdp, TRUE_W, 1.0, 300, 10, random_state=1)
    return mdp, demos


def cosine(a: np.ndarray, b: np.ndarray) -> float:
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


def test_recovers_true_weights_and_policy(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    est = MLIRL(beta=1.0, random_state=3).fit(mdp, demos)
    assert est.converged_ and est.vi_failures_ == 0
    assert not np.allclose(est.w0_, TRUE_W)
    assert cosine(est.weights_, TRUE_W) > 0.9
    assert np.abs(est.predict_proba(mdp) - policy(mdp, TRUE_W, 1.0)).max() < 0.1
    assert est.log_likelihood_ == pytest.approx(log_likelihood(mdp, demos, est.weights_, 1.0))
    assert est.log_likelihood_ >= log_likelihood(mdp, demos, TRUE_W, 1.0)  # it is the MLE


def test_fit_is_deterministic_for_a_seed(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    a = MLIRL(random_state=7).fit(mdp, demos)
    b = MLIRL(random_state=7).fit(mdp, demos)
    c = MLIRL(random_state=8).fit(mdp, demos)
    np.testing.assert_array_equal(a.w0_, b.w0_)
    np.testing.assert_array_equal(a.weights_, b.weights_)
    assert a.n_iter_ == b.n_iter_
    assert not np.array_equal(a.w0_, c.w0_)


def test_advice_at_truth_converges_no_slower(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    advised = MLIRL(random_state=3).fit(mdp, demos, w0=TRUE_W)
    random = MLIRL(random_state=3).fit(mdp, demos)
    np.testing.assert_array_equal(advised.w0_, TRUE_W)
    assert advised.n_iter_ <= random.n_iter_
    np.testing.assert_allclose(advised.weights_, random.weights_, atol=1e-2)


def test_scores_held_out_same_reward_better(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    est = MLIRL().fit(mdp, demos)
    same = sample_demos(mdp, TRUE_W, 1.0, 50, 10, random_state=99)
    other = sample_demos(mdp, -TRUE_W[::-1], 1.0, 50, 10, random_state=99)
    assert est.score(mdp, same) > est.score(mdp, other)
    n = sum(map(len, same))
    assert est.score(mdp, same) == pytest.approx(log_likelihood(mdp, same, est.weights_, 1.0) / n)


def test_weights_transfer_to_another_mdp_by_feature_name(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    est = MLIRL().fit(mdp, demos)
    new = random_mdp(12, 4, 5, seed=11)
    new_demos = sample_demos(new, TRUE_W, 1.0, 30, 8, random_state=2)
    other_demos = sample_demos(new, -TRUE_W, 1.0, 30, 8, random_state=2)
    assert est.score(new, new_demos) > est.score(new, other_demos)
    # the same MDP with its features in another order gives the same policy
    perm = [3, 0, 4, 1, 2]
    shuffled = CAMDP(
        new.states,
        new.actions,
        new.next_state,
        new.features[:, :, perm],
        tuple(new.feature_names[k] for k in perm),
        new.gamma,
    )
    np.testing.assert_allclose(est.predict_proba(shuffled), est.predict_proba(new))
    np.testing.assert_allclose(est.reward(shuffled), est.reward(new))
    rows = est.predict_proba(new, states=["s3", "s0"])
    np.testing.assert_allclose(rows, est.predict_proba(new)[[3, 0]])
    wrong = CAMDP(
        new.states,
        new.actions,
        new.next_state,
        new.features,
        ("f0", "f1", "f2", "f3", "zz"),
        new.gamma,
    )
    with pytest.raises(ValueError, match="feature names differ"):
        est.score(wrong, new_demos)


def test_l2_anchors_on_advice(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    advice = np.zeros(5)
    strong = MLIRL(l2=1e6).fit(mdp, demos, w0=advice)
    assert np.abs(strong.weights_).max() < 1e-2
    anchored = MLIRL(l2=1e6).fit(mdp, demos, w0=TRUE_W)
    np.testing.assert_allclose(anchored.weights_, TRUE_W, atol=1e-2)


def test_gamma_override_and_errors(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    est = MLIRL(gamma=0.0, max_iter=50).fit(mdp, demos)
    myopic = MLIRL(max_iter=50).fit(mdp, demos)
    assert not np.allclose(est.weights_, myopic.weights_)
    with pytest.raises(RuntimeError, match="not fitted"):
        MLIRL().predict_proba(mdp)
    with pytest.raises(ValueError, match="no demonstrated"):
        MLIRL().fit(mdp, [])
    with pytest.raises(ValueError, match="w0 has shape|w has shape"):
        MLIRL().fit(mdp, demos, w0=np.zeros(3))
    with pytest.raises(ValueError, match="beta"):
        MLIRL(beta=0.0).fit(mdp, demos)


def test_sample_demos_deterministic_and_ends_at_exit() -> None:
    mdp = random_mdp(10, 3, 3, seed=6, p_exit=0.3)
    w = np.array([1.0, 0.0, -1.0])
    a = sample_demos(mdp, w, 1.0, 20, 15, random_state=4)
    b = sample_demos(mdp, w, 1.0, 20, 15, random_state=4)
    assert a == b
    for traj in a:
        assert 1 <= len(traj) <= 15
        for (s, act), (s2, _) in zip(traj, traj[1:], strict=False):
            assert mdp.next_state[s, act] == s2
        if len(traj) < 15:
            assert mdp.next_state[traj[-1][0], traj[-1][1]] == -1


def test_no_warnings_in_ordinary_fit(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MLIRL(backup="logsumexp").fit(mdp, demos)


def test_sparse_and_dense_solves_agree(monkeypatch) -> None:
    """Large CA-MDPs are solved with sparse LU, small ones dense: the same numbers."""
    import irl.mlirl as mlirl

    mdp = random_mdp(30, 3, 4, seed=5)
    w = np.random.default_rng(5).normal(size=4)
    dense = soft_value_iteration(mdp, w, 1.5)
    monkeypatch.setattr(mlirl, "DENSE_MAX_STATES", 0)
    sparse = soft_value_iteration(mdp, w, 1.5)
    np.testing.assert_allclose(dense.v, sparse.v, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(dense.dq, sparse.dq, rtol=1e-7, atol=1e-7)


def test_log_policy_is_the_log_of_the_policy_and_the_terms_of_the_likelihood():
    from irl.mlirl import log_policy

    mdp = acyclic_mdp(6, 3, 4, seed=3)
    w = np.array([1.0, -0.5, 0.3, 0.0])
    logs = log_policy(mdp, w, 2.0)
    np.testing.assert_allclose(np.exp(logs), policy(mdp, w, 2.0), rtol=1e-12)
    demo = [(0, 1), (2, 0)]
    assert sum(logs[s, a] for s, a in demo) == pytest.approx(log_likelihood(mdp, [demo], w, 2.0))

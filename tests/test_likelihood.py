"""Tests of the demonstrations' likelihood (irl.likelihood): its gradient, the demonstration
formats, sampling, and the log-policy terms it sums."""

from __future__ import annotations

import numpy as np
import pytest
from test_solver import acyclic_mdp, random_mdp

from irl.likelihood import demo_counts, log_likelihood, log_likelihood_and_grad, sample_demos
from irl.solver import Backup, log_policy, policy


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


def test_log_policy_is_the_log_of_the_policy_and_the_terms_of_the_likelihood():
    mdp = acyclic_mdp(6, 3, 4, seed=3)
    w = np.array([1.0, -0.5, 0.3, 0.0])
    logs = log_policy(mdp, w, 2.0)
    np.testing.assert_allclose(np.exp(logs), policy(mdp, w, 2.0), rtol=1e-12)
    demo = [(0, 1), (2, 0)]
    assert sum(logs[s, a] for s, a in demo) == pytest.approx(log_likelihood(mdp, [demo], w, 2.0))

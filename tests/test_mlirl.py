"""Tests of extended MLIRL (irl.mlirl), the estimator: recovery, determinism, advice,
scoring, transfer by feature name."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from test_solver import random_mdp

from irl.camdp import CAMDP
from irl.likelihood import log_likelihood, sample_demos
from irl.mlirl import MLIRL
from irl.solver import policy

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


def test_no_warnings_in_ordinary_fit(world: tuple[CAMDP, list]) -> None:
    mdp, demos = world
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MLIRL(backup="logsumexp").fit(mdp, demos)

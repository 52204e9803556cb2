"""Tests of the AHP recognizer (irl.hir.ahp)."""

from __future__ import annotations

import numpy as np
import pytest

from irl.hir import (
    CRITERIA_KEY,
    RANDOM_INDEX,
    consistency_ratio,
    local_priorities,
    priorities,
    random_index,
    rank,
    saaty_pairwise,
)


def test_consistent_matrix_has_zero_cr_and_proportional_priorities() -> None:
    v = np.array([4.0, 2.0, 1.0, 0.5, 3.0])
    a = v[:, None] / v[None, :]
    vec, lam = priorities(a)
    np.testing.assert_allclose(vec, v / v.sum(), atol=1e-12)
    assert lam == pytest.approx(len(v))
    assert consistency_ratio(a) == pytest.approx(0.0, abs=1e-12)


def test_known_saaty_example() -> None:
    # the classic 3x3 example: w = (0.637, 0.258, 0.105), lambda_max = 3.039, CR = 0.033
    a = np.array([[1, 3, 5], [1 / 3, 1, 3], [1 / 5, 1 / 3, 1]])
    vec, lam = priorities(a)
    np.testing.assert_allclose(vec, [0.637, 0.258, 0.105], atol=1e-3)
    assert lam == pytest.approx(3.039, abs=1e-3)
    assert consistency_ratio(a) == pytest.approx(0.033, abs=1e-3)


def test_random_index_table_and_extension() -> None:
    assert len(RANDOM_INDEX) == 15
    assert random_index(3) == 0.58 and random_index(10) == 1.49
    assert random_index(16) == pytest.approx((1.7699 * 16 - 4.3513) / 15)
    assert abs(random_index(16) - random_index(15)) < 0.05
    with pytest.raises(ValueError):
        random_index(0)


def test_small_matrices_have_zero_cr() -> None:
    assert consistency_ratio(np.array([[1.0]])) == 0.0
    assert consistency_ratio(np.array([[1.0, 7.0], [1 / 7, 1.0]])) == 0.0


def test_saaty_pairwise_reciprocal_and_scale() -> None:
    values = np.array([0.3, -1.2, 2.0, 0.3, 0.9])
    a = saaty_pairwise(values)
    np.testing.assert_allclose(a * a.T, 1.0)
    np.testing.assert_array_equal(np.diag(a), 1.0)
    assert a.max() == pytest.approx(9.0) and a.min() == pytest.approx(1 / 9)
    assert a[2, 1] == pytest.approx(9.0)  # best vs worst
    assert a[0, 3] == 1.0  # equal scores
    # linear in the difference against the spread
    assert a[4, 0] == pytest.approx(1 + 8 * 0.6 / 3.2)
    np.testing.assert_array_equal(saaty_pairwise(np.full(4, 2.5)), np.ones((4, 4)))
    assert saaty_pairwise(values, scale=5).max() == pytest.approx(5.0)


def test_saaty_pairwise_preserves_order() -> None:
    values = np.array([0.1, 0.7, 0.4, -0.3])
    vec, _ = priorities(saaty_pairwise(values))
    assert list(np.argsort(vec)) == list(np.argsort(values))
    assert np.all(vec > 0) and vec.sum() == pytest.approx(1.0)


def test_inconsistent_matrix_flagged() -> None:
    # a > b > c > a: a preference cycle
    cyclic = np.array([[1, 9, 1 / 9], [1 / 9, 1, 9], [9, 1 / 9, 1]])
    assert consistency_ratio(cyclic) > 0.1


def test_invalid_matrices() -> None:
    with pytest.raises(ValueError, match="square"):
        priorities(np.ones((2, 3)))
    with pytest.raises(ValueError, match="positive"):
        priorities(np.array([[1.0, -1.0], [-1.0, 1.0]]))


CRITERIA = ("reachable", "movable", "placeable", "scrubber", "openable")
INTENTS = ("arranging", "cleaning", "microwaving")
PROFILES = np.array(
    [
        [1.0, 1.0, 1.0, -0.5, -0.5],  # arranging: reach, move, place
        [1.0, -0.5, 0.2, 1.2, -0.5],  # cleaning: scrubber
        [0.5, -0.5, 0.2, -0.5, 1.3],  # microwaving: open
    ]
)


@pytest.mark.parametrize("target", [0, 1, 2])
def test_rank_puts_matching_profile_first(target: int) -> None:
    observed = PROFILES[target] + np.random.default_rng(target).normal(0, 0.1, 5)
    result = rank(PROFILES, observed, INTENTS, CRITERIA)
    assert result.best == INTENTS[target]
    assert result.ranking[0] == (INTENTS[target], pytest.approx(result.scores.max()))
    assert result.scores.sum() == pytest.approx(1.0)
    assert result.criteria_weights.sum() == pytest.approx(1.0)
    assert np.all(result.criteria_weights > 0)
    np.testing.assert_allclose(result.local_priorities.sum(axis=0), 1.0)
    np.testing.assert_allclose(result.scores, result.local_priorities @ result.criteria_weights)
    assert set(result.consistency_ratios) == {*CRITERIA, CRITERIA_KEY}


def test_rank_flags_inconsistent_matrices() -> None:
    # three alternatives evenly spaced on a criterion: the linear map gives 5, 5 and 9 where a
    # consistent matrix would need 25, so that matrix has CR just above 0.1
    weights = np.array([[0.0, 1.0], [0.5, 1.0], [1.0, 0.0]])
    result = rank(weights, np.array([1.0, 0.2]), ("a", "b", "c"), ("x", "y"))
    assert result.consistency_ratios["x"] > 0.1
    assert result.consistency_ratios["y"] == pytest.approx(0.0, abs=1e-9)
    assert result.consistency_ratios[CRITERIA_KEY] == 0.0  # 2 criteria
    assert result.inconsistent == ["x"]


def test_rank_validates_inputs() -> None:
    with pytest.raises(ValueError, match="observed_weights"):
        rank(PROFILES, np.ones(4), INTENTS, CRITERIA)
    with pytest.raises(ValueError, match="names"):
        rank(PROFILES, np.ones(5), INTENTS[:2], CRITERIA)
    with pytest.raises(ValueError, match="unique"):
        rank(PROFILES, np.ones(5), INTENTS, ("a", "a", "b", "c", "d"))


def test_ahp_over_decisions_weighs_the_ones_that_tell_the_intents_apart() -> None:
    """Two decisions: at the first the intents disagree on the action taken, at the second
    both actions do the same, so every intent explains it alike and it weighs least."""
    from irl.camdp import CAMDP
    from irl.hir.ranking import rank_by_ahp

    features = np.array([[[1.0, 0.0], [0.0, 1.0]], [[1.0, 1.0], [1.0, 1.0]]])
    mdp = CAMDP(
        ("s0", "s1"), ("a0", "a1"), np.array([[1, 1], [-1, -1]]), features, ("f0", "f1"), 0.9
    )
    weights = {"seeks_f0": np.array([1.0, -1.0]), "seeks_f1": np.array([-1.0, 1.0])}
    ranking = rank_by_ahp(mdp, [(0, 0), (1, 0)], weights, 2.0)
    assert ranking.ranked[0][0] == "seeks_f0"
    criteria = ranking.details["criteria_weights"]
    assert criteria["step 0"] > criteria["step 1"]
    assert sum(ranking.scores.values()) == pytest.approx(1.0)
    assert ranking.drivers[0][0] == "f0"  # the feature of the decision that decided


def test_local_priorities_solved_together_are_each_matrix_alone() -> None:
    """The criteria's eigenproblems in one call: each priority vector and consistency ratio
    is the one its matrix gives by itself."""
    rng = np.random.default_rng(7)
    weights = rng.normal(size=(9, 30))
    local, matrices, ratios = local_priorities(weights)
    assert local.shape == (9, 30) and len(matrices) == len(ratios) == 30
    for j, matrix in enumerate(matrices):
        vector, _ = priorities(matrix)
        np.testing.assert_array_equal(local[:, j], vector)
        assert ratios[j] == consistency_ratio(matrix)

"""The intents' rewards refined jointly (irl.discriminative): the objective, its gradient,
and what it is for."""

from __future__ import annotations

import numpy as np
import pytest
from test_solver import acyclic_mdp

from irl.discriminative import Problem, fit_jointly
from irl.likelihood import log_likelihood, sample_demos


def conditional_log_likelihood(problems, weights, beta):
    total = 0.0
    for p in problems:
        lls = np.array([log_likelihood(p.mdp, [p.demo], w, beta) for w in weights])
        total += lls[p.label] - np.log(np.exp(lls - lls.max()).sum()) - lls.max()
    return total


def test_refining_makes_each_demonstrations_own_intent_more_probable():
    """Two intents whose MLIRL weights (here: equal anchors) cannot tell their
    demonstrations apart are told apart after the refinement."""
    beta = 1.0
    truth = np.array([[1.0, -1.0, 0.0], [-1.0, 1.0, 0.0]])
    problems = []
    for k in range(12):
        mdp = acyclic_mdp(6, 3, 3, seed=k)
        label = k % 2
        demo = sample_demos(mdp, truth[label], beta, 1, 5, random_state=k)[0]
        if demo:
            problems.append(Problem(mdp, demo, label))
    anchors = np.zeros((2, 3))
    refined = fit_jointly(problems, anchors, beta, ridge=0.1)
    before = conditional_log_likelihood(problems, anchors, beta)
    after = conditional_log_likelihood(problems, refined, beta)
    assert after > before
    # the refined weights lean each intent towards the feature its demonstrations seek
    assert refined[0, 0] > refined[1, 0] and refined[1, 1] > refined[0, 1]


def test_the_ridge_must_bound_the_problem():
    with pytest.raises(ValueError, match="ridge"):
        fit_jointly([], np.zeros((2, 3)), 1.0, ridge=0.0)

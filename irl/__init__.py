"""The pure learning core of affordance-irl (numpy + scipy only).

* :mod:`irl.camdp` -- the deterministic CA-MDP\\R built from symbolic trajectories;
* :mod:`irl.solver` -- the soft Bellman solution, its policy and gradient;
* :mod:`irl.likelihood` -- the demonstrations' log-likelihood and its gradient, sampling;
* :mod:`irl.mlirl` -- extended MLIRL, the estimator;
* :mod:`irl.hir` -- AHP-based human intent recognition over learned reward weights.
"""

from irl.camdp import CAMDP, Step, TransitionConflictWarning
from irl.hir import AHPResult, consistency_ratio, priorities, rank, saaty_pairwise
from irl.likelihood import demo_counts, log_likelihood, log_likelihood_and_grad, sample_demos
from irl.mlirl import MLIRL
from irl.solver import (
    SoftSolution,
    ValueIterationWarning,
    policy,
    soft_value_iteration,
)

__all__ = [
    "CAMDP",
    "MLIRL",
    "AHPResult",
    "SoftSolution",
    "Step",
    "TransitionConflictWarning",
    "ValueIterationWarning",
    "consistency_ratio",
    "demo_counts",
    "log_likelihood",
    "log_likelihood_and_grad",
    "policy",
    "priorities",
    "rank",
    "saaty_pairwise",
    "sample_demos",
    "soft_value_iteration",
]

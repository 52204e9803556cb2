"""Analytic Hierarchy Process (Saaty 1980, 1988) for the HIR ``H_a`` (paper section 5.4).

The alternatives are the high-level intents, the criteria are the object-affordance features.
For intent ``i`` and criterion ``j`` the paper ranks

    R_i = sum_j a_ij w_j

where ``a_ij`` is the local priority of intent ``i`` on criterion ``j`` (the principal
eigenvector of the pairwise comparison matrix of the intents on that criterion -- the first two
steps of AHP) and ``w_j`` the weight of criterion ``j``, taken from the reward weights ``W_A``
learned by MLIRL for the observed demonstration (again through a pairwise matrix, so that the
``w_j`` are positive and sum to 1).

Consistency (Saaty): for an ``n x n`` reciprocal matrix with principal eigenvalue
``lambda_max >= n``, ``CI = (lambda_max - n) / (n - 1)`` and ``CR = CI / RI(n)`` with the random
index ``RI``; ``CR <= 0.1`` is acceptable.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "CR_THRESHOLD",
    "CRITERIA_KEY",
    "RANDOM_INDEX",
    "AHPResult",
    "consistency_ratio",
    "local_priorities",
    "priorities",
    "random_index",
    "rank",
    "saaty_pairwise",
]

#: Saaty's random consistency index RI(n), n = 1..15 (mean CI of random reciprocal matrices).
RANDOM_INDEX: tuple[float, ...] = (
    0.0,
    0.0,
    0.58,
    0.90,
    1.12,
    1.24,
    1.32,
    1.41,
    1.45,
    1.49,
    1.51,
    1.48,
    1.56,
    1.57,
    1.59,
)
#: Matrices with a consistency ratio above this are reported as inconsistent.
CR_THRESHOLD = 0.1
#: Key of the criteria matrix in ``AHPResult.consistency_ratios``.
CRITERIA_KEY = "__criteria__"


def random_index(n: int) -> float:
    """RI(n): Saaty's table for ``n <= 15``; beyond it the regression of Alonso & Lamata
    (2006) on the mean ``lambda_max`` of random matrices, ``RI = (1.7699 n - 4.3513)/(n - 1)``
    (it gives 1.585 at n = 15, continuous with the table)."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    if n <= len(RANDOM_INDEX):
        return RANDOM_INDEX[n - 1]
    return (1.7699 * n - 4.3513) / (n - 1)


def saaty_pairwise(values: np.ndarray, scale: int = 9) -> np.ndarray:
    """Reciprocal pairwise comparison matrix of alternatives from their scores on one criterion.

    Mapping (difference against the spread): with ``spread = max(v) - min(v)``, for
    ``v_i >= v_j``

        a_ij = 1 + (scale - 1) * (v_i - v_j) / spread,      a_ji = 1 / a_ij,

    so equal scores give 1 ("equal importance"), the best against the worst gets ``scale``
    (9, "extreme importance") and everything else is linear in between; ``a_ii = 1``.  A
    difference (not a ratio) is used because reward weights may be zero or negative.  If all
    scores are equal the matrix is all ones.
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    if v.size == 0:
        raise ValueError("need at least one value")
    if not np.all(np.isfinite(v)):
        raise ValueError("values must be finite")
    if scale < 1:
        raise ValueError(f"scale must be >= 1, got {scale}")
    spread = float(v.max() - v.min())
    if spread == 0.0:
        return np.ones((v.size, v.size))
    diff = (v[:, None] - v[None, :]) / spread  # in [-1, 1], antisymmetric
    a = 1.0 + (scale - 1.0) * np.abs(diff)
    # the lower value of each pair gets the reciprocal
    return np.where(diff >= 0.0, a, 1.0 / a)


def _check_pairwise(matrix: np.ndarray) -> np.ndarray:
    m = np.asarray(matrix, dtype=np.float64)
    if m.ndim != 2 or m.shape[0] != m.shape[1] or m.shape[0] == 0:
        raise ValueError(f"a pairwise comparison matrix must be square, got shape {m.shape}")
    if not np.all(np.isfinite(m)) or np.any(m <= 0):
        raise ValueError("a pairwise comparison matrix must have positive finite entries")
    return m


def priorities(matrix: np.ndarray) -> tuple[np.ndarray, float]:
    """Principal (Perron) eigenvector of a positive pairwise matrix, normalised to sum 1.

    Returns ``(vector, lambda_max)``.  For a positive matrix the Perron root is real and
    simple and its eigenvector can be taken strictly positive (Perron-Frobenius).
    """
    m = _check_pairwise(matrix)
    eigvals, eigvecs = np.linalg.eig(m)
    k = int(np.argmax(eigvals.real))
    vec = np.abs(eigvecs[:, k].real)  # sign of an eigenvector is arbitrary
    return vec / vec.sum(), float(eigvals[k].real)


def consistency_ratio(matrix: np.ndarray) -> float:
    """Saaty's ``CR = ((lambda_max - n) / (n - 1)) / RI(n)``; 0 for ``n <= 2``.

    (Every 2 x 2 reciprocal matrix is consistent.)  Rounding can make ``lambda_max`` a hair
    below ``n`` for a consistent matrix, so the result is clipped at 0.
    """
    m = _check_pairwise(matrix)
    return 0.0 if m.shape[0] <= 2 else ratio_of(priorities(m)[1], m.shape[0])


def ratio_of(lambda_max: float, n: int) -> float:
    """:func:`consistency_ratio` from the Perron root of an ``n x n`` matrix (the
    eigenproblem, solved once for the priorities, is the cost of both)."""
    if n <= 2:
        return 0.0
    ci = (lambda_max - n) / (n - 1)
    return max(0.0, float(ci / random_index(n)))


@dataclass
class AHPResult:
    """Outcome of :func:`rank`.

    Attributes:
        alternatives: names of the alternatives (intents), in input order.
        criteria: names of the criteria (affordance features), in input order.
        scores: ``(n_alt,)`` ``R_i = sum_j a_ij w_j`` (sum to 1).
        criteria_weights: ``(n_crit,)`` ``w_j`` (positive, sum to 1).
        local_priorities: ``(n_alt, n_crit)`` ``a_ij`` (each column sums to 1).
        consistency_ratios: CR of each criterion's matrix (by criterion name) and of the
            criteria matrix (under :data:`CRITERIA_KEY`).
        inconsistent: names (criteria and/or :data:`CRITERIA_KEY`) whose CR > 0.1.
    """

    alternatives: tuple[str, ...]
    criteria: tuple[str, ...]
    scores: np.ndarray
    criteria_weights: np.ndarray
    local_priorities: np.ndarray
    consistency_ratios: dict[str, float] = field(default_factory=dict)
    inconsistent: list[str] = field(default_factory=list)

    @property
    def ranking(self) -> list[tuple[str, float]]:
        """Alternatives with their scores, best first (ties keep input order)."""
        order = np.argsort(-self.scores, kind="stable")
        return [(self.alternatives[i], float(self.scores[i])) for i in order]

    @property
    def best(self) -> str:
        """The top-ranked alternative."""
        return self.ranking[0][0]


def local_priorities(
    alternative_weights: np.ndarray, scale: int = 9
) -> tuple[np.ndarray, list[np.ndarray], list[float]]:
    """``a_ij`` (n_alt, n_crit): each criterion's priority vector over the alternatives, from
    the pairwise matrix of their weights on it; also the matrices and their consistency
    ratios, one per criterion. The eigenproblems are solved together (one call, each matrix
    by itself: each vector is :func:`priorities`')."""
    aw = np.asarray(alternative_weights, dtype=np.float64)
    matrices = [saaty_pairwise(aw[:, j], scale) for j in range(aw.shape[1])]
    if not matrices:
        return np.zeros(aw.shape), [], []
    eigvals, eigvecs = np.linalg.eig(np.array(matrices))
    k = np.argmax(eigvals.real, axis=1)
    columns = np.arange(len(matrices))
    vectors = np.abs(eigvecs[columns, :, k].real)
    local = (vectors / vectors.sum(axis=1, keepdims=True)).T.reshape(aw.shape)
    n = aw.shape[0]
    ratios = [ratio_of(float(lam), n) for lam in eigvals[columns, k].real]
    return local, matrices, ratios


def rank(
    alternative_weights: np.ndarray,
    observed_weights: np.ndarray,
    alternatives: Sequence[str],
    criteria: Sequence[str],
    scale: int = 9,
    local: np.ndarray | None = None,
    ratios: Mapping[str, float] | None = None,
) -> AHPResult:
    """Rank alternatives (intents) for an observed demonstration by AHP (paper section 5.4).

    Args:
        alternative_weights: ``(n_alt, n_crit)``: the learned reward weights ``W_A`` of each
            known intent over the criteria (affordance features).
        observed_weights: ``(n_crit,)``: ``W_A`` learned from the observed demonstration.
        alternatives: ``n_alt`` names; criteria: ``n_crit`` names.
        scale: top of the comparison scale used by :func:`saaty_pairwise`.
        local, ratios: the alternatives' local priorities and each criterion's consistency
            ratio when already known (:func:`local_priorities` of ``alternative_weights``:
            they depend on the known intents only, not on the observed demonstration).

    Steps: for each criterion ``j`` the pairwise matrix of the alternatives on column ``j``
    gives ``a_.j`` (its priority vector); the pairwise matrix of the criteria on
    ``observed_weights`` gives ``w``; ``R_i = sum_j a_ij w_j``.
    """
    aw = np.asarray(alternative_weights, dtype=np.float64)
    ow = np.asarray(observed_weights, dtype=np.float64).reshape(-1)
    alternatives = tuple(alternatives)
    criteria = tuple(criteria)
    if aw.ndim != 2:
        raise ValueError(f"alternative_weights must be 2-D (n_alt, n_crit), got {aw.shape}")
    n_alt, n_crit = aw.shape
    if len(alternatives) != n_alt or len(criteria) != n_crit:
        raise ValueError(
            f"got {len(alternatives)} alternative and {len(criteria)} criterion names for "
            f"alternative_weights of shape {aw.shape}"
        )
    if ow.shape != (n_crit,):
        raise ValueError(f"observed_weights has shape {ow.shape}, expected ({n_crit},)")
    if len(set(criteria)) != n_crit or CRITERIA_KEY in criteria:
        raise ValueError(f"criterion names must be unique and differ from {CRITERIA_KEY!r}")
    if len(set(alternatives)) != n_alt:
        raise ValueError("alternative names must be unique")

    if local is None or ratios is None:
        local, _, by_criterion = local_priorities(aw, scale)
        ratios = dict(zip(criteria, by_criterion, strict=True))
    elif local.shape != aw.shape:
        raise ValueError(f"local priorities have shape {local.shape}, expected {aw.shape}")
    crs = {name: float(ratios[name]) for name in criteria}
    criteria_matrix = saaty_pairwise(ow, scale)
    w, lambda_max = priorities(criteria_matrix)
    crs[CRITERIA_KEY] = ratio_of(lambda_max, len(ow))

    return AHPResult(
        alternatives=alternatives,
        criteria=criteria,
        scores=local @ w,
        criteria_weights=w,
        local_priorities=local,
        consistency_ratios=crs,
        inconsistent=[name for name, cr in crs.items() if cr > CR_THRESHOLD],
    )

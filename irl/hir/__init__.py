"""Human intent recognition ``H_a``: AHP over learned reward weights (paper section 5.4)."""

from irl.hir.ahp import (
    CR_THRESHOLD,
    CRITERIA_KEY,
    RANDOM_INDEX,
    AHPResult,
    consistency_ratio,
    priorities,
    random_index,
    rank,
    saaty_pairwise,
)

__all__ = [
    "CR_THRESHOLD",
    "CRITERIA_KEY",
    "RANDOM_INDEX",
    "AHPResult",
    "consistency_ratio",
    "priorities",
    "random_index",
    "rank",
    "saaty_pairwise",
]

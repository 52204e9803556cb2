"""Human intent recognition ``H_a``: AHP over learned reward weights (paper section 5.4)."""

from irl.hir import ahp
from irl.hir.ahp import *  # noqa: F403  (the AHP functions are the package's API)

__all__ = list(ahp.__all__)

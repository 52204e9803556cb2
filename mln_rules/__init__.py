"""The Markov Logic Network rules in pracmln's ``.mln`` syntax.

``action.mln`` and ``affordance.mln`` are the hand-written templates (formula structure) over
SCAE's qualitative relations, which every world with relations shares (a world may bring its
own in its ``rules/``); the learned weights are each world's, in ``service/worlds/<world>/rules/``
(``*.learned.mln``, written by ``affirl learn-mln``).
"""

from pathlib import Path

RULES_DIR = Path(__file__).resolve().parent

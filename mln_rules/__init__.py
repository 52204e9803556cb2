"""The Markov Logic Network rules in pracmln's ``.mln`` syntax.

``action.mln`` and ``affordance.mln`` are the hand-written templates (formula structure);
``*.learned.mln`` are the same formulas with the weights pracmln learned from the labelled
segments of the bundled CAD-120 sample (``affirl learn-mln``).
"""

from pathlib import Path

RULES_DIR = Path(__file__).resolve().parent

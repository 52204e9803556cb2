"""Tests of the pracmln adapter (service.advisor.mln.pracmln_adapter): pracmln imports without
tkinter and prints nothing."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
from test_mln_inference import TOY, TOY_EVIDENCE
from test_mln_weight_learning import TEMPLATE, synthetic_databases

from service.advisor.mln.inference import MLNEngine
from service.advisor.mln.weight_learning import learn_weights

# pracmln calls pyparsing's deprecated camelCase API; pytest re-enables those warnings per test.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning:pracmln")


def test_pracmln_imports_without_tkinter() -> None:
    code = (
        "import sys; sys.modules['tkinter'] = None\n"  # makes `import tkinter` fail
        "from service.advisor.mln.inference import MLNEngine\n"
        "e = MLNEngine('t = {C}\\np(t)\\n1.0 p(x)\\n')\n"
        "print(round(e.infer([], ['p']).marginals['p(C)'], 4))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.strip() == f"{math.exp(1) / (1 + math.exp(1)):.4f}"


def test_pracmln_is_silent(capfd: pytest.CaptureFixture[str]) -> None:
    MLNEngine(TOY, max_enumeration_worlds=4, mcsat_max_steps=20).infer(TOY_EVIDENCE, ["does"])
    learn_weights(TEMPLATE, synthetic_databases(), {"obj": ["O1", "O2"]})
    captured = capfd.readouterr()
    assert captured.out == ""
    assert captured.err == ""

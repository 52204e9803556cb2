"""Tests of the compiled network (service.advisor.mln.compiled_network): exact marginals as
pracmln's EnumerationAsk gives them, and pracmln's answer where the compilation stops."""

from __future__ import annotations

import pytest
from test_mln_inference import TWO_ATOMS

from service.advisor.mln import compiled_network, pracmln_adapter
from service.advisor.mln.inference import MLNEngine

# pracmln calls pyparsing's deprecated camelCase API; pytest re-enables those warnings per test.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning:pracmln")

# Conjunctions only, so the engine answers exactly from the network ground once
# (CompiledNetwork); a mutex evidence predicate (its blocks stay open) and one no formula uses.
CONJUNCTIONS = """
action = {Reaching, Moving, Placing}
obj = {O1, O2}
side = {Left, Right}
touch(obj)
light(obj)
unused(obj)
does(action!)
grasped(obj)
hand(obj, side!)
1.5 touch(x) ^ light(x) ^ does(Moving)
0.8 touch(x) ^ grasped(x)
-0.7 grasped(x) ^ does(Placing)
0.4 does(Reaching)
0.9 hand(x, Left) ^ !light(x) ^ does(Reaching)
-1.1 !touch(x) ^ grasped(x)
"""


@pytest.mark.parametrize(
    ("evidence", "queries", "domains"),
    [
        ([], ["does", "grasped"], None),
        (["touch(O1)", "light(O1)"], ["does", "grasped"], None),
        (["touch(O1)", "!does(Placing)", "grasped(O2)"], ["does", "grasped"], None),
        (["does(Moving)", "!grasped(O1)"], ["does", "grasped"], None),
        (["hand(O1,Left)", "unused(O2)", "touch(O2)"], ["does"], None),
        (["touch(O1)"], ["does(Moving)", "grasped(O2)"], None),
        (["touch(O3)", "hand(O3,Right)"], ["grasped", "does"], {"obj": ["O3"]}),
    ],
)
def test_compiled_enumeration_gives_pracmln_s_marginals(
    monkeypatch, evidence, queries, domains
) -> None:
    expected = MLNEngine(CONJUNCTIONS, compiled=False).infer(evidence, queries, domains)

    def not_called(*args, **kwargs):
        raise AssertionError("the compiled network should have answered")

    monkeypatch.setattr(pracmln_adapter, "EnumerationAsk", not_called)
    got = MLNEngine(CONJUNCTIONS).infer(evidence, queries, domains)
    assert got.method == expected.method == "enumeration"
    assert got.n_worlds == expected.n_worlds
    assert got.marginals.keys() == expected.marginals.keys()
    assert got.marginals == pytest.approx(expected.marginals, abs=1e-12)


def test_networks_the_compilation_does_not_cover_are_answered_by_pracmln(monkeypatch) -> None:
    # TWO_ATOMS has an implication: pracmln's EnumerationAsk answers (hand-checked above)
    compiled, plain = MLNEngine(TWO_ATOMS), MLNEngine(TWO_ATOMS, compiled=False)
    assert (
        compiled.infer(["r(C)"], ["p", "q"]).marginals
        == plain.infer(["r(C)"], ["p", "q"]).marginals
    )
    # so does pracmln when the worlds x ground formulas are too many to evaluate at once
    expected = MLNEngine(CONJUNCTIONS, compiled=False).infer([], ["does", "grasped"])
    monkeypatch.setattr(compiled_network, "COMPILED_MAX_CELLS", 1)
    calls = []
    real = pracmln_adapter.EnumerationAsk
    monkeypatch.setattr(
        pracmln_adapter, "EnumerationAsk", lambda *a, **k: calls.append(1) or real(*a, **k)
    )
    got = MLNEngine(CONJUNCTIONS).infer([], ["does", "grasped"])
    assert calls and got.marginals == expected.marginals

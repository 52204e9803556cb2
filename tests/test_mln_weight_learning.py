"""Tests of weight learning (service.advisor.mln.weight_learning) on toy MLNs written here."""

from __future__ import annotations

import re

import pytest

from service.advisor.mln import pracmln_adapter
from service.advisor.mln.inference import MLNEngine
from service.advisor.mln.model import MLNInputError
from service.advisor.mln.weight_learning import learn_weights

# pracmln calls pyparsing's deprecated camelCase API; pytest re-enables those warnings per test.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning:pracmln")

TEMPLATE = """
action = {Reaching, Moving, Placing}
touch(obj)
light(obj)
does(action!)
? touch(x) ^ light(x) => does(Moving)
0 touch(x) => does(Placing)
"""


def synthetic_databases() -> list[list[str]]:
    """Light touched objects get moved in 10 of 12 examples; nothing is ever placed."""
    dbs = []
    for i in range(12):
        action = "Moving" if i % 6 else "Reaching"
        dbs.append(["touch(O1)", "light(O1)", "touch(O2)", f"does({action})"])
    return dbs


def learned_weights(text: str) -> dict[str, float]:
    weights = {}
    for line in text.splitlines():
        m = re.match(r"^\s*(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)\s+(.+)$", line)
        if m:
            weights[m.group(2).strip()] = float(m.group(1))
    return weights


def test_learned_weights_move_in_the_right_direction_and_load_back() -> None:
    domains = {"obj": ["O1", "O2"]}
    text = learn_weights(TEMPLATE, synthetic_databases(), domains, method="BPLL")
    assert text.startswith("//")
    assert "BPLL" in text.splitlines()[0] and "databases=12" in text.splitlines()[0]
    weights = learned_weights(text)
    holds = next(w for f, w in weights.items() if "does(Moving)" in f)
    violated = next(w for f, w in weights.items() if "does(Placing)" in f)
    assert holds > 0 > violated
    assert text == learn_weights(TEMPLATE, synthetic_databases(), domains, method="BPLL")

    engine = MLNEngine(text)
    marginals = engine.infer(["touch(O1)", "light(O1)"], ["does"], {"obj": ["O1"]}).marginals
    assert marginals["does(Moving)"] > marginals["does(Placing)"]


REPEATING_TEMPLATE = """
action = {Reaching, Moving, Placing}
touch(obj)
light(obj)
does(action!)
0 touch(x) ^ light(x) ^ does(+a)
0 touch(x) ^ does(+a)
0 does(+a)
"""


def repeating_databases() -> list[list[str]]:
    """Five kinds of example, repeated unevenly (as qualitative abstraction repeats them)."""
    kinds = [
        ["touch(O1)", "light(O1)", "does(Moving)"],
        ["touch(O1)", "does(Placing)"],
        ["touch(O2)", "light(O2)", "does(Moving)"],
        ["light(O1)", "does(Reaching)"],
        ["touch(O1)", "light(O1)", "does(Reaching)"],
    ]
    return [kinds[k] for k in (0, 0, 0, 1, 2, 0, 3, 3, 4, 1, 0, 2)]


@pytest.mark.parametrize(
    ("method", "opts"),
    [
        ("BPLL", {}),
        ("DBPLL_CG", {"qpreds": ["does"]}),
        ("LL", {}),
    ],
)
def test_counted_learning_learns_what_pracmln_learns_from_every_database(
    method: str, opts: dict
) -> None:
    domains = {"obj": ["O1", "O2"]}
    dbs = repeating_databases()
    counted = learn_weights(
        REPEATING_TEMPLATE, dbs, domains, method=method, prior_stdev=2.0, **opts
    )
    naive = learn_weights(
        REPEATING_TEMPLATE, dbs, domains, method=method, prior_stdev=2.0, naive=True, **opts
    )
    assert "databases=12 (5 distinct)" in counted.splitlines()[0]
    assert counted.splitlines()[1:] == naive.splitlines()[1:]
    weights = learned_weights(counted)
    assert len(weights) == 3 * 3 and len(set(weights.values())) > 3


def test_discriminative_statistics_come_from_the_network_ground_once(monkeypatch) -> None:
    domains = {"obj": ["O1", "O2"]}
    naive = learn_weights(
        REPEATING_TEMPLATE,
        repeating_databases(),
        domains,
        method="DBPLL_CG",
        qpreds=["does"],
        prior_stdev=2.0,
        naive=True,
    )

    def not_called(self):
        raise AssertionError("pracmln's per-database grounding should not run")

    monkeypatch.setattr(pracmln_adapter.MultipleDatabaseLearner, "_prepare", not_called)
    counted = learn_weights(
        REPEATING_TEMPLATE,
        repeating_databases(),
        domains,
        method="DBPLL_CG",
        qpreds=["does"],
        prior_stdev=2.0,
    )
    assert counted.splitlines()[1:] == naive.splitlines()[1:]


def test_learning_methods_and_input_checks() -> None:
    domains = {"obj": ["O1", "O2"]}
    dbs = synthetic_databases()
    d = learned_weights(learn_weights(TEMPLATE, dbs, domains, method="DBPLL_CG", qpreds=["does"]))
    assert next(w for f, w in d.items() if "does(Moving)" in f) > 0
    with pytest.raises(MLNInputError, match="qpreds"):
        learn_weights(TEMPLATE, dbs, domains, method="DBPLL_CG")
    with pytest.raises(MLNInputError, match="not supported"):
        learn_weights(TEMPLATE, dbs, domains, method="CLL")
    with pytest.raises(MLNInputError, match="database 1.*touch\\(O7\\)"):
        learn_weights(TEMPLATE, [dbs[0], ["touch(O7)"]], domains)
    with pytest.raises(MLNInputError, match="true literals only"):
        learn_weights(TEMPLATE, [["!touch(O1)"]], domains)

"""Tests of the pracmln adapter on toy MLNs written here (no project files)."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import threading
import time

import pytest

from service.advisor import compiled_network, pracmln_quirks
from service.advisor.mln_engine import InferenceResult, InferenceTimeout, MLNEngine
from service.advisor.mln_learning import learn_weights
from service.advisor.mln_model import MLNInputError

# Two ground atoms, p(C) and q(C). r(C) is never queried: closed world makes it false unless
# the evidence says otherwise, so the third formula only matters when r(C) is given.
# pracmln calls pyparsing's deprecated camelCase API; pytest re-enables those warnings per test.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning:pracmln")

TWO_ATOMS = """
t = {C}
p(t)
q(t)
r(t)
1.0 p(x)
2.0 p(x) => q(x)
3.0 r(x) ^ q(x)
"""

# A mutex query predicate, a binary one and an evidence-only one.
TOY = """
action = {Reaching, Moving, Placing}
obj = {O1, O2}
touch(obj)
light(obj)
does(action!)
grasped(obj)
1.5 touch(x) ^ light(x) => does(Moving)
0.8 touch(x) => grasped(x)
-0.7 grasped(x) ^ does(Placing)
0.4 does(Reaching)
"""
TOY_EVIDENCE = ["touch(O1)", "light(O1)"]
TOY_QUERIES = ["does", "grasped"]


def two_atom_marginals(extra_q: float = 0.0) -> tuple[float, float]:
    """P(p), P(q) of TWO_ATOMS by hand: sum exp(sum of weights of true formulas) per world.

    extra_q is the weight that becomes active when q holds (3.0 once r(C) is evidence).
    """
    worlds = {}
    for p in (0, 1):
        for q in (0, 1):
            s = 1.0 * p + 2.0 * (not p or q) + extra_q * q
            worlds[p, q] = math.exp(s)
    z = sum(worlds.values())
    p_p = (worlds[1, 0] + worlds[1, 1]) / z
    p_q = (worlds[0, 1] + worlds[1, 1]) / z
    return p_p, p_q


# --------------------------------------------------------------------------------------------
# exact inference
# --------------------------------------------------------------------------------------------


def test_enumeration_matches_hand_computed_marginals() -> None:
    engine = MLNEngine(TWO_ATOMS)
    result = engine.infer([], ["p", "q"])
    p_p, p_q = two_atom_marginals()
    assert isinstance(result, InferenceResult)
    assert result.method == "enumeration"
    assert result.cached is False
    assert result.n_worlds == 4
    assert set(result.marginals) == {"p(C)", "q(C)"}
    assert result.marginals["p(C)"] == pytest.approx(p_p, abs=1e-9)
    assert result.marginals["q(C)"] == pytest.approx(p_q, abs=1e-9)
    assert all(type(v) is float for v in result.marginals.values())


def test_closed_world_for_unmentioned_evidence_predicates() -> None:
    engine = MLNEngine(TWO_ATOMS)
    # r(C) unmentioned -> false -> "3.0 r(x) ^ q(x)" never fires (open world would change q).
    unmentioned = engine.infer([], ["p", "q"]).marginals
    assert unmentioned["q(C)"] == pytest.approx(two_atom_marginals()[1], abs=1e-9)
    negated = engine.infer(["!r(C)"], ["p", "q"]).marginals
    assert negated == pytest.approx(unmentioned, abs=1e-12)
    given = engine.infer(["r(C)"], ["p", "q"]).marginals
    p_p, p_q = two_atom_marginals(extra_q=3.0)
    assert given["p(C)"] == pytest.approx(p_p, abs=1e-9)
    assert given["q(C)"] == pytest.approx(p_q, abs=1e-9)
    # The same holds for a predicate that is simply not queried: p(C) is false when only q is
    # asked for, so "2.0 p(x) => q(x)" holds either way and q is a fair coin.
    assert engine.infer([], ["q"]).marginals["q(C)"] == pytest.approx(0.5, abs=1e-9)


def test_ground_atom_queries_and_per_query_domains() -> None:
    engine = MLNEngine(TOY)
    full = engine.infer(TOY_EVIDENCE, TOY_QUERIES).marginals
    part = engine.infer(TOY_EVIDENCE, ["does(Moving)", "grasped(O2)"]).marginals
    assert set(part) == {"does(Moving)", "grasped(O2)"}
    assert part["does(Moving)"] == pytest.approx(full["does(Moving)"], abs=1e-9)
    assert sum(v for k, v in full.items() if k.startswith("does(")) == pytest.approx(1.0)
    # A third object exists only for this query.
    more = engine.infer(TOY_EVIDENCE + ["touch(O3)"], ["grasped"], {"obj": ["O3"]}).marginals
    assert set(more) == {"grasped(O1)", "grasped(O2)", "grasped(O3)"}
    assert more["grasped(O3)"] == pytest.approx(more["grasped(O1)"], abs=0.2)


def test_plan_counts_worlds_of_the_query_network() -> None:
    engine = MLNEngine(TOY)
    # does: one block of 3; grasped: 2 free binary atoms.
    assert engine.plan(TOY_EVIDENCE, TOY_QUERIES) == ("enumeration", 3 * 2**2)
    assert engine.plan(TOY_EVIDENCE + ["!does(Placing)", "grasped(O1)"], TOY_QUERIES) == (
        "enumeration",
        2 * 2,
    )
    assert engine.plan([], ["does"], {"obj": [f"X{i}" for i in range(5)]}) == ("enumeration", 3)
    small = MLNEngine(TOY, max_enumeration_worlds=8)
    assert small.plan(TOY_EVIDENCE, TOY_QUERIES) == ("mc-sat", 12)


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

    monkeypatch.setattr(pracmln_quirks, "EnumerationAsk", not_called)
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
    real = pracmln_quirks.EnumerationAsk
    monkeypatch.setattr(
        pracmln_quirks, "EnumerationAsk", lambda *a, **k: calls.append(1) or real(*a, **k)
    )
    got = MLNEngine(CONJUNCTIONS).infer([], ["does", "grasped"])
    assert calls and got.marginals == expected.marginals


# --------------------------------------------------------------------------------------------
# cache
# --------------------------------------------------------------------------------------------


def test_cache_hits_for_same_evidence_in_any_order() -> None:
    engine = MLNEngine(TOY)
    first = engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    second = engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    assert first.cached is False and second.cached is True
    assert second.marginals == first.marginals
    assert second.method == first.method
    # Reordered, duplicated, spaced evidence and reordered queries: the same request.
    shuffled = engine.infer(["light( O1 )", "touch(O1)", "touch(O1)"], list(reversed(TOY_QUERIES)))
    assert shuffled.cached is True
    assert shuffled.marginals == first.marginals
    info = engine.cache_info()
    assert (info.hits, info.misses, info.size) == (2, 1, 1)
    # A different request misses; mutating a returned dict does not corrupt the cache.
    engine.infer(["touch(O1)"], TOY_QUERIES).marginals.clear()
    assert engine.cache_info().misses == 2
    assert engine.infer(["touch(O1)"], TOY_QUERIES).marginals


def test_a_request_repeated_as_sent_skips_canonicalisation(monkeypatch) -> None:
    engine = MLNEngine(TOY)
    calls = []
    canonicalize = engine.model.canonicalize
    monkeypatch.setattr(
        engine.model, "canonicalize", lambda *a: calls.append(a) or canonicalize(*a)
    )
    first = engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    again = engine.infer(list(TOY_EVIDENCE), list(TOY_QUERIES))
    assert len(calls) == 1 and again.cached and again.marginals == first.marginals
    engine.infer(list(reversed(TOY_EVIDENCE)), TOY_QUERIES)  # another form: validated once
    assert len(calls) == 2
    for _ in range(2):  # a bad request is never remembered: refused every time
        with pytest.raises(MLNInputError):
            engine.infer(["touch(O1"], TOY_QUERIES)
    engine.cache_clear()
    assert engine.infer(TOY_EVIDENCE, TOY_QUERIES).cached is False


def test_naive_pracmln_query_answers_the_same_question() -> None:
    exact = MLNEngine(TOY).infer(TOY_EVIDENCE, TOY_QUERIES).marginals
    naive = MLNEngine(TOY).naive_infer(TOY_EVIDENCE, TOY_QUERIES)
    assert set(naive) == set(exact)
    for atom, p in exact.items():
        assert naive[atom] == pytest.approx(p, abs=0.1), atom


def test_cache_is_lru_bounded() -> None:
    engine = MLNEngine(TOY, cache_size=2)
    for ev in (["touch(O1)"], ["touch(O2)"], ["light(O1)"]):
        engine.infer(ev, ["does"])
    assert engine.cache_info().size == 2
    assert engine.infer(["touch(O1)"], ["does"]).cached is False  # evicted first


def test_concurrent_queries_agree_with_sequential() -> None:
    engine = MLNEngine(TOY)
    requests = [["touch(O1)"], ["light(O2)", "touch(O2)"], TOY_EVIDENCE, []]
    expected = [MLNEngine(TOY).infer(ev, TOY_QUERIES).marginals for ev in requests]
    results: dict[int, dict[str, float]] = {}

    def run(i: int) -> None:
        results[i] = engine.infer(requests[i % len(requests)], TOY_QUERIES).marginals

    threads = [threading.Thread(target=run, args=(i,)) for i in range(12)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, marginals in results.items():
        assert marginals == pytest.approx(expected[i % len(requests)], abs=1e-12)


# --------------------------------------------------------------------------------------------
# MC-SAT
# --------------------------------------------------------------------------------------------


def test_mcsat_above_the_enumeration_limit_is_close_to_exact() -> None:
    exact = MLNEngine(TOY).infer(TOY_EVIDENCE, TOY_QUERIES)
    approx_engine = MLNEngine(TOY, max_enumeration_worlds=4, mcsat_max_steps=1000, seed=3)
    approx = approx_engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    assert exact.method == "enumeration"
    assert approx.method == "mc-sat"
    assert approx.n_worlds == exact.n_worlds == 12
    assert set(approx.marginals) == set(exact.marginals)
    for atom, p in exact.marginals.items():
        assert approx.marginals[atom] == pytest.approx(p, abs=0.1), atom


def test_mcsat_is_deterministic_for_a_seed() -> None:
    runs = []
    for _ in range(2):
        engine = MLNEngine(TOY, max_enumeration_worlds=4, mcsat_max_steps=200, seed=11)
        runs.append(engine.infer(TOY_EVIDENCE, TOY_QUERIES).marginals)
    assert runs[0] == runs[1]


def test_default_mcsat_budget_stays_well_under_a_second_on_a_small_network() -> None:
    engine = MLNEngine(TOY, max_enumeration_worlds=4)
    result = engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    assert result.method == "mc-sat"
    assert result.seconds < 1.0


# --------------------------------------------------------------------------------------------
# time limit
# --------------------------------------------------------------------------------------------


def test_timeout_returns_control_at_the_limit_and_frees_the_engine() -> None:
    engine = MLNEngine(TOY, max_enumeration_worlds=1, mcsat_max_steps=10**7, time_limit_s=0.3)
    start = time.perf_counter()
    with pytest.raises(InferenceTimeout) as excinfo:
        engine.infer(TOY_EVIDENCE, TOY_QUERIES)
    elapsed = time.perf_counter() - start
    # the limit was honoured, not the 10**7 MC-SAT steps (which take minutes) run out
    assert elapsed < 30
    message = str(excinfo.value)
    assert "0.3 s" in message and "mc-sat" in message and "12 possible worlds" in message
    assert "time_limit_s" in message
    assert excinfo.value.method == "mc-sat" and excinfo.value.n_worlds == 12
    assert engine.cache_info().size == 0
    # The abandoned run stops at its next checkpoint and releases pracmln for the next query.
    fresh = MLNEngine(TOY, time_limit_s=5.0)
    assert fresh.infer(TOY_EVIDENCE, TOY_QUERIES).method == "enumeration"


# --------------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("literal", "reason"),
    [
        ("touch(O1", "malformed"),
        ("touch O1", "malformed"),
        ("tuoch(O1)", "unknown predicate"),
        ("touch(O1,O2)", "argument"),
        ("touch(x)", "variable"),
        ("touch(O9)", "not in domain"),
        ("does(Flying)", "not in domain"),
        ("touch()", "argument"),
    ],
)
def test_malformed_evidence_names_the_literal(literal: str, reason: str) -> None:
    engine = MLNEngine(TOY)
    with pytest.raises(MLNInputError) as excinfo:
        engine.infer(["light(O1)", literal], ["does"])
    assert literal in str(excinfo.value)
    assert reason in str(excinfo.value)
    assert isinstance(excinfo.value, ValueError)


@pytest.mark.parametrize(
    ("evidence", "queries", "domains", "reason"),
    [
        ([], ["flies"], None, "unknown predicate"),
        ([], ["!does(Moving)"], None, "negated"),
        ([], ["does(Moving"], None, "malformed"),
        ([], [], None, "at least one query"),
        (["touch(O1)", "!touch(O1)"], ["does"], None, "contradicts"),
        (["does(Moving)", "does(Placing)"], ["grasped"], None, "mutex"),
        (["!does(Moving)", "!does(Placing)", "!does(Reaching)"], ["grasped"], None, "mutex"),
        ([], ["does"], {"colour": ["Red"]}, "unknown domain"),
        ([], ["does"], {"obj": ["o3"]}, "not a valid constant"),
    ],
)
def test_bad_queries_and_domains(
    evidence: list[str], queries: list[str], domains: dict | None, reason: str
) -> None:
    with pytest.raises(MLNInputError, match=reason):
        MLNEngine(TOY).infer(evidence, queries, domains)


@pytest.mark.parametrize("max_worlds", [4096, 1])
def test_evidence_violating_a_hard_formula(max_worlds: int) -> None:
    text = "o = {A, B}\ng(o)\nh(o)\ng(x) => h(x).\n0.5 h(x)\n"
    engine = MLNEngine(text, max_enumeration_worlds=max_worlds, mcsat_max_steps=50)
    assert engine.infer(["g(A)"], ["h"]).marginals["h(A)"] == pytest.approx(1.0)
    with pytest.raises(MLNInputError, match="hard formula"):
        engine.infer(["g(A)", "!h(A)"], ["h"])


def test_bad_mln_text_is_an_input_error() -> None:
    with pytest.raises(MLNInputError, match="cannot parse"):
        MLNEngine("p(t)\n1.0 p(x) ^^ p(y)\n")


def test_from_file(tmp_path) -> None:
    path = tmp_path / "toy.mln"
    path.write_text(TWO_ATOMS, encoding="utf-8")
    engine = MLNEngine.from_file(path, cache_size=8)
    marginals = engine.infer([], ["p", "q"]).marginals
    assert marginals["p(C)"] == pytest.approx(two_atom_marginals()[0], abs=1e-9)
    with pytest.raises(MLNInputError, match="cannot read"):
        MLNEngine.from_file(tmp_path / "missing.mln")


# --------------------------------------------------------------------------------------------
# learning
# --------------------------------------------------------------------------------------------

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

    monkeypatch.setattr(pracmln_quirks.MultipleDatabaseLearner, "_prepare", not_called)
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


# --------------------------------------------------------------------------------------------
# pracmln compatibility layer
# --------------------------------------------------------------------------------------------


def test_pracmln_imports_without_tkinter() -> None:
    code = (
        "import sys; sys.modules['tkinter'] = None\n"  # makes `import tkinter` fail
        "from service.advisor.mln_engine import MLNEngine\n"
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

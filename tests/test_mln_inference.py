"""Tests of MLN inference (service.advisor.mln.inference) on toy MLNs written here (no project
files)."""

from __future__ import annotations

import math
import threading
import time

import pytest

from service.advisor.mln.inference import InferenceResult, InferenceTimeout, MLNEngine
from service.advisor.mln.model import MLNInputError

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

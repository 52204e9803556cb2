"""Markov-logic inference and weight learning for the Advisor, on top of pracmln.

This is the adapter the rest of the project uses; it never exposes pracmln objects, only
strings, floats and the small result types below. pracmln itself is reached only through
:mod:`service.advisor.pracmln_compat`, which holds every workaround for pracmln 1.2.4.

Semantics, in the terms of a query:

* **evidence** - ground literals, ``"handRel(O1,Touch)"`` or ``"!light(O2)"``. Every atom of a
  non-query predicate that the evidence does not mention is *false* (closed world; pracmln's
  own default is open world, which would sum over all unmentioned atoms). Mutex blocks
  (``pred(x, y!)``) of non-query predicates are the exception: "all false" is not a value of
  a block, so an unmentioned block stays open and is summed over.
* **queries** - predicate names (all their ground atoms are returned) or ground atoms. Atoms
  of a query predicate are unknown unless the evidence fixes them.
* **domains** - extra constants per domain for this query (the objects of a scene differ per
  query). A constant in evidence or queries must belong to the MLN's declared domain of its
  argument or to `domains`: a misspelt constant is an error, not a new object.

Exact inference, by enumerating the worlds, is used when the ground network has at most
``max_enumeration_worlds`` possible worlds, bounded MC-SAT otherwise. The enumeration runs
over the network pracmln grounds once per domain set (``CompiledNetwork``, vectorised), or is
pracmln's ``EnumerationAsk`` for networks that are not conjunctions of literals. Results are
cached by a canonical form of the request, and every query runs under a wall-clock limit.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import re
import threading
import time
from collections import Counter, OrderedDict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any, Literal, NamedTuple

from service.advisor import pracmln_compat as pc
from service.errors import InferenceTimeout

__all__ = [
    "CacheInfo",
    "InferenceResult",
    "InferenceTimeout",
    "MLNEngine",
    "MLNInputError",
    "Method",
    "learn_weights",
    "LEARNING_METHODS",
]

Method = Literal["enumeration", "mc-sat"]

#: Learning methods that work with pracmln 1.2.4 on Python 3.11 (CLL/DCLL crash on a
#: ``None`` truth value during grounding). The ``D*`` ones are discriminative and need
#: ``qpreds=[...]``.
LEARNING_METHODS: tuple[str, ...] = ("BPLL", "BPLL_CG", "DBPLL_CG", "DPLL", "LL")
_DISCRIMINATIVE = {"DBPLL_CG", "DPLL"}
# Distinct domain sets kept materialised per engine (a scene's objects rarely change).
_MATERIALIZED_CACHE_SIZE = 16

_LITERAL_RE = re.compile(r"^\s*(!?)\s*([A-Za-z0-9_'\-]+)\s*\((.*)\)\s*$")
_PREDNAME_RE = re.compile(r"^[A-Za-z0-9_'\-]+$")
_CONSTANT_RE = re.compile(r"""^(?:[A-Za-z0-9_'\-]+|"[^"]+")$""")
# A formula line whose weight is the learning placeholder "?" (pracmln cannot evaluate "?").
_PLACEHOLDER_RE = re.compile(r"^(\s*)\?(?=\s)", re.MULTILINE)


class MLNInputError(ValueError):
    """Evidence, queries, domains or an MLN text that cannot be used; the message says why."""


@dataclass(frozen=True)
class InferenceResult:
    """Marginal probabilities of the query atoms.

    `seconds` is the wall time of this call (a cache lookup for a cached result).
    """

    marginals: dict[str, float]
    method: Method
    seconds: float
    cached: bool
    n_worlds: int = 0


class CacheInfo(NamedTuple):
    hits: int
    misses: int
    size: int
    maxsize: int


@dataclass(frozen=True)
class _Pred:
    name: str
    argdoms: tuple[str, ...]
    mutex: int | None  # index of the ``!``/``?`` argument
    soft: bool  # ``?``: the block may also be all false

    @property
    def arity(self) -> int:
        return len(self.argdoms)


@dataclass(frozen=True)
class _Request:
    """A validated query in canonical form; `key` is what the cache is keyed by."""

    evidence: tuple[tuple[str, bool], ...]  # (atom, truth), sorted by atom
    queries: tuple[str, ...]  # sorted; predicate names or ground atoms
    extra_domains: tuple[tuple[str, tuple[str, ...]], ...]  # only values new to the MLN
    # Derived data, not part of the identity of the request.
    query_preds: frozenset[str] = field(compare=False)
    query_atoms: frozenset[str] = field(compare=False)  # requested ground atoms
    atom_args: Mapping[str, tuple[str, tuple[str, ...]]] = field(compare=False, repr=False)

    @property
    def key(self) -> tuple[Any, ...]:
        return (self.evidence, self.queries, self.extra_domains)


def _parse_mln(text: str, grammar: str, logic: str, searchpath: str) -> Any:
    """Parse MLN text with pracmln; its diagnostics (stderr traceback) go into the error."""
    from pracmln.mln.base import parse_mln

    err = io.StringIO()
    try:
        # Only around parsing (engine construction, rare): pracmln writes the failing line and
        # a traceback straight to sys.stderr, which is more useful inside the exception.
        with contextlib.redirect_stderr(err):
            return parse_mln(text, searchpaths=[searchpath], grammar=grammar, logic=logic)
    except Exception as exc:
        detail = err.getvalue().strip().splitlines()
        first = next((ln for ln in detail if ln.startswith("Error processing line")), "")
        message = " ".join(f"cannot parse the MLN: {exc} {first}".split())
        raise MLNInputError(message) from exc


class _Model:
    """What the engine knows about an MLN's declarations, for validation and world counting."""

    def __init__(self, mln: Any, grammar: str) -> None:
        self.mln = mln
        self.grammar = grammar
        self.preds: dict[str, _Pred] = {}
        for p in mln.iterpreds():
            mutex = getattr(p, "mutex", None)
            soft = type(p).__name__ == "SoftFunctionalPredicate"
            self.preds[p.name] = _Pred(p.name, tuple(p.argdoms), mutex, soft)
        self.domains: dict[str, tuple[str, ...]] = {
            d: tuple(vals) for d, vals in mln.domains.items()
        }
        self.domain_names = set(self.domains) | {d for p in self.preds.values() for d in p.argdoms}
        # pracmln's materialize() drops predicates no formula mentions; querying one fails.
        used: set[str] = set()
        for f in mln.formulas:
            used.update(f.prednames())
        self.used_preds = frozenset(used)

    def is_variable(self, token: str) -> bool:
        if self.grammar == "PRACGrammar":
            return token.startswith("?") or token.startswith("+?")
        return token[:1].islower() or token.startswith("+")


def _database(mln: Any, extra_domains: tuple[tuple[str, tuple[str, ...]], ...],
              evidence: Iterable[tuple[str, bool]] = ()) -> Any:
    """A pracmln database of ``mln`` with these extra domain values and evidence. Built on the
    parsed MLN, not a materialised one: materialize() drops predicates that no formula uses,
    and evidence on them must still be accepted."""
    db = pc.Database(mln)
    for dom, values in extra_domains:
        db.domain({dom: list(values)})
    for atom, truth in evidence:
        db.add(atom, 1 if truth else 0)
    return db


class _Materialized:
    """The MLN materialised over the domains of an empty database, its weights' snapshot,
    and, ground on first use, its network compiled for exact queries (caller holds
    PRACMLN_LOCK)."""

    def __init__(self, mln: Any, domains: Any) -> None:
        self.mln = mln.materialize(domains)
        self.weights = list(self.mln.weights)
        self._domains = domains

    @cached_property
    def network(self) -> pc.CompiledNetwork | None:
        return pc.CompiledNetwork.ground(self.mln, self._domains)


class MLNEngine:
    """Inference over one MLN: exact when small enough, bounded MC-SAT otherwise, cached.

    Thread-safe: any number of threads may call :meth:`infer`; pracmln itself runs one query
    at a time (process-wide lock), and the time limit includes waiting for that lock.
    """

    def __init__(
        self,
        text: str | os.PathLike[str],
        *,
        max_enumeration_worlds: int = 4096,
        mcsat_max_steps: int = 400,
        time_limit_s: float | None = 10.0,
        cache_size: int = 4096,
        seed: int = 0,
        compiled: bool = True,
        grammar: str = "StandardGrammar",
        logic: str = "FirstOrderLogic",
        searchpath: str | os.PathLike[str] = ".",
    ) -> None:
        """Parse `text` (MLN source; a path object is read as a file).

        `mcsat_max_steps` bounds MC-SAT. Measured with the default 400: ~0.06 s on a toy of
        ~10 ground formulas, ~0.13 s on a 1728-world network of ~40 ground formulas, but
        1.5-2 s on a 4320-world network of ~1500; the largest marginal error against exact
        inference was ~0.05-0.09 on the toys (it shrinks roughly with the square root of the
        steps). `time_limit_s=None` disables the limit. `searchpath` resolves ``#include``.
        `compiled` answers exact queries from the network grounded once per domain set
        (:class:`pracmln_compat.CompiledNetwork`, the same marginals); False runs pracmln's
        ``EnumerationAsk`` for each.
        """
        if isinstance(text, os.PathLike):
            path = Path(text)
            text = path.read_text(encoding="utf-8")
            searchpath = path.parent
        if max_enumeration_worlds < 1 or mcsat_max_steps < 1 or cache_size < 0:
            raise ValueError("max_enumeration_worlds and mcsat_max_steps must be >= 1, "
                             "cache_size >= 0")
        if time_limit_s is not None and time_limit_s <= 0:
            raise ValueError("time_limit_s must be positive (or None for no limit)")
        self.max_enumeration_worlds = int(max_enumeration_worlds)
        self.mcsat_max_steps = int(mcsat_max_steps)
        self.time_limit_s = time_limit_s
        self.cache_size = int(cache_size)
        self.seed = int(seed)
        self.compiled = bool(compiled)
        self.text = text
        with pc.PRACMLN_LOCK:
            mln = _parse_mln(text, grammar, logic, str(searchpath))
        self._model = _Model(mln, grammar)
        self._cache: OrderedDict[tuple[Any, ...], InferenceResult] = OrderedDict()
        self._canonical_keys: OrderedDict[tuple[Any, ...], tuple[Any, ...]] = OrderedDict()
        self._cache_lock = threading.Lock()
        # Guarded by PRACMLN_LOCK, like everything that touches pracmln objects.
        self._materialized_cache: OrderedDict[Any, _Materialized] = OrderedDict()
        self._hits = 0
        self._misses = 0

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], **opts: Any) -> MLNEngine:
        """Load an ``.mln`` file; ``#include`` paths resolve relative to its directory."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise MLNInputError(f"cannot read MLN file {p}: {exc}") from exc
        opts.setdefault("searchpath", p.parent)
        return cls(text, **opts)

    # ----------------------------------------------------------------------------------------
    # public API
    # ----------------------------------------------------------------------------------------

    @property
    def predicates(self) -> dict[str, tuple[str, ...]]:
        """Declared predicates and their argument domains (mutex argument marked ``!``/``?``)."""
        out: dict[str, tuple[str, ...]] = {}
        for p in self._model.preds.values():
            out[p.name] = tuple(
                d + ("?" if p.soft else "!") if i == p.mutex else d
                for i, d in enumerate(p.argdoms)
            )
        return out

    @property
    def domains(self) -> dict[str, tuple[str, ...]]:
        """Domain values declared in (or implied by constants of) the MLN."""
        return dict(self._model.domains)

    def plan(
        self,
        evidence: Iterable[str],
        queries: Sequence[str],
        domains: Mapping[str, Sequence[str]] | None = None,
    ) -> tuple[Method, int]:
        """Which method :meth:`infer` would use, and the number of possible worlds.

        Counted without grounding: for each query predicate and each non-query mutex
        predicate, the product over mutex blocks of the values the evidence leaves open,
        times 2 per binary query atom the evidence does not fix.
        """
        req = self._canonicalize(evidence, queries, domains)
        n = self._count_worlds(req)
        return self._method_for(n), n

    def infer(
        self,
        evidence: Iterable[str],
        queries: Sequence[str],
        domains: Mapping[str, Sequence[str]] | None = None,
    ) -> InferenceResult:
        """Marginal probability of every query atom given the evidence.

        Raises :class:`MLNInputError` for bad input and :class:`InferenceTimeout` if the query
        takes longer than ``time_limit_s``.
        """
        start = time.perf_counter()
        evidence, queries = tuple(evidence), tuple(queries)
        # Validating and canonicalising the literals costs more than a cache hit, and the same
        # request as sent repeats as often as its canonical form: look that up first.
        raw = (evidence, queries,
               tuple((d, tuple(v)) for d, v in sorted((domains or {}).items())))
        with self._cache_lock:
            key = self._canonical_keys.get(raw)
        req = None if key is not None else self._canonicalize(evidence, queries, domains)
        hit = self._cache_get(key if req is None else req.key)
        if hit is not None:
            if req is not None:
                self._remember_key(raw, req.key)
            return replace(
                hit, marginals=dict(hit.marginals), cached=True,
                seconds=time.perf_counter() - start,
            )
        req = req or self._canonicalize(evidence, queries, domains)
        n_worlds = self._count_worlds(req)
        method = self._method_for(n_worlds)
        marginals = self._run_with_limit(req, method, n_worlds, start)
        result = InferenceResult(
            marginals=marginals, method=method, seconds=time.perf_counter() - start,
            cached=False, n_worlds=n_worlds,
        )
        self._cache_put(req.key, result)
        self._remember_key(raw, req.key)
        return replace(result, marginals=dict(marginals))

    def naive_infer(
        self,
        evidence: Iterable[str],
        queries: Sequence[str],
        domains: Mapping[str, Sequence[str]] | None = None,
    ) -> dict[str, float]:
        """The same query the way pracmln's documentation runs one, for benchmarks: a fresh
        ``MLNQuery`` with its default MC-SAT (500 steps) every call; no planning between
        enumeration and sampling, no materialised-MLN reuse, no cache, no time limit."""
        req = self._canonicalize(evidence, queries, domains)
        with pc.PRACMLN_LOCK:
            db = _database(self._model.mln, req.extra_domains, req.evidence)
            pc.seed(self.seed)
            query = pc.MLNQuery(mln=self._model.mln, db=db, method="MC-SAT",
                                queries=list(req.queries), cw=True, multicore=False,
                                verbose=False)
            results = query.run().results
        return {str(atom): float(p) for atom, p in sorted(results.items())
                if atom.split("(", 1)[0] in req.queries or atom in req.query_atoms}

    def cache_info(self) -> CacheInfo:
        with self._cache_lock:
            return CacheInfo(self._hits, self._misses, len(self._cache), self.cache_size)

    def cache_clear(self) -> None:
        with self._cache_lock:
            self._cache.clear()
            self._canonical_keys.clear()
            self._hits = self._misses = 0

    # ----------------------------------------------------------------------------------------
    # validation and canonical form
    # ----------------------------------------------------------------------------------------

    def _parse_ground(
        self, literal: str, allowed: Mapping[str, set[str]], *, negation_ok: bool
    ) -> tuple[bool, str, tuple[str, ...]]:
        """Parse and check one ground literal; returns (truth, predicate, args)."""
        if not isinstance(literal, str):
            raise MLNInputError(f"literal {literal!r}: expected a string")
        m = _LITERAL_RE.match(literal)
        if not m:
            raise MLNInputError(
                f"literal {literal!r}: malformed, expected 'pred(A,B)' or '!pred(A,B)'"
            )
        neg, name, argstr = m.groups()
        if neg and not negation_ok:
            raise MLNInputError(f"query {literal!r}: queries are atoms, not negated literals")
        pred = self._model.preds.get(name)
        if pred is None:
            raise MLNInputError(
                f"literal {literal!r}: unknown predicate {name!r} "
                f"(declared: {', '.join(sorted(self._model.preds))})"
            )
        args = tuple(a.strip() for a in argstr.split(",")) if argstr.strip() else ()
        if len(args) != pred.arity:
            raise MLNInputError(
                f"literal {literal!r}: {name} takes {pred.arity} argument(s), got {len(args)}"
            )
        for arg, dom in zip(args, pred.argdoms, strict=True):
            if not arg or not _CONSTANT_RE.match(arg):
                raise MLNInputError(f"literal {literal!r}: malformed argument {arg!r}")
            if self._model.is_variable(arg):
                rule = (
                    "constants must not start with '?'"
                    if self._model.grammar == "PRACGrammar"
                    else "constants start with an uppercase letter or a digit"
                )
                raise MLNInputError(
                    f"literal {literal!r}: {arg!r} is a variable; evidence and query atoms "
                    f"must be ground ({rule})"
                )
            if arg not in allowed.get(dom, ()):
                raise MLNInputError(
                    f"literal {literal!r}: constant {arg!r} is not in domain {dom!r} "
                    "(declare it in the MLN or pass it in domains=)"
                )
        return not neg, name, args

    def _check_domains(
        self, domains: Mapping[str, Sequence[str]] | None
    ) -> tuple[dict[str, set[str]], dict[str, tuple[str, ...]]]:
        """(constants allowed per domain, values new to the MLN per domain)."""
        model = self._model
        allowed: dict[str, set[str]] = {d: set(v) for d, v in model.domains.items()}
        extra: dict[str, tuple[str, ...]] = {}
        for dom, values in (domains or {}).items():
            if dom not in model.domain_names:
                raise MLNInputError(
                    f"domains: unknown domain {dom!r} "
                    f"(known: {', '.join(sorted(model.domain_names))})"
                )
            if isinstance(values, str):
                values = [values]
            new = set()
            for v in values:
                if not isinstance(v, str) or not _CONSTANT_RE.match(v) or model.is_variable(v):
                    raise MLNInputError(f"domains[{dom!r}]: {v!r} is not a valid constant")
                if v not in allowed.get(dom, ()):
                    new.add(v)
            allowed.setdefault(dom, set()).update(new)
            if new:
                extra[dom] = tuple(sorted(new))
        return allowed, extra

    def _check_evidence(
        self, evidence: Iterable[str], allowed: Mapping[str, set[str]]
    ) -> tuple[dict[str, bool], dict[str, tuple[str, tuple[str, ...]]]]:
        """(atom -> truth, atom -> (predicate, args)); duplicates collapse, conflicts raise."""
        if isinstance(evidence, str):
            evidence = [evidence]
        truths: dict[str, bool] = {}
        atom_args: dict[str, tuple[str, tuple[str, ...]]] = {}
        for lit in evidence:
            truth, name, args = self._parse_ground(lit, allowed, negation_ok=True)
            atom = f"{name}({','.join(args)})"
            if truths.get(atom, truth) != truth:
                raise MLNInputError(f"literal {lit!r}: contradicts other evidence on {atom}")
            truths[atom] = truth
            atom_args[atom] = (name, args)
        return truths, atom_args

    def _canonicalize(
        self,
        evidence: Iterable[str],
        queries: Sequence[str],
        domains: Mapping[str, Sequence[str]] | None,
    ) -> _Request:
        model = self._model
        allowed, extra = self._check_domains(domains)
        truths, atom_args = self._check_evidence(evidence, allowed)

        if isinstance(queries, str):
            queries = [queries]
        qset: set[str] = set()
        qpreds: set[str] = set()
        qatoms: set[str] = set()
        for q in queries:
            if isinstance(q, str) and _PREDNAME_RE.match(q.strip()):
                name = q.strip()
                if name not in model.preds:
                    raise MLNInputError(
                        f"query {q!r}: unknown predicate "
                        f"(declared: {', '.join(sorted(model.preds))})"
                    )
                qset.add(name)
            else:
                _, name, args = self._parse_ground(q, allowed, negation_ok=False)
                atom = f"{name}({','.join(args)})"
                qset.add(atom)
                qatoms.add(atom)
            if name not in model.used_preds:
                raise MLNInputError(
                    f"query {q!r}: predicate {name!r} occurs in no formula, so the MLN says "
                    "nothing about it (pracmln drops it)"
                )
            empty = [d for d in model.preds[name].argdoms if not allowed.get(d)]
            if empty:
                raise MLNInputError(
                    f"query {q!r}: domain(s) {', '.join(empty)} have no values; pass them in "
                    "domains="
                )
            qpreds.add(name)
        if not qset:
            raise MLNInputError("queries: at least one query is needed")

        req = _Request(
            evidence=tuple(sorted(truths.items())),
            queries=tuple(sorted(qset)),
            extra_domains=tuple(sorted(extra.items())),
            query_preds=frozenset(qpreds),
            query_atoms=frozenset(qatoms),
            atom_args=atom_args,
        )
        self._check_blocks(req)
        return req

    def _blocks(self, req: _Request) -> dict[tuple[str, tuple[str, ...]], list[tuple[str, bool]]]:
        """Evidence by mutex block: (pred, args with '_' at the mutex) -> [(value, truth)]."""
        blocks: dict[tuple[str, tuple[str, ...]], list[tuple[str, bool]]] = {}
        for atom, truth in req.evidence:
            name, args = req.atom_args[atom]
            pred = self._model.preds[name]
            if pred.mutex is None:
                continue
            key = (name, tuple("_" if i == pred.mutex else a for i, a in enumerate(args)))
            blocks.setdefault(key, []).append((args[pred.mutex], truth))
        return blocks

    def _check_blocks(self, req: _Request) -> None:
        full = self._full_domains(req)
        for (name, args), entries in self._blocks(req).items():
            pred = self._model.preds[name]
            atom = f"{name}({','.join(args)})"
            true = sorted(v for v, t in entries if t)
            if len(true) > 1:
                atoms = [
                    f"{name}({','.join(v if i == pred.mutex else a for i, a in enumerate(args))})"
                    for v in true
                ]
                raise MLNInputError(
                    f"evidence: {' and '.join(atoms)} are both true, but {name} is mutex in "
                    f"that argument (at most one value of {atom} can hold)"
                )
            n_false = sum(1 for _, t in entries if not t)
            if not pred.soft and not true and n_false >= full[pred.argdoms[pred.mutex]]:
                raise MLNInputError(
                    f"evidence: every value of the mutex block {atom} is false; one must be true"
                )

    def _full_domains(self, req: _Request) -> dict[str, int]:
        sizes = {d: len(v) for d, v in self._model.domains.items()}
        for d, vals in req.extra_domains:
            sizes[d] = sizes.get(d, 0) + len(vals)
        return sizes

    # ----------------------------------------------------------------------------------------
    # planning
    # ----------------------------------------------------------------------------------------

    def _count_worlds(self, req: _Request) -> int:
        """Possible worlds pracmln enumerates for this request (exact integer).

        Mirrors pracmln with ``cw=True``: atoms of non-query binary predicates are fixed
        (given or false); atoms of query predicates are free unless given; mutex blocks are
        free (minus values given false) unless a value is given true, for non-query mutex
        predicates too, since the closed-world assumption skips them. Predicates no formula
        uses are dropped by pracmln and do not count.
        """
        sizes = self._full_domains(req)
        blocks = self._blocks(req)
        given: dict[str, int] = {}
        for atom, _ in req.evidence:
            name = req.atom_args[atom][0]
            given[name] = given.get(name, 0) + 1
        worlds = 1
        for pred in self._model.preds.values():
            if pred.name not in self._model.used_preds:
                continue
            if pred.mutex is None and pred.name not in req.query_preds:
                continue
            n_atoms = math.prod(sizes.get(d, 0) for d in pred.argdoms)
            if n_atoms == 0:
                continue
            if pred.mutex is None:
                worlds *= 2 ** (n_atoms - given.get(pred.name, 0))
                continue
            n_values = sizes.get(pred.argdoms[pred.mutex], 0)
            n_blocks = n_atoms // n_values
            open_size = n_values + (1 if pred.soft else 0)
            seen = 0
            for (name, _), entries in blocks.items():
                if name != pred.name:
                    continue
                seen += 1
                if any(t for _, t in entries):
                    continue
                worlds *= open_size - sum(1 for _, t in entries if not t)
            worlds *= open_size ** (n_blocks - seen)
        return worlds

    def _method_for(self, n_worlds: int) -> Method:
        return "enumeration" if n_worlds <= self.max_enumeration_worlds else "mc-sat"

    # ----------------------------------------------------------------------------------------
    # running pracmln
    # ----------------------------------------------------------------------------------------

    def _run_with_limit(
        self, req: _Request, method: Method, n_worlds: int, start: float
    ) -> dict[str, float]:
        """Run the query in a worker thread so the caller gets control back at the limit.

        On timeout the worker's cancellation event is set; pracmln then raises
        QueryCancelled at its next checkpoint (per enumerated world, ground formula, MC-SAT
        step or WalkSAT flip; typically well under a millisecond), the worker discards its
        state and releases the pracmln lock. The worker is a daemon thread, so even a
        computation stuck between checkpoints cannot block interpreter exit.

        Why not a forked process: a fork costs ~2.6 ms here (vs ~0.04 ms for a thread), would
        lose the materialisation cache built in the child, and forking a multi-threaded
        server process (the API runs under uvicorn) risks deadlocks on locks held by other
        threads at fork time.
        """
        limit = self.time_limit_s
        deadline = None if limit is None else start + limit
        remaining = None if deadline is None else max(0.0, deadline - time.perf_counter())
        if not pc.PRACMLN_LOCK.acquire(timeout=-1 if remaining is None else remaining):
            raise InferenceTimeout(limit or 0.0, method, n_worlds, waited_for_lock=True)
        cancel = threading.Event()
        box: dict[str, Any] = {}

        def work() -> None:
            try:
                with pc.cancellation(cancel):
                    box["result"] = self._run_pracmln(req, method)
            except pc.QueryCancelled:
                box["cancelled"] = True
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
                box["error"] = exc
            finally:
                pc.PRACMLN_LOCK.release()

        worker = threading.Thread(target=work, name="mln-query", daemon=True)
        worker.start()
        if deadline is not None:
            worker.join(max(0.0, deadline - time.perf_counter()))
        else:
            worker.join()
        if worker.is_alive():
            cancel.set()
            raise InferenceTimeout(limit or 0.0, method, n_worlds, waited_for_lock=False)
        if "error" in box:
            error = box["error"]
            if isinstance(error, pc.SatisfiabilityException):
                raise MLNInputError(
                    f"evidence contradicts the MLN's hard formulas: {error}"
                ) from error
            raise error
        return box["result"]

    def _run_pracmln(self, req: _Request, method: Method) -> dict[str, float]:
        """One inference on pracmln's network (compiled when exact and possible); caller holds
        PRACMLN_LOCK."""
        materialized = self._materialized(req.extra_domains)
        if method == "enumeration" and self.compiled and materialized.network is not None:
            answer = materialized.network.marginals(
                req.evidence, req.query_preds,
                lambda atom: atom.split("(", 1)[0] in req.queries or atom in req.query_atoms)
            if answer is not None:
                return dict(sorted(answer.items()))
        db = _database(self._model.mln, req.extra_domains, req.evidence)
        # Seeded before grounding too: pracmln shuffles formulas into batches when grounding.
        pc.seed(self.seed)
        mrf = materialized.mln.ground(db)
        pc.checkpoint()
        queries = list(req.queries)
        if method == "enumeration":
            inference = pc.EnumerationAsk(mrf, queries, cw=True, multicore=False, verbose=False)
        else:
            inference = pc.MCSAT(
                mrf, queries, cw=True, multicore=False, verbose=False,
                maxsteps=self.mcsat_max_steps, chains=1, rndseed=self.seed,
            )
            pc.check_hard_constraints(inference.mrf)
        results = inference.run().results
        marginals: dict[str, float] = {}
        for atom, p in results.items():
            name = atom.split("(", 1)[0]
            if name in req.queries or atom in req.query_atoms:
                marginals[str(atom)] = float(p)
        return dict(sorted(marginals.items()))

    def _materialized(self, extra_domains: tuple[tuple[str, tuple[str, ...]], ...]
                      ) -> _Materialized:
        """The MLN materialised for these domains (caller holds PRACMLN_LOCK).

        Materialising (copying the MLN and expanding formula templates) costs about a third
        of a small query and depends only on the domains, since every evidence constant is
        already in the MLN's domains or in `extra_domains`. pracmln changes weights in place
        while it runs (MC-SAT negates negative ones and restores them only on success), so
        the weights are reset from a snapshot before every use.
        """
        entry = self._materialized_cache.get(extra_domains)
        if entry is None:
            entry = _Materialized(self._model.mln, _database(self._model.mln, extra_domains))
            self._materialized_cache[extra_domains] = entry
            while len(self._materialized_cache) > _MATERIALIZED_CACHE_SIZE:
                self._materialized_cache.popitem(last=False)
        else:
            self._materialized_cache.move_to_end(extra_domains)
        entry.mln.weights = list(entry.weights)
        return entry

    # ----------------------------------------------------------------------------------------
    # cache
    # ----------------------------------------------------------------------------------------

    def _cache_get(self, key: tuple[Any, ...]) -> InferenceResult | None:
        with self._cache_lock:
            result = self._cache.get(key)
            if result is None:
                self._misses += 1
                return None
            self._cache.move_to_end(key)
            self._hits += 1
            return result

    def _remember_key(self, raw: tuple[Any, ...], key: tuple[Any, ...]) -> None:
        if self.cache_size == 0:
            return
        with self._cache_lock:
            self._canonical_keys[raw] = key
            while len(self._canonical_keys) > self.cache_size:
                self._canonical_keys.popitem(last=False)

    def _cache_put(self, key: tuple[Any, ...], result: InferenceResult) -> None:
        if self.cache_size == 0:
            return
        with self._cache_lock:
            self._cache[key] = result
            self._cache.move_to_end(key)
            while len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)


# --------------------------------------------------------------------------------------------
# weight learning
# --------------------------------------------------------------------------------------------


def _read_template(template: str | os.PathLike[str]) -> tuple[str, str]:
    """(text, search path). Path objects and one-line strings ending in ``.mln`` are files."""
    if isinstance(template, os.PathLike) or (
        isinstance(template, str) and "\n" not in template and template.strip().endswith(".mln")
    ):
        p = Path(template)
        try:
            return p.read_text(encoding="utf-8"), str(p.parent)
        except OSError as exc:
            raise MLNInputError(f"cannot read MLN template {p}: {exc}") from exc
    return str(template), "."


def learn_weights(
    template: str | os.PathLike[str],
    databases: Sequence[Iterable[str]],
    domains: Mapping[str, Sequence[str]] | None = None,
    method: str = "BPLL",
    *,
    grammar: str = "StandardGrammar",
    logic: str = "FirstOrderLogic",
    seed: int = 0,
    naive: bool = False,
    **opts: Any,
) -> str:
    """Learn the weights of `template`'s formulas from training databases.

    Each database is the list of *true* ground literals of one training example (query
    predicates included); everything else is false (closed world). Literals are checked like
    evidence: a constant must be in the template's domain or in `domains` (used for every
    database). Soft formulas get learned weights; their weight in the template (``0``, a
    number, or the placeholder ``?``) is ignored unless ``use_init_weights=True``. Hard
    formulas (ending in ``.``) and ``#fixweight`` formulas are kept.

    `method` is one of :data:`LEARNING_METHODS`; discriminative ones (``DBPLL_CG``, ``DPLL``)
    need ``qpreds=[...]``. Other `opts` go to pracmln's learner (e.g. ``prior_stdev=2.0`` for
    a Gaussian prior, which keeps weights finite when a formula holds in every database;
    ``maxiter``; ``gtol``). Deterministic for a given `seed`. Equal databases are grounded
    once and counted (the same objective); ``naive=True`` learns the way pracmln's
    documentation does, ``MLN.learn`` over every database, for benchmarks and tests.

    Returns pracmln ``.mln`` text, with a header comment, that :class:`MLNEngine` loads.
    """
    method_id = method.upper().replace("-", "_")
    if method_id not in LEARNING_METHODS:
        raise MLNInputError(
            f"learning method {method!r} is not supported (use one of "
            f"{', '.join(LEARNING_METHODS)}; CLL/DCLL crash in pracmln 1.2.4)"
        )
    if method_id in _DISCRIMINATIVE and not opts.get("qpreds"):
        raise MLNInputError(f"learning method {method_id} is discriminative: pass qpreds=[...]")
    databases = [list(db) if not isinstance(db, str) else [db] for db in databases]
    if not databases:
        raise MLNInputError("learn_weights: at least one training database is needed")
    text, searchpath = _read_template(template)
    text = _PLACEHOLDER_RE.sub(r"\g<1>0", text)

    # The engine's validator checks the literals; its MLN is also the one we learn on.
    engine = MLNEngine(text, grammar=grammar, logic=logic, searchpath=searchpath, cache_size=0)
    model = engine._model
    allowed, _ = engine._check_domains(domains)
    checked: list[list[str]] = []
    for i, lits in enumerate(databases):
        try:
            truths, _ = engine._check_evidence(lits, allowed)
        except MLNInputError as exc:
            raise MLNInputError(f"database {i}: {exc}") from exc
        if not all(truths.values()):
            raise MLNInputError(
                f"database {i}: lists true literals only (closed world); found a negated one"
            )
        checked.append(sorted(truths))
    for p in opts.get("qpreds", []):
        if p not in model.preds:
            raise MLNInputError(f"qpreds: unknown predicate {p!r}")

    params = {"multicore": False, "verbose": False, **opts}
    extra = {d: list(v) for d, v in (domains or {}).items()}
    # Qualitative abstraction makes training databases repeat: each distinct one is grounded
    # once and counted as often as it occurs (the same objective, see pracmln_compat).
    distinct = Counter(map(tuple, checked))
    groups = [(lits, 1) for lits in checked] if naive else list(distinct.items())
    with pc.PRACMLN_LOCK:
        dbs = []
        for lits, _ in groups:
            db = pc.Database(model.mln)
            if extra:
                db.domain(extra)
            for atom in lits:
                db.add(atom, 1)
            dbs.append(db)
        pc.seed(seed)
        try:
            method_class = pc.LearningMethods.clazz(method_id)
            learned = (model.mln.learn(dbs, method_class, **params) if naive else
                       pc.learn_counted(model.mln, dbs, [n for _, n in groups], method_class,
                                        **params))
        except pc.QueryCancelled:
            raise
        except Exception as exc:
            raise MLNInputError(f"pracmln {method_id} learning failed: {exc}") from exc
        buf = io.StringIO()
        learned.write(buf, color=False)
    body = buf.getvalue()
    # materialize() drops predicates no formula mentions; keep their declarations so that
    # evidence written for the template still loads.
    missing = [p for p in model.preds.values() if p.name not in learned.prednames]
    if missing:
        decls = "\n".join(f"{n}({','.join(a)})" for n, a in
                          ((p.name, engine.predicates[p.name]) for p in missing))
        body = body.replace("// formulas\n", f"{decls}\n\n// formulas\n", 1)
    body = re.sub(r"\n{3,}", "\n\n", body)
    header = (
        f"// Learned by service.advisor.mln_engine.learn_weights: method={method_id}, "
        f"databases={len(checked)} ({len(distinct)} distinct), pracmln {pc.PRACMLN_VERSION}, "
        f"seed={seed}\n"
    )
    return header + body

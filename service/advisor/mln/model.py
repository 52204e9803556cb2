"""An MLN as the engine and the learner see it: parsed, its declarations, canonical requests.

:class:`MLNModel` parses MLN text with pracmln and keeps what its declarations say
(predicates, their argument domains and mutex arguments, domain values, the predicates some
formula uses). It checks evidence, queries and extra domain values against them, brings a
request into the canonical form the engine's cache is keyed by (:class:`Request`), counts the
possible worlds of a request without grounding, and builds pracmln databases.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from service.advisor.mln import pracmln_adapter as pq

__all__ = ["ExtraDomains", "MLNInputError", "MLNModel", "Predicate", "Request"]

_LITERAL_RE = re.compile(r"^\s*(!?)\s*([A-Za-z0-9_'\-]+)\s*\((.*)\)\s*$")
_PREDNAME_RE = re.compile(r"^[A-Za-z0-9_'\-]+$")
_CONSTANT_RE = re.compile(r"""^(?:[A-Za-z0-9_'\-]+|"[^"]+")$""")

ExtraDomains = tuple[tuple[str, tuple[str, ...]], ...]


class MLNInputError(ValueError):
    """Evidence, queries, domains or an MLN text that cannot be used; the message says why."""


@dataclass(frozen=True)
class Predicate:
    name: str
    argdoms: tuple[str, ...]
    mutex: int | None  # index of the ``!``/``?`` argument
    soft: bool  # ``?``: the block may also be all false

    @property
    def arity(self) -> int:
        return len(self.argdoms)


@dataclass(frozen=True)
class Request:
    """A validated query in canonical form; `key` is what the cache is keyed by."""

    evidence: tuple[tuple[str, bool], ...]  # (atom, truth), sorted by atom
    queries: tuple[str, ...]  # sorted; predicate names or ground atoms
    extra_domains: ExtraDomains  # only values new to the MLN
    # Derived data, not part of the identity of the request.
    query_preds: frozenset[str] = field(compare=False)
    query_atoms: frozenset[str] = field(compare=False)  # requested ground atoms
    atom_args: Mapping[str, tuple[str, tuple[str, ...]]] = field(compare=False, repr=False)

    @property
    def key(self) -> tuple[Any, ...]:
        return (self.evidence, self.queries, self.extra_domains)

    def wants(self, atom: str) -> bool:
        """Whether the ground `atom` is asked for (its predicate or the atom itself)."""
        return atom.split("(", 1)[0] in self.queries or atom in self.query_atoms


def _parse_mln(text: str, grammar: str, logic: str, searchpath: str) -> Any:
    """Parse MLN text with pracmln; its diagnostics (stderr traceback) go into the error."""
    err = io.StringIO()
    try:
        # Only around parsing (engine construction, rare): pracmln writes the failing line and
        # a traceback straight to sys.stderr, which is more useful inside the exception.
        with contextlib.redirect_stderr(err):
            return pq.parse_mln(text, searchpaths=[searchpath], grammar=grammar, logic=logic)
    except Exception as exc:
        detail = err.getvalue().strip().splitlines()
        first = next((ln for ln in detail if ln.startswith("Error processing line")), "")
        message = " ".join(f"cannot parse the MLN: {exc} {first}".split())
        raise MLNInputError(message) from exc


class MLNModel:
    """What the engine knows about an MLN's declarations, for validation and world counting.

    `mln` is the parsed pracmln ``MLN`` (not materialised)."""

    def __init__(self, mln: Any, grammar: str) -> None:
        self.mln = mln
        self.grammar = grammar
        self.preds: dict[str, Predicate] = {}
        for p in mln.iterpreds():
            mutex = getattr(p, "mutex", None)
            soft = type(p).__name__ == "SoftFunctionalPredicate"
            self.preds[p.name] = Predicate(p.name, tuple(p.argdoms), mutex, soft)
        self.domains: dict[str, tuple[str, ...]] = {
            d: tuple(vals) for d, vals in mln.domains.items()
        }
        self.domain_names = set(self.domains) | {d for p in self.preds.values() for d in p.argdoms}
        # pracmln's materialize() drops predicates no formula mentions; querying one fails.
        used: set[str] = set()
        for f in mln.formulas:
            used.update(f.prednames())
        self.used_preds = frozenset(used)

    @classmethod
    def parse(
        cls, text: str, grammar: str, logic: str, searchpath: str | os.PathLike[str]
    ) -> MLNModel:
        """Parse MLN `text` (``#include`` resolves against `searchpath`)."""
        with pq.PRACMLN_LOCK:
            mln = _parse_mln(text, grammar, logic, str(searchpath))
        return cls(mln, grammar)

    def is_variable(self, token: str) -> bool:
        if self.grammar == "PRACGrammar":
            return token.startswith("?") or token.startswith("+?")
        return token[:1].islower() or token.startswith("+")

    @property
    def predicates(self) -> dict[str, tuple[str, ...]]:
        """Declared predicates and their argument domains (mutex argument marked ``!``/``?``)."""
        out: dict[str, tuple[str, ...]] = {}
        for p in self.preds.values():
            out[p.name] = tuple(
                d + ("?" if p.soft else "!") if i == p.mutex else d for i, d in enumerate(p.argdoms)
            )
        return out

    def database(
        self, extra_domains: ExtraDomains, evidence: Iterable[tuple[str, bool]] = ()
    ) -> Any:
        """A pracmln database with these extra domain values and evidence (caller holds
        PRACMLN_LOCK). Built on the parsed MLN, not a materialised one: materialize() drops
        predicates that no formula uses, and evidence on them must still be accepted."""
        db = pq.Database(self.mln)
        for dom, values in extra_domains:
            db.domain({dom: list(values)})
        for atom, truth in evidence:
            db.add(atom, 1 if truth else 0)
        return db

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
        pred = self.preds.get(name)
        if pred is None:
            raise MLNInputError(
                f"literal {literal!r}: unknown predicate {name!r} "
                f"(declared: {', '.join(sorted(self.preds))})"
            )
        args = tuple(a.strip() for a in argstr.split(",")) if argstr.strip() else ()
        if len(args) != pred.arity:
            raise MLNInputError(
                f"literal {literal!r}: {name} takes {pred.arity} argument(s), got {len(args)}"
            )
        for arg, dom in zip(args, pred.argdoms, strict=True):
            if not arg or not _CONSTANT_RE.match(arg):
                raise MLNInputError(f"literal {literal!r}: malformed argument {arg!r}")
            if self.is_variable(arg):
                rule = (
                    "constants must not start with '?'"
                    if self.grammar == "PRACGrammar"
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

    def check_domains(
        self, domains: Mapping[str, Sequence[str]] | None
    ) -> tuple[dict[str, set[str]], dict[str, tuple[str, ...]]]:
        """(constants allowed per domain, values new to the MLN per domain)."""
        allowed: dict[str, set[str]] = {d: set(v) for d, v in self.domains.items()}
        extra: dict[str, tuple[str, ...]] = {}
        for dom, values in (domains or {}).items():
            if dom not in self.domain_names:
                raise MLNInputError(
                    f"domains: unknown domain {dom!r} "
                    f"(known: {', '.join(sorted(self.domain_names))})"
                )
            if isinstance(values, str):
                values = [values]
            new = set()
            for v in values:
                if not isinstance(v, str) or not _CONSTANT_RE.match(v) or self.is_variable(v):
                    raise MLNInputError(f"domains[{dom!r}]: {v!r} is not a valid constant")
                if v not in allowed.get(dom, ()):
                    new.add(v)
            allowed.setdefault(dom, set()).update(new)
            if new:
                extra[dom] = tuple(sorted(new))
        return allowed, extra

    def check_evidence(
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

    def canonicalize(
        self,
        evidence: Iterable[str],
        queries: Sequence[str],
        domains: Mapping[str, Sequence[str]] | None,
    ) -> Request:
        """The request checked against the declarations, in canonical form."""
        allowed, extra = self.check_domains(domains)
        truths, atom_args = self.check_evidence(evidence, allowed)

        if isinstance(queries, str):
            queries = [queries]
        qset: set[str] = set()
        qpreds: set[str] = set()
        qatoms: set[str] = set()
        for q in queries:
            if isinstance(q, str) and _PREDNAME_RE.match(q.strip()):
                name = q.strip()
                if name not in self.preds:
                    raise MLNInputError(
                        f"query {q!r}: unknown predicate "
                        f"(declared: {', '.join(sorted(self.preds))})"
                    )
                qset.add(name)
            else:
                _, name, args = self._parse_ground(q, allowed, negation_ok=False)
                atom = f"{name}({','.join(args)})"
                qset.add(atom)
                qatoms.add(atom)
            if name not in self.used_preds:
                raise MLNInputError(
                    f"query {q!r}: predicate {name!r} occurs in no formula, so the MLN says "
                    "nothing about it (pracmln drops it)"
                )
            empty = [d for d in self.preds[name].argdoms if not allowed.get(d)]
            if empty:
                raise MLNInputError(
                    f"query {q!r}: domain(s) {', '.join(empty)} have no values; pass them in "
                    "domains="
                )
            qpreds.add(name)
        if not qset:
            raise MLNInputError("queries: at least one query is needed")

        req = Request(
            evidence=tuple(sorted(truths.items())),
            queries=tuple(sorted(qset)),
            extra_domains=tuple(sorted(extra.items())),
            query_preds=frozenset(qpreds),
            query_atoms=frozenset(qatoms),
            atom_args=atom_args,
        )
        self._check_blocks(req)
        return req

    def _blocks(self, req: Request) -> dict[tuple[str, tuple[str, ...]], list[tuple[str, bool]]]:
        """Evidence by mutex block: (pred, args with '_' at the mutex) -> [(value, truth)]."""
        blocks: dict[tuple[str, tuple[str, ...]], list[tuple[str, bool]]] = {}
        for atom, truth in req.evidence:
            name, args = req.atom_args[atom]
            pred = self.preds[name]
            if pred.mutex is None:
                continue
            key = (name, tuple("_" if i == pred.mutex else a for i, a in enumerate(args)))
            blocks.setdefault(key, []).append((args[pred.mutex], truth))
        return blocks

    def _check_blocks(self, req: Request) -> None:
        full = self._full_domains(req)
        for (name, args), entries in self._blocks(req).items():
            pred = self.preds[name]
            assert pred.mutex is not None  # _blocks has the blocks of mutex predicates only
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

    def _full_domains(self, req: Request) -> dict[str, int]:
        sizes = {d: len(v) for d, v in self.domains.items()}
        for d, vals in req.extra_domains:
            sizes[d] = sizes.get(d, 0) + len(vals)
        return sizes

    # ----------------------------------------------------------------------------------------
    # world counting
    # ----------------------------------------------------------------------------------------

    def count_worlds(self, req: Request) -> int:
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
        for pred in self.preds.values():
            if pred.name not in self.used_preds:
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

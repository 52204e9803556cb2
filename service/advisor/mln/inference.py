"""Markov-logic inference for the Advisor, on top of pracmln, with a cache and time limits.

This is the adapter the rest of the project queries; it never exposes pracmln objects, only
strings, floats and the small result types below. pracmln itself is reached only through
:mod:`service.advisor.mln.pracmln_adapter`, which holds every workaround for pracmln 1.2.4; the
MLN's declarations and the canonical form of a request are :mod:`service.advisor.mln.model`'s,
and weight learning is :mod:`service.advisor.mln.weight_learning`'s.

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
pracmln's ``EnumerationAsk`` for networks that are not conjunctions of literals. The MLN is
materialised once per domain set (:class:`MaterializedCache`). Results are cached by a
canonical form of the request, and every query runs under a wall-clock limit.
"""

from __future__ import annotations

import os
import threading
import time
from collections import OrderedDict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path
from typing import Any, Literal, NamedTuple

from service.advisor.mln import pracmln_adapter as pq
from service.advisor.mln.compiled_network import CompiledNetwork
from service.advisor.mln.model import ExtraDomains, MLNInputError, MLNModel, Request
from service.errors import InferenceTimeout

__all__ = [
    "CacheInfo",
    "InferenceResult",
    "InferenceTimeout",
    "MLNEngine",
    "Method",
]

Method = Literal["enumeration", "mc-sat"]

# Distinct domain sets kept materialised per engine (a scene's objects rarely change).
_MATERIALIZED_CACHE_SIZE = 16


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


class _ResultCache:
    """Results by canonical request, and the canonical key of each request as sent; both
    least-recently-used, at most `size` entries (0: nothing kept). Thread-safe."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._results: OrderedDict[tuple[Any, ...], InferenceResult] = OrderedDict()
        self._keys: OrderedDict[tuple[Any, ...], tuple[Any, ...]] = OrderedDict()
        self._lock = threading.Lock()
        self._hits = 0
        self._misses = 0

    def key_of(self, raw: tuple[Any, ...]) -> tuple[Any, ...] | None:
        with self._lock:
            return self._keys.get(raw)

    def get(self, key: tuple[Any, ...]) -> InferenceResult | None:
        with self._lock:
            result = self._results.get(key)
            if result is None:
                self._misses += 1
                return None
            self._results.move_to_end(key)
            self._hits += 1
            return result

    def remember_key(self, raw: tuple[Any, ...], key: tuple[Any, ...]) -> None:
        self._put(self._keys, raw, key)

    def put(self, key: tuple[Any, ...], result: InferenceResult) -> None:
        self._put(self._results, key, result)

    def _put(
        self, entries: OrderedDict[tuple[Any, ...], Any], key: tuple[Any, ...], value: Any
    ) -> None:
        if self.size == 0:
            return
        with self._lock:
            entries[key] = value
            entries.move_to_end(key)
            while len(entries) > self.size:
                entries.popitem(last=False)

    def info(self) -> CacheInfo:
        with self._lock:
            return CacheInfo(self._hits, self._misses, len(self._results), self.size)

    def clear(self) -> None:
        with self._lock:
            self._results.clear()
            self._keys.clear()
            self._hits = self._misses = 0


# --------------------------------------------------------------------------------------------
# materialised networks
# --------------------------------------------------------------------------------------------


class Materialized:
    """The MLN materialised over the domains of an empty database, its weights' snapshot,
    and, ground on first use, its network compiled for exact queries (caller holds
    PRACMLN_LOCK)."""

    def __init__(self, mln: Any, domains: Any) -> None:
        self.mln = mln.materialize(domains)
        self.weights = list(self.mln.weights)
        self._domains = domains

    @cached_property
    def network(self) -> CompiledNetwork | None:
        return CompiledNetwork.ground(self.mln, self._domains)


class MaterializedCache:
    """The model's MLN materialised per domain set, the most recently used ones kept.

    Materialising (copying the MLN and expanding formula templates) depends only on the
    domains, since every evidence constant is already in the MLN's domains or in the extra
    domains. pracmln changes weights in place while it runs (MC-SAT negates negative ones and
    restores them only on success), so the weights are reset from a snapshot before every use.
    Guarded by PRACMLN_LOCK, like everything that touches pracmln objects.
    """

    def __init__(self, model: MLNModel, size: int = _MATERIALIZED_CACHE_SIZE) -> None:
        self._model = model
        self._size = size
        self._entries: OrderedDict[ExtraDomains, Materialized] = OrderedDict()

    def get(self, extra_domains: ExtraDomains) -> Materialized:
        """The MLN materialised for these domains (caller holds PRACMLN_LOCK)."""
        entry = self._entries.get(extra_domains)
        if entry is None:
            entry = Materialized(self._model.mln, self._model.database(extra_domains))
            self._entries[extra_domains] = entry
            while len(self._entries) > self._size:
                self._entries.popitem(last=False)
        else:
            self._entries.move_to_end(extra_domains)
        entry.mln.weights = list(entry.weights)
        return entry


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

        `mcsat_max_steps` bounds MC-SAT (its marginals' error shrinks roughly with the square
        root of the steps). `time_limit_s=None` disables the limit. `searchpath` resolves
        ``#include``. `compiled` answers exact queries from the network grounded once per
        domain set (:class:`~service.advisor.mln.compiled_network.CompiledNetwork`, the same
        marginals); False runs pracmln's ``EnumerationAsk`` for each.
        """
        if isinstance(text, os.PathLike):
            path = Path(text)
            text = path.read_text(encoding="utf-8")
            searchpath = path.parent
        if max_enumeration_worlds < 1 or mcsat_max_steps < 1 or cache_size < 0:
            raise ValueError(
                "max_enumeration_worlds and mcsat_max_steps must be >= 1, cache_size >= 0"
            )
        if time_limit_s is not None and time_limit_s <= 0:
            raise ValueError("time_limit_s must be positive (or None for no limit)")
        self.max_enumeration_worlds = int(max_enumeration_worlds)
        self.mcsat_max_steps = int(mcsat_max_steps)
        self.time_limit_s = time_limit_s
        self.cache_size = int(cache_size)
        self.seed = int(seed)
        self.compiled = bool(compiled)
        self.text = text
        #: The MLN's declarations; checks and canonicalises requests.
        self.model = MLNModel.parse(text, grammar, logic, searchpath)
        self._results = _ResultCache(self.cache_size)
        self._materialized = MaterializedCache(self.model)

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
        return self.model.predicates

    @property
    def domains(self) -> dict[str, tuple[str, ...]]:
        """Domain values declared in (or implied by constants of) the MLN."""
        return dict(self.model.domains)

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
        req = self.model.canonicalize(evidence, queries, domains)
        n = self.model.count_worlds(req)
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
        raw = (evidence, queries, tuple((d, tuple(v)) for d, v in sorted((domains or {}).items())))
        key = self._results.key_of(raw)
        req = None
        if key is None:
            req = self.model.canonicalize(evidence, queries, domains)
            key = req.key
        hit = self._results.get(key)
        if hit is not None:
            if req is not None:
                self._results.remember_key(raw, key)
            return replace(
                hit,
                marginals=dict(hit.marginals),
                cached=True,
                seconds=time.perf_counter() - start,
            )
        req = req or self.model.canonicalize(evidence, queries, domains)
        n_worlds = self.model.count_worlds(req)
        method = self._method_for(n_worlds)
        marginals = self._run_with_limit(req, method, n_worlds, start)
        result = InferenceResult(
            marginals=marginals,
            method=method,
            seconds=time.perf_counter() - start,
            cached=False,
            n_worlds=n_worlds,
        )
        self._results.put(req.key, result)
        self._results.remember_key(raw, req.key)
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
        req = self.model.canonicalize(evidence, queries, domains)
        with pq.PRACMLN_LOCK:
            db = self.model.database(req.extra_domains, req.evidence)
            pq.seed(self.seed)
            query = pq.MLNQuery(
                mln=self.model.mln,
                db=db,
                method="MC-SAT",
                queries=list(req.queries),
                cw=True,
                multicore=False,
                verbose=False,
            )
            results = query.run().results
        return {str(atom): float(p) for atom, p in sorted(results.items()) if req.wants(atom)}

    def cache_info(self) -> CacheInfo:
        return self._results.info()

    def cache_clear(self) -> None:
        self._results.clear()

    # ----------------------------------------------------------------------------------------
    # running pracmln
    # ----------------------------------------------------------------------------------------

    def _method_for(self, n_worlds: int) -> Method:
        return "enumeration" if n_worlds <= self.max_enumeration_worlds else "mc-sat"

    def _run_with_limit(
        self, req: Request, method: Method, n_worlds: int, start: float
    ) -> dict[str, float]:
        """Run the query in a worker thread so the caller gets control back at the limit.

        On timeout the worker's cancellation event is set; pracmln then raises
        QueryCancelled at its next checkpoint (per enumerated world, ground formula, MC-SAT
        step or WalkSAT flip), the worker discards its state and releases the pracmln lock.
        The worker is a daemon thread, so even a computation stuck between checkpoints cannot
        block interpreter exit.

        Why not a forked process: a fork costs far more than a thread, would lose the
        materialisation cache built in the child, and forking a multi-threaded server process
        (the API runs under uvicorn) risks deadlocks on locks held by other threads at fork
        time.
        """
        limit = self.time_limit_s
        deadline = None if limit is None else start + limit
        remaining = None if deadline is None else max(0.0, deadline - time.perf_counter())
        if not pq.PRACMLN_LOCK.acquire(timeout=-1 if remaining is None else remaining):
            raise InferenceTimeout(limit or 0.0, method, n_worlds, waited_for_lock=True)
        cancel = threading.Event()
        box: dict[str, Any] = {}

        def work() -> None:
            try:
                with pq.cancellation(cancel):
                    box["result"] = self._run_pracmln(req, method)
            except pq.QueryCancelled:
                box["cancelled"] = True
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
                box["error"] = exc
            finally:
                pq.PRACMLN_LOCK.release()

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
            if isinstance(error, pq.SatisfiabilityException):
                raise MLNInputError(
                    f"evidence contradicts the MLN's hard formulas: {error}"
                ) from error
            raise error
        marginals: dict[str, float] = box["result"]
        return marginals

    def _run_pracmln(self, req: Request, method: Method) -> dict[str, float]:
        """One inference on pracmln's network (compiled when exact and possible); caller holds
        PRACMLN_LOCK."""
        materialized = self._materialized.get(req.extra_domains)
        if method == "enumeration" and self.compiled and materialized.network is not None:
            answer = materialized.network.marginals(req.evidence, req.query_preds, req.wants)
            if answer is not None:
                return dict(sorted(answer.items()))
        db = self.model.database(req.extra_domains, req.evidence)
        # Seeded before grounding too: pracmln shuffles formulas into batches when grounding.
        pq.seed(self.seed)
        mrf = materialized.mln.ground(db)
        pq.checkpoint()
        queries = list(req.queries)
        if method == "enumeration":
            inference = pq.EnumerationAsk(mrf, queries, cw=True, multicore=False, verbose=False)
        else:
            inference = pq.MCSAT(
                mrf,
                queries,
                cw=True,
                multicore=False,
                verbose=False,
                maxsteps=self.mcsat_max_steps,
                chains=1,
                rndseed=self.seed,
            )
            pq.check_hard_constraints(inference.mrf)
        results = inference.run().results
        marginals = {str(atom): float(p) for atom, p in results.items() if req.wants(atom)}
        return dict(sorted(marginals.items()))

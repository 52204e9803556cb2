"""The one module that imports pracmln 1.2.4 and knows its quirks.

Everything else in the project goes through :mod:`service.advisor.mln_engine`, which imports
pracmln only from here. Importing this module applies the following workarounds, once:

1. **tkinter on Python 3.10+.** ``pracmln.mlnquery`` does
   ``from tkinter.filedialog import ... StringVar``; ``tkinter.filedialog`` stopped re-exporting
   ``StringVar`` in 3.10, so the import fails. We alias ``tkinter.filedialog.StringVar``.
   Where tkinter cannot be imported at all (a python built without Tk, a slim container),
   pracmln still imports it at module level for its GUIs (``from tkinter import *``, widget
   base classes, ``tkinter.messagebox`` ...), so we install an inert stub package
   ``tkinter`` (+ ``constants``, ``filedialog``, ``messagebox``, ``simpledialog``) whose
   every attribute is a dummy class. The GUIs are never used here.
2. **Silence.** pracmln calls ``print()`` unconditionally in code paths we use (an empty line at
   the start of every MC-SAT run, a stopwatch summary after every ``MLNLearn.run``, ...).
   Swapping ``sys.stdout`` would also swallow other threads' output, so instead every
   ``pracmln.*`` module gets a module-level ``print`` that discards. Its loggers (dnutils
   creates them detached from the logging tree, each with its own colour console handler) are
   re-attached under the standard ``pracmln`` logger hierarchy, without handlers, at level
   ERROR, so the application's logging configuration decides what is shown. pyparsing 3
   deprecation warnings (pracmln uses the camelCase aliases) from pracmln modules are ignored
   (pytest resets warning filters per test; test modules add their own filter).
3. **Reproducibility.** pracmln's samplers and its grounder (which shuffles formulas into
   random batches) use the global :mod:`random` module. We give those modules a private
   :class:`random.Random` so that :func:`seed` makes MC-SAT and learning reproducible even
   when other threads use :mod:`random`, and so pracmln never disturbs the global state.
   Two more sources of run-to-run variation are removed: ``util.mergedom`` merges domains
   through a ``set`` of strings, so the order of domain values (hence of ground atoms) changed
   with ``PYTHONHASHSEED``; it now keeps first-seen order. And WalkSAT picked "a random
   unsatisfied clause" by indexing a ``set`` whose order depended on object addresses; the
   replacement move indexes the sorted clause indices.
4. **MC-SAT's SampleSAT enumerates every world.** In 1.2.4, ``SampleSAT.run`` builds the list
   of *all* possible worlds of the network, keeps those satisfying the sampled clauses and
   picks one; the WalkSAT code after that ``return`` is dead. Each MC-SAT step therefore
   costs as much as exact enumeration, so MC-SAT is slower than ``EnumerationAsk`` exactly
   where it is needed (networks too large to enumerate): on a 1728-world toy, 200 steps took
   7.5 s instead of 0.1 s, with the same accuracy. The replacement runs WalkSAT (pracmln's
   greedy move, picking among *sorted* unsatisfied clauses) mixed with simulated-annealing
   moves (pracmln's, fixed to compare against the current state instead of the evidence),
   bounded by :data:`SAMPLESAT_MAX_FLIPS`, then :data:`SAMPLESAT_MIX_SWEEPS` sweeps of
   satisfaction-preserving random flips to reduce WalkSAT's bias towards solutions near its
   start. If no satisfying state is found in time it keeps the chain's previous state, which
   satisfies the sampled clauses by construction (they were drawn from those it satisfies).
5. **scipy's optimiser output.** Weight learning calls ``scipy.optimize.fmin_bfgs`` & co.
   without ``disp``, so scipy prints a convergence report to stdout on every learning run;
   pracmln's references to them are wrapped to pass ``disp=False``.
6. **Speed (same results).** ``EnumerationAsk`` re-evaluates *every* ground formula in every
   world, including the (usually many) that the evidence already decides; those contribute
   the same factor to every world, which cancels in the normalisation. Its grounder is
   wrapped to keep only the ground formulas that are not constant given the evidence (hard
   ones violated by the evidence are kept, so unsatisfiable evidence still fails). In the
   WalkSAT moves, ``SampleSAT._Clause.turns_false_with``/``turns_true_with`` walked every
   atom of a mutex block for each candidate value; they now use an atom -> position map
   (and no longer insert empty entries into the clause's defaultdict).
   ``EnumerationAsk.soft_evidence_formula`` is memoised per ground formula: it depends only
   on the evidence but was recomputed for every formula in every world.
7. **Cancellation checkpoints.** pracmln has no way to stop a running inference. The hot
   loops (world enumeration, formula grounding, MC-SAT steps, WalkSAT flips) call
   :func:`checkpoint`, which raises :class:`QueryCancelled` when the calling thread runs
   inside :func:`cancellation` and the event has been set. It derives from BaseException so
   pracmln's ``except Exception`` blocks do not swallow it.
8. **Learning speed (same objective).** ``MLN.learn`` grounds every training database and
   sums their pseudo-log-likelihoods and gradients in Python loops over every database,
   variable, formula and value at every optimiser step, once per database even when
   databases are equal, which qualitative abstraction makes common. :func:`learn_counted`
   grounds each distinct database once, counts how often it occurs, and (for the BPLL family)
   computes the objective and its gradient from the stacked sufficient statistics with sparse
   matrix products; the Gaussian prior is added once, outside the sum, as before. For the
   discriminative learners the statistics come from the network all databases share, ground
   once (:class:`CompiledNetwork`, below), instead of pracmln's grounder per database.
9. **Inference speed (same marginals).** ``EnumerationAsk`` grounds the formulas anew for
   every query, with the evidence (most of a cold query's time), and then evaluates each
   ground formula in each world in Python. :class:`CompiledNetwork` grounds a network once
   per domain set, without evidence (pracmln's own grounding), keeps each ground formula
   that is a conjunction of literals as its positive and negative atoms, and evaluates all of
   them in all the worlds the evidence leaves open with sparse matrix products (and, for
   learning, in the worlds where one query variable takes each of its values). Networks with
   other formulas, hard ones, or variables other than binary and mutex ones are not
   compiled; the engine runs ``EnumerationAsk`` (pracmln's learners) for them.

pracmln keeps module-level state during inference (``exact.global_enumAsk``,
``fastconj.global_fastConjGrounding``) and the RNG above is shared, so it is not re-entrant:
hold :data:`PRACMLN_LOCK` around any use.

Observed but not patched (the engine avoids or checks them): ``GibbsSampler`` crashes
(unhashable ``GroundLit``); learning with ``CLL``/``DCLL`` crashes (``None`` truth value);
``MLNQuery.run``/``MLNLearn.run`` catch ``SystemExit`` and print (the engine calls the
inference/learning classes directly); the closed-world assumption is *off* by default
(``cw=False``: unmentioned atoms of non-query predicates are summed over) and never applies to
mutex (``!``) predicates; ``materialize()`` silently drops predicates no formula uses, and
formulas over a domain without values; a weight that is not a number/expression (e.g. the
learning placeholder ``?``) fails with an ``eval`` error at grounding time; evidence constants
not in any declared domain are silently added as new objects; the StandardGrammar has no
usable ``=/=`` (it is defined but not wired into the formula grammar): write ``!(x = y)``.
"""

from __future__ import annotations

import builtins
import importlib
import logging
import math
import random as _stdlib_random
import sys
import threading
import types
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np
from scipy import sparse

__all__ = [
    "MLN",
    "Database",
    "MLNQuery",
    "MLNLearn",
    "EnumerationAsk",
    "MCSAT",
    "LearningMethods",
    "PRACMLN_LOCK",
    "QueryCancelled",
    "SAMPLESAT_MAX_FLIPS",
    "SAMPLESAT_MIX_SWEEPS",
    "SatisfiabilityException",
    "CompiledNetwork",
    "cancellation",
    "check_hard_constraints",
    "checkpoint",
    "learn_counted",
    "seed",
]

#: Serialises all pracmln use (see module docstring). Plain Lock, not RLock: the engine may
#: release it from the worker thread that ran the query.
PRACMLN_LOCK = threading.Lock()

#: Upper bound on WalkSAT/SA flips per SampleSAT call in the patched MC-SAT.
SAMPLESAT_MAX_FLIPS = 1000
#: Satisfaction-preserving random moves after WalkSAT, per constrained variable.
SAMPLESAT_MIX_SWEEPS = 1

_RNG = _stdlib_random.Random(0)
_local = threading.local()


class QueryCancelled(BaseException):
    """Raised inside pracmln at a checkpoint once the running query has been cancelled."""


# --------------------------------------------------------------------------------------------
# 1. tkinter
# --------------------------------------------------------------------------------------------


class _TkDummy:
    """Stands in for any tkinter class/function/constant; pracmln only needs them to exist."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        pass

    def __call__(self, *args: Any, **kwargs: Any) -> None:
        return None


class _TkStubModule(types.ModuleType):
    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        # A fresh class per name: pracmln subclasses some (Frame, ...) and ``from x import *``
        # needs nothing, so a class works for every use.
        value = type(name, (_TkDummy,), {})
        setattr(self, name, value)
        return value


def _install_tkinter_stub() -> None:
    root = _TkStubModule("tkinter", "Inert stub installed by pracmln_compat (no Tk here).")
    root.__path__ = []  # a package, so ``import tkinter.filedialog`` resolves via sys.modules
    root.__all__ = []  # ``from tkinter import *`` imports nothing
    sys.modules["tkinter"] = root
    for sub in ("constants", "filedialog", "messagebox", "simpledialog"):
        mod = _TkStubModule(f"tkinter.{sub}")
        mod.__all__ = []
        sys.modules[mod.__name__] = mod
        setattr(root, sub, mod)


def _fix_tkinter() -> None:
    try:
        import tkinter
        import tkinter.filedialog
    except ImportError:
        _install_tkinter_stub()
        return
    if not hasattr(tkinter.filedialog, "StringVar"):
        tkinter.filedialog.StringVar = tkinter.StringVar


_fix_tkinter()
# pracmln uses pyparsing's camelCase aliases (parseString, setParseAction ...), deprecated in
# pyparsing 3: hundreds of warnings per MLN. They are pracmln's to fix, not the caller's.
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"pracmln(\.|$)")

# The GUI modules are imported by pracmln/__init__ itself, so the fix must precede this.
import pracmln  # noqa: E402
from pracmln import MLN, Database, MLNLearn, MLNQuery  # noqa: E402
from pracmln.logic.common import Logic  # noqa: E402
from pracmln.mln import mrf as _mrf_mod  # noqa: E402
from pracmln.mln import util as _util  # noqa: E402
from pracmln.mln.constants import HARD  # noqa: E402
from pracmln.mln.errors import SatisfiabilityException  # noqa: E402
from pracmln.mln.grounding import default as _default_grounding  # noqa: E402
from pracmln.mln.grounding import fastconj as _fastconj  # noqa: E402
from pracmln.mln.inference import mcsat as _mcsat  # noqa: E402
from pracmln.mln.inference.exact import EnumerationAsk  # noqa: E402
from pracmln.mln.inference.mcsat import MCSAT  # noqa: E402
from pracmln.mln.learning import bpll as _bpll  # noqa: E402
from pracmln.mln.learning.multidb import MultipleDatabaseLearner  # noqa: E402
from pracmln.mln.methods import LearningMethods  # noqa: E402
from pracmln.mln.mlnpreds import FunctionalPredicate  # noqa: E402
from pracmln.mln.mrfvars import BinaryVariable, MutexVariable  # noqa: E402

# Modules whose import is deferred elsewhere in pracmln; imported now so that the patches
# below (print, logging, random) reach them too.
for _name in (
    "pracmln.mln.inference.mcmc",
    "pracmln.mln.inference.maxwalk",
    "pracmln.mln.inference.gibbs",
    "pracmln.mln.inference.wcspinfer",
    "pracmln.mln.learning.bpll",
    "pracmln.mln.learning.cll",
    "pracmln.mln.learning.optimize",
    "pracmln.mln.learning.multidb",
    "pracmln.mln.util",
):
    try:
        importlib.import_module(_name)
    except Exception:  # noqa: BLE001 - an optional backend failing must not break the rest
        logging.getLogger(__name__).debug("could not import %s", _name, exc_info=True)


# --------------------------------------------------------------------------------------------
# 2. silence, 3. private RNG
# --------------------------------------------------------------------------------------------


def _discard_print(*args: Any, **kwargs: Any) -> None:
    # Output explicitly directed elsewhere (print(..., file=f)) is kept; only stdout is muted.
    file = kwargs.get("file")
    if file is not None and file is not sys.stdout:
        builtins.print(*args, **kwargs)


def _pracmln_modules() -> list[types.ModuleType]:
    return [
        m
        for n, m in list(sys.modules.items())
        if m is not None and (n == "pracmln" or n.startswith("pracmln."))
    ]


def _silence_and_isolate() -> None:
    for mod in _pracmln_modules():
        mod.print = _discard_print
        if getattr(mod, "random", None) is _stdlib_random:
            mod.random = _RNG
    ours = [
        lg
        for name, lg in list(logging.Logger.manager.loggerDict.items())
        if name.startswith("pracmln.") and isinstance(lg, logging.Logger)
    ]
    # dnutils sets ``parent = None``, which breaks logging's own bookkeeping (getLogger of an
    # ancestor dereferences ``child.parent.name``): re-attach before creating "pracmln".
    for lg in ours:
        lg.parent = logging.root
    parent = logging.getLogger("pracmln")
    parent.setLevel(logging.ERROR)
    for lg in ours:
        for handler in list(lg.handlers):
            lg.removeHandler(handler)
        lg.parent = parent
        lg.propagate = True
        lg.setLevel(logging.NOTSET)


def _ordered_mergedom(*domains: dict[str, Any]) -> dict[str, list[Any]]:
    """``pracmln.mln.util.mergedom`` without the ``set``: same values, first-seen order."""
    full: dict[str, dict[Any, None]] = {}
    for domain in domains:
        for name, values in list(domain.items()):
            full.setdefault(name, {}).update(dict.fromkeys(values))
    return {name: list(values) for name, values in full.items()}


def seed(value: int) -> None:
    """Seed the random generator pracmln's samplers and grounder use (not the global one)."""
    _RNG.seed(value)


# --------------------------------------------------------------------------------------------
# 7. cancellation
# --------------------------------------------------------------------------------------------


@contextmanager
def cancellation(event: threading.Event) -> Iterator[None]:
    """Make :func:`checkpoint` in this thread raise :class:`QueryCancelled` once `event` is set."""
    previous = getattr(_local, "event", None)
    _local.event = event
    try:
        yield
    finally:
        _local.event = previous


def checkpoint() -> None:
    """Raise :class:`QueryCancelled` if the current thread's query has been cancelled."""
    event = getattr(_local, "event", None)
    if event is not None and event.is_set():
        raise QueryCancelled()


def _checked_generator(original: Any) -> Any:
    def wrapper(*args: Any, **kwargs: Any) -> Iterator[Any]:
        for item in original(*args, **kwargs):
            checkpoint()
            yield item

    wrapper.__name__ = getattr(original, "__name__", "wrapper")
    wrapper.__doc__ = getattr(original, "__doc__", None)
    wrapper.__wrapped__ = original  # type: ignore[attr-defined]
    return wrapper


def _checked_method(original: Any) -> Any:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        checkpoint()
        return original(*args, **kwargs)

    wrapper.__name__ = getattr(original, "__name__", "wrapper")
    wrapper.__doc__ = getattr(original, "__doc__", None)
    wrapper.__wrapped__ = original  # type: ignore[attr-defined]
    return wrapper


def _quiet_optimizer(original: Any) -> Any:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        kwargs.setdefault("disp", False)
        return original(*args, **kwargs)

    wrapper.__name__ = getattr(original, "__name__", "wrapper")
    wrapper.__wrapped__ = original  # type: ignore[attr-defined]
    return wrapper


# --------------------------------------------------------------------------------------------
# 4. SampleSAT
# --------------------------------------------------------------------------------------------


def _samplesat_sa_move(self: Any) -> None:
    """pracmln's ``SampleSAT._sa_move`` with the current value read from the state.

    The original compares candidate values with ``var.evidence_value()`` (the MRF's evidence,
    all ``None`` for a query atom), so it can "flip" a variable to the value it already has.
    """
    variables = list(self.var2clauses)
    if not variables:
        return
    var = variables[_RNG.randint(0, len(variables) - 1)]
    current = var.evidence_value(self.state)
    values = [v for _, v in var.itervalues(self.mrf.evidence) if v != current]
    if not values:
        return
    val = values[_RNG.randint(0, len(values) - 1)]
    bottleneck_clauses = [c for c in self.var2clauses[var] if c.bottleneck is not None]
    unsat = sum(1 for c in bottleneck_clauses if c.turns_false_with(var, val))
    if unsat <= 0:
        p = 1.0
    else:
        # pracmln's own heuristic temperature (see the original _sa_move).
        p = math.exp(-1 + float(len(bottleneck_clauses) - unsat) / len(bottleneck_clauses))
    if _RNG.uniform(0, 1) <= p:
        self._setvar(var, val)


def _samplesat_walksat_move(self: Any) -> None:
    """pracmln's ``SampleSAT._walksat_move``, picking among the *sorted* unsatisfied clauses."""
    unsatisfied = sorted(self.unsatisfied)
    clause = self.clauses[unsatisfied[_RNG.randint(0, len(unsatisfied) - 1)]]
    evidence = self.mrf.evidence_dicti()
    best: list[tuple[Any, Any]] = []
    opt: int | None = None
    for var in clause.variables():
        bottleneck_clauses = [c for c in self.var2clauses[var] if c.bottleneck is not None]
        for _, value in var.itervalues(evidence):
            if not clause.turns_true_with(var, value):
                continue
            # Flipping to this value breaks the clauses for which the variable is a bottleneck.
            unsat = sum(1 for c in bottleneck_clauses if c.turns_false_with(var, value))
            if opt is None or unsat < opt:
                opt, best = unsat, [(var, value)]
            elif unsat == opt:
                best.append((var, value))
    if best:
        self._setvar(*best[_RNG.randint(0, len(best) - 1)])


def _samplesat_run(self: Any) -> list[Any]:
    """WalkSAT/SA replacement for ``SampleSAT.run`` (see module docstring, item 4)."""
    flips = 0
    while self.unsatisfied:
        if flips >= SAMPLESAT_MAX_FLIPS:
            return list(self.init)
        if flips % 16 == 0:
            checkpoint()
        flips += 1
        if _RNG.uniform(0, 1) <= self.p:
            _samplesat_walksat_move(self)
        else:
            _samplesat_sa_move(self)
    _samplesat_mix(self, SAMPLESAT_MIX_SWEEPS * len(self.var2clauses))
    return self.state


def _samplesat_mix(self: Any, moves: int) -> None:
    """Random walk inside the satisfying set, to make the sample closer to uniform.

    WalkSAT stops at the first satisfying state it reaches, which favours states near its
    random start; MC-SAT is only correct if the sample is (near-)uniform over the states that
    satisfy the chosen clauses. Each move flips a random constrained variable to a random
    other value if no chosen clause would become false (conservatively: a clause whose only
    true atom is the one changed is never broken).
    """
    variables = list(self.var2clauses)
    if not variables:
        return
    evidence = self.mrf.evidence_dicti()
    for k in range(moves):
        if k % 16 == 0:
            checkpoint()
        var = variables[_RNG.randint(0, len(variables) - 1)]
        current = var.evidence_value(self.state)
        values = [v for _, v in var.itervalues(evidence) if v != current]
        if not values:
            continue
        val = values[_RNG.randint(0, len(values) - 1)]
        if not any(c.turns_false_with(var, val) for c in self.var2clauses[var]):
            self._setvar(var, val)


def check_hard_constraints(mrf: Any) -> None:
    """Raise SatisfiabilityException if the evidence violates a hard formula.

    ``EnumerationAsk`` does this itself; ``MCSAT`` does not: it simplifies the violated ground
    formula to the constant False, drops it, and samples as if it were absent. Same check as
    in ``EnumerationAsk._run``; call it after the inference object has applied the
    closed-world assumption to the MRF's evidence.
    """
    hard = [f for f in mrf.formulas if f.weight == HARD]
    if not hard:
        return
    grounder = _fastconj.FastConjunctionGrounding(
        mrf, simplify=False, unsatfailure=True, formulas=hard, multicore=False, verbose=False
    )
    for gf in grounder.itergroundings():
        if isinstance(gf, Logic.TrueFalse) and gf.truth() == 0.0:
            raise SatisfiabilityException(
                "MLN is unsatisfiable due to hard constraint violation by evidence: "
                f"{mrf.mln.formula(gf.idx)}"
            )


# --------------------------------------------------------------------------------------------
# 6. speed
# --------------------------------------------------------------------------------------------


class _UndecidedGroundings:
    """The ground formulas of `grounder` whose truth the evidence leaves open (cached)."""

    def __init__(self, grounder: Any) -> None:
        self._grounder = grounder
        self._gfs: list[Any] | None = None
        self.watch = grounder.watch  # EnumerationAsk reads its timing tags

    def itergroundings(self) -> Iterator[Any]:
        if self._gfs is None:
            kept = []
            for gf in self._grounder.itergroundings():
                if isinstance(gf, Logic.TrueFalse) and not (gf.weight == HARD and gf.truth() == 0):
                    continue
                kept.append(gf)
            self._gfs = kept
        return iter(self._gfs)


def _patch_enumeration_grounder(original_init: Any) -> Any:
    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:
        original_init(self, *args, **kwargs)
        self.grounder = _UndecidedGroundings(self.grounder)

    __init__.__wrapped__ = original_init  # type: ignore[attr-defined]
    return __init__


def _atom_positions(var: Any) -> dict[int, int]:
    """Ground-atom index -> position in the variable's value tuple (cached on the variable)."""
    pos = var.__dict__.get("_affirl_atom_pos")
    if pos is None:
        pos = {atom.idx: i for i, atom in enumerate(var.gndatoms)}
        var.__dict__["_affirl_atom_pos"] = pos
    return pos


def _clause_turns_false_with(self: Any, var: Any, val: Any) -> bool:
    # Only the bottleneck atom can turn the clause false (see pracmln's original).
    b = self.bottleneck
    if b is None:
        return False
    i = _atom_positions(var).get(b)
    if i is None:
        return False
    return val[i] not in self.atomidx2lits.get(b, ())


def _clause_turns_true_with(self: Any, var: Any, val: Any) -> bool:
    if self.truelits:  # already satisfied: pracmln's "unsatisfied" test
        return False
    pos = _atom_positions(var)
    for idx, wanted in self.atomidx2lits.items():
        i = pos.get(idx)
        if i is not None and val[i] in wanted:
            return True
    return False


def _memoized_soft_evidence_formula(original: Any) -> Any:
    # The answer depends only on the MRF's evidence, which is fixed while EnumerationAsk
    # enumerates, but pracmln recomputes it for every ground formula in every world.
    def soft_evidence_formula(self: Any, gf: Any) -> bool:
        memo = self.__dict__.setdefault("_affirl_softev", {})
        key = id(gf)  # the ground formulas stay alive in _UndecidedGroundings
        if key not in memo:
            memo[key] = original(self, gf)
        return memo[key]

    soft_evidence_formula.__wrapped__ = original  # type: ignore[attr-defined]
    return soft_evidence_formula


_PATCHED = False


def _apply_patches() -> None:
    global _PATCHED
    if _PATCHED:
        return
    _silence_and_isolate()
    _mcsat.SampleSAT.run = _samplesat_run
    _mcsat.SampleSAT._walksat_move = _samplesat_walksat_move
    _mcsat.SampleSAT._sa_move = _samplesat_sa_move
    original_mergedom = _util.mergedom  # imported by name into base, mrf, database, ...
    for mod in _pracmln_modules():
        if getattr(mod, "mergedom", None) is original_mergedom:
            mod.mergedom = _ordered_mergedom
    _mcsat.SampleSAT._Clause.turns_false_with = _clause_turns_false_with
    _mcsat.SampleSAT._Clause.turns_true_with = _clause_turns_true_with
    EnumerationAsk.__init__ = _patch_enumeration_grounder(EnumerationAsk.__init__)
    EnumerationAsk.soft_evidence_formula = _memoized_soft_evidence_formula(
        EnumerationAsk.soft_evidence_formula
    )
    _mrf_mod.MRF.worlds = _checked_generator(_mrf_mod.MRF.worlds)
    _default_grounding.DefaultGroundingFactory._itergroundings = _checked_generator(
        _default_grounding.DefaultGroundingFactory._itergroundings
    )
    _fastconj.FastConjunctionGrounding._itergroundings = _checked_generator(
        _fastconj.FastConjunctionGrounding._itergroundings
    )
    _mcsat.MCSAT._satisfy_subset = _checked_method(_mcsat.MCSAT._satisfy_subset)
    optimize = sys.modules.get("pracmln.mln.learning.optimize")
    for name in ("fmin_bfgs", "fmin_cg", "fmin_ncg", "fmin", "fmin_powell"):
        if optimize is not None and callable(getattr(optimize, name, None)):
            setattr(optimize, name, _quiet_optimizer(getattr(optimize, name)))
    _PATCHED = True


_apply_patches()

PRACMLN_VERSION: str = str(getattr(pracmln._version, "__version__", "unknown"))


# --------------------------------------------------------------------------------------------
# 8. learning speed
# --------------------------------------------------------------------------------------------


class _CountedDatabaseLearner(MultipleDatabaseLearner):
    """pracmln's multi-database learner over distinct databases, each counted as often as it
    occurs, with the pseudo-likelihood of the BPLL family computed by sparse matrix products.

    pracmln evaluates ``BPLL._f``/``_grad`` in Python loops over every database, variable,
    formula and value at every optimiser step. The objective only needs each learner's
    sufficient statistics (``_stat[formula][variable][value]``, how many groundings of a
    formula a value of a variable makes true), so they are stacked once into a matrix ``N``
    (a row per database, variable and value; a column per formula). Then, with ``c`` the
    database counts, ``s = N w`` and ``p`` the softmax of ``s`` within each variable:
    ``f = sum c log p[true value]`` and ``grad = N^T (c ([true value] - p))``, which is
    pracmln's ``BPLL._pl``/``_f``/``_grad`` summed over the databases (``DPLL``, the
    discriminative one, keeps only the query predicates' variables). For the discriminative
    learners the statistics are evaluated on the network all databases share, ground once
    (:meth:`CompiledNetwork.value_counts`), not by pracmln's grounder per database. Other
    learners and MLNs with hard formulas fall back to pracmln's own code, weighted by the
    counts.
    """

    def __init__(self, mln: MLN, dbs: list[Database], counts: list[int], method: type,
                 **params: Any) -> None:
        self.counts = np.asarray(counts, dtype=float)
        self._stacked: tuple | None = None
        super().__init__(mln, dbs, method, **params)

    def _prepare(self) -> None:
        vectorised = all(type(lrn) in _PSEUDO_LIKELIHOOD for lrn in self.learners) and not any(
            f.weight == HARD for f in self.mln.formulas)
        network = self._network() if vectorised else None
        if network is None:
            super()._prepare()  # each learner grounds its database and counts its statistics
        self._stacked = self._stack(network) if vectorised else None

    def _network(self) -> CompiledNetwork | None:
        """The network all databases share (the MLN is materialised over all of them), when
        the statistics can come from it: discriminative learners (only the query
        predicates' variables count) and databases that give every atom a value."""
        if not all(isinstance(lrn, _bpll.DPLL) for lrn in self.learners) or any(
                None in lrn.mrf.evidence for lrn in self.learners):
            return None
        domains = Database(self.mln)
        for db in self.dbs:
            for domain, values in db.domains.items():
                domains.domain({domain: list(values)})
        network = CompiledNetwork.ground(self.mln, domains)
        atoms = {str(a) for lrn in self.learners for a in lrn.mrf.gndatoms}
        return network if network is not None and atoms <= network.index.keys() else None

    def _stack(self, network: CompiledNetwork | None) -> tuple:
        """The stacked statistics: counted by pracmln's grounder for each learner, or, with
        a ``network``, by evaluating its ground formulas (the same counts)."""
        rows, cols, vals = [], [], []
        row_weight, is_true, var_start = [], [], []
        n_formulas = len(self.mln.formulas)
        for count, learner in zip(self.counts, self.learners, strict=True):
            epreds = set(learner.epreds) if isinstance(learner, _bpll.DPLL) else set()
            first_row: dict[int, int] = {}
            kept = []
            for var in learner.mrf.variables:
                if var.predicate.name in epreds:
                    continue
                true_value = var.evidence_value_index()
                if true_value is None:
                    raise ValueError(f"training database has no value for {var}")
                first_row[var.idx] = len(row_weight)
                var_start.append(len(row_weight))
                n_values = var.valuecount()
                row_weight += [count] * n_values
                is_true += [k == true_value for k in range(n_values)]
                kept.append(var)
            if network is None:
                for fidx, by_var in learner._stat.items():
                    for varidx, n_true in by_var.items():
                        if varidx in first_row:
                            for k, n in enumerate(n_true):
                                if n:
                                    rows.append(first_row[varidx] + k)
                                    cols.append(fidx)
                                    vals.append(n)
                continue
            position = np.array([network.index[str(a)] for a in learner.mrf.gndatoms])
            truth = np.zeros(len(network.atoms))
            truth[position] = learner.mrf.evidence
            for var in kept:
                counts = network.value_counts(truth, position[[a.idx for a in var.gndatoms]],
                                              [value for _, value in var.itervalues()],
                                              n_formulas)
                k, fidx = np.nonzero(counts)
                rows += (first_row[var.idx] + k).tolist()
                cols += fidx.tolist()
                vals += counts[k, fidx].tolist()
        shape = (len(row_weight), n_formulas)
        matrix = sparse.csr_matrix((vals, (rows, cols)), shape=shape)
        return matrix, np.asarray(row_weight), np.asarray(is_true), np.asarray(var_start)

    def _log_p(self, w: Any) -> tuple[np.ndarray, np.ndarray]:
        """Per-row log-probability and probability of each value given the others."""
        matrix, _, _, var_start = self._stacked
        s = matrix @ np.asarray(w, dtype=float)
        top = np.maximum.reduceat(s, var_start)
        sizes = np.diff(np.append(var_start, len(s)))
        shifted = s - np.repeat(top, sizes)
        log_z = np.log(np.add.reduceat(np.exp(shifted), var_start))
        log_p = shifted - np.repeat(log_z, sizes)
        return log_p, np.exp(log_p)

    def _f(self, w: Any) -> float:
        if self._stacked is None:
            return sum(c * lrn._f(w) for c, lrn in zip(self.counts, self.learners, strict=True))
        _, row_weight, is_true, _ = self._stacked
        log_p, _ = self._log_p(w)
        return float(np.sum(row_weight[is_true] * log_p[is_true]))

    def _grad(self, w: Any) -> np.ndarray:
        if self._stacked is None:
            return sum(c * lrn._grad(w) for c, lrn in zip(self.counts, self.learners,
                                                          strict=True))
        matrix, row_weight, is_true, _ = self._stacked
        _, p = self._log_p(w)
        return matrix.T @ (row_weight * (is_true - p))

    def _hessian(self, w: Any) -> Any:
        return sum(c * lrn._hessian(w) for c, lrn in zip(self.counts, self.learners,
                                                         strict=True))


#: Learners whose objective is ``BPLL._f``/``_grad`` over their sufficient statistics.
_PSEUDO_LIKELIHOOD = (_bpll.BPLL, _bpll.BPLL_CG, _bpll.DPLL, _bpll.DBPLL_CG)


def learn_counted(mln: MLN, dbs: list[Database], counts: list[int], method: type,
                  **params: Any) -> MLN:
    """``mln.learn(dbs repeated by counts, method)`` grounding each database once.

    What ``MLN.learn`` does for several databases, minus what this project never uses
    (database files, probability constraints): materialise the MLN over the databases, run
    the learner, return the materialised MLN with the learned weights.
    """
    learned = mln.materialize(*dbs)
    learned.weights = _CountedDatabaseLearner(learned, dbs, counts, method, **params).run(
        **params)
    return learned


# --------------------------------------------------------------------------------------------
# 9. inference speed
# --------------------------------------------------------------------------------------------

#: Largest worlds x ground formulas matrix a compiled query evaluates at once (8 bytes each).
COMPILED_MAX_CELLS = 4_000_000


class CompiledNetwork:
    """A ground network of conjunctions, for exact marginals by vectorised enumeration.

    The semantics are those of ``EnumerationAsk`` with ``cw=True`` after the engine's
    evidence: atoms of non-query predicates that are neither given nor of a mutex predicate
    are false; every mutex block not fixed by a true atom ranges over its values not given
    false; binary atoms of query predicates that are not given range over both values. Each
    world's weight is ``exp(sum_g w_g [g true])`` over the ground formulas ``g``."""

    def __init__(self, atoms: list[str], predicates: list[str], blocks: list[list[int]],
                 functional: frozenset[str], positive: sparse.csr_matrix,
                 negative: sparse.csr_matrix, formulas: np.ndarray, weights: np.ndarray
                 ) -> None:
        self.index = {a: i for i, a in enumerate(atoms)}
        self.atoms = atoms
        self.predicates = np.asarray(predicates)
        self.predicate_names = frozenset(predicates)
        self.blocks = blocks  # atom indices of each mutex variable
        self.in_block = np.zeros(len(atoms), dtype=bool)
        for block in blocks:
            self.in_block[block] = True
        self.functional = functional
        self.positive_t = positive.T.tocsr()
        self.negative_t = negative.T.tocsr()
        self.n_positive = np.asarray(positive.sum(axis=1)).ravel()
        self.literals = (positive + negative).tocsc()  # ground formula x atom, any sign
        self.formulas = formulas  # the formula each ground formula grounds
        self.weights = weights

    @classmethod
    def ground(cls, mln: Any, db: Database) -> CompiledNetwork | None:
        """Ground a materialised ``mln`` over ``db``'s domains (no evidence); None if the
        network has formulas this evaluation does not cover."""
        if any(f.weight == HARD for f in mln.formulas):
            return None
        try:
            weights = [float(w) for w in mln.weights]
        except (TypeError, ValueError):
            return None
        mrf = mln.ground(db)
        blocks = []
        for var in mrf.variables:
            if type(var) is MutexVariable:  # not a subclass: soft mutex blocks may be all false
                blocks.append([a.idx for a in var.gndatoms])
            elif type(var) is not BinaryVariable:
                return None
        rows, negated, columns, gf_formulas = [], [], [], []
        for gf in mrf.itergroundings():
            literals = gf.children if isinstance(gf, Logic.Conjunction) else [gf]
            if not all(isinstance(lit, Logic.GroundLit) for lit in literals):
                return None
            for lit in literals:
                rows.append(len(gf_formulas))
                negated.append(bool(lit.negated))
                columns.append(lit.gndatom.idx)
            gf_formulas.append(gf.idx)
        shape = (len(gf_formulas), len(mrf.gndatoms))
        rows_a, columns_a, negated_a = (np.asarray(x, dtype=np.int64) for x in
                                        (rows, columns, negated))

        def incidence(keep: np.ndarray) -> sparse.csr_matrix:
            return sparse.csr_matrix((np.ones(int(keep.sum())), (rows_a[keep], columns_a[keep])),
                                     shape=shape)

        functional = frozenset(p.name for p in mln.predicates
                               if isinstance(p, FunctionalPredicate))
        return cls([str(a) for a in mrf.gndatoms], [a.predname for a in mrf.gndatoms], blocks,
                   functional, incidence(negated_a == 0), incidence(negated_a == 1),
                   np.asarray(gf_formulas, dtype=np.int64),
                   np.asarray([weights[f] for f in gf_formulas]))

    def marginals(self, evidence: Iterable[tuple[str, bool]], query_predicates: frozenset[str],
                  wanted: Callable[[str], bool]) -> dict[str, float] | None:
        """P(atom) of the ``wanted`` atoms given the evidence (which the engine has checked:
        no mutex block with two values or none); None when there are too many worlds to
        evaluate at once, for pracmln's ``EnumerationAsk`` to answer."""
        n = len(self.atoms)
        truth = np.full(n, -1, dtype=np.int8)
        for atom, value in evidence:
            i = self.index.get(atom)
            if i is None:
                if atom.split("(", 1)[0] in self.predicate_names:
                    return None  # not a ground atom of this network: let pracmln judge
                continue  # a predicate no formula uses (materialising dropped it)
            truth[i] = 1 if value else 0
        closed = ~np.isin(self.predicates, list(query_predicates | self.functional))
        truth[closed & ~self.in_block & (truth < 0)] = 0
        choices: list[list[tuple[list[int], list[int]]]] = []  # per open variable: (on, off)
        for block in self.blocks:
            values = truth[block]
            if (values == 1).any():
                truth[block] = np.where(values == 1, 1, 0)
                continue
            allowed = [a for a, v in zip(block, values, strict=True) if v != 0]
            choices.append([([a], [b for b in block if b != a]) for a in allowed])
        for atom in np.flatnonzero((truth < 0) & ~self.in_block):
            choices.append([([], [int(atom)]), ([int(atom)], [])])
        n_worlds = math.prod(len(c) for c in choices)
        if n_worlds * max(1, len(self.weights)) > COMPILED_MAX_CELLS:
            return None
        worlds = np.tile(np.where(truth > 0, 1.0, 0.0), (n_worlds, 1))
        repeat = n_worlds
        for options in choices:  # the product of the open variables' values, in order
            repeat //= len(options)
            for k, (on, off) in enumerate(options):
                rows = (np.arange(n_worlds) // repeat) % len(options) == k
                worlds[np.ix_(rows, on)] = 1.0
                worlds[np.ix_(rows, off)] = 0.0
        score = self._true(worlds) @ self.weights
        p = np.exp(score - score.max())
        p /= p.sum()
        marginal = p @ worlds
        return {a: float(marginal[i]) for i, a in enumerate(self.atoms) if wanted(a)}

    def _true(self, worlds: np.ndarray) -> np.ndarray:
        """Which ground formulas (columns) hold in each world (rows of atom truth values)."""
        return ((worlds @ self.positive_t) == self.n_positive) & ((worlds @ self.negative_t) == 0)

    def value_counts(self, truth: np.ndarray, atoms: Sequence[int],
                     values: Sequence[Sequence[int]], n_formulas: int) -> np.ndarray:
        """BPLL's sufficient statistics of one variable (its ``atoms``): for each of its
        ``values``, with every other atom as in ``truth``, how many ground formulas of each
        formula that contain the variable hold (a values x formulas array)."""
        worlds = np.tile(truth.astype(float), (len(values), 1))
        worlds[:, atoms] = np.asarray(values, dtype=float)
        involved = np.flatnonzero(np.asarray(self.literals[:, atoms].sum(axis=1)).ravel())
        holds = self._true(worlds)[:, involved]
        counts = np.zeros((len(values), n_formulas), dtype=np.int64)
        np.add.at(counts.T, self.formulas[involved], holds.T)
        return counts

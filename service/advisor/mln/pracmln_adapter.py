"""The one module that imports pracmln 1.2.4 and knows its quirks.

The rest of the project reaches pracmln only through the names this module exports; its
objects are untyped (``Any``). Importing the module applies these workarounds, once:

1. tkinter: alias ``tkinter.filedialog.StringVar`` (gone in 3.10), or stub tkinter out if absent.
2. Silence: pracmln's ``print`` discards stdout; its loggers and pyparsing warnings stay quiet.
3. Reproducibility: a private RNG (:func:`seed`); ``util.mergedom`` keeps first-seen order.
4. MC-SAT: ``SampleSAT.run`` (which enumerated every world) becomes bounded WalkSAT/annealing.
5. scipy: the optimisers pracmln's learners call get ``disp=False``.
6. Speed: ``EnumerationAsk`` skips formulas the evidence decides; hot lookups are memoised.
7. Cancellation: the hot loops call :func:`checkpoint`, which raises :class:`QueryCancelled`.
8. Hard formulas: :func:`check_hard_constraints` checks the evidence, which ``MCSAT`` does not.

pracmln keeps module-level state during inference (``exact.global_enumAsk``,
``fastconj.global_fastConjGrounding``) and the RNG above is shared, so it is not re-entrant:
hold :data:`PRACMLN_LOCK` around any use.

It is longer than the project's other modules on purpose: every third-party quirk lives here
and nowhere else, most of its length the bounded SampleSAT that replaces pracmln's.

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
import functools
import importlib
import logging
import math
import random as _stdlib_random
import sys
import threading
import types
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = [
    "BPLL",
    "BPLL_CG",
    "DBPLL_CG",
    "DPLL",
    "HARD",
    "MLN",
    "MCSAT",
    "PRACMLN_LOCK",
    "PRACMLN_VERSION",
    "SAMPLESAT_MAX_FLIPS",
    "SAMPLESAT_MIX_SWEEPS",
    "BinaryVariable",
    "Database",
    "EnumerationAsk",
    "FunctionalPredicate",
    "LearningMethods",
    "Logic",
    "MLNLearn",
    "MLNQuery",
    "MultipleDatabaseLearner",
    "MutexVariable",
    "QueryCancelled",
    "SatisfiabilityException",
    "cancellation",
    "check_hard_constraints",
    "checkpoint",
    "parse_mln",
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
    """Raised inside pracmln at a checkpoint once the running query has been cancelled.

    A BaseException, so that pracmln's ``except Exception`` blocks do not swallow it."""


# --------------------------------------------------------------------------------------------
# 1. tkinter
# --------------------------------------------------------------------------------------------
# ``pracmln.mlnquery`` does ``from tkinter.filedialog import ... StringVar``, which fails on
# Python 3.10+. Where tkinter cannot be imported at all (a python built without Tk, a slim
# container), pracmln still imports it at module level for its GUIs (``from tkinter import *``,
# widget base classes, ``tkinter.messagebox`` ...), so an inert stub package ``tkinter`` (+
# ``constants``, ``filedialog``, ``messagebox``, ``simpledialog``) whose every attribute is a
# dummy class takes its place. The GUIs are never used here.


class _TkDummy:
    """Stands in for any tkinter class/function/constant; pracmln only needs them to exist."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        pass

    def __call__(self, *args: Any, **kwargs: Any) -> None:
        return None


class _TkStubModule(types.ModuleType):
    __all__: list[str]

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        # A fresh class per name: pracmln subclasses some (Frame, ...) and ``from x import *``
        # needs nothing, so a class works for every use.
        value = type(name, (_TkDummy,), {})
        setattr(self, name, value)
        return value


def _install_tkinter_stub() -> None:
    root = _TkStubModule("tkinter", "Inert stub installed by pracmln_adapter (no Tk here).")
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
        # The stubs, like Python 3.10+, have no filedialog.StringVar: adding it is the fix.
        tkinter.filedialog.StringVar = tkinter.StringVar  # type: ignore[attr-defined]


_fix_tkinter()
# pracmln uses pyparsing's camelCase aliases (parseString, setParseAction ...), deprecated in
# pyparsing 3: hundreds of warnings per MLN. They are pracmln's to fix, not the caller's.
# (pytest resets warning filters per test; test modules add their own filter.)
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"pracmln(\.|$)")

# The GUI modules are imported by pracmln/__init__ itself, so the fix must precede this.
import pracmln  # noqa: E402
from pracmln import MLN, Database, MLNLearn, MLNQuery  # noqa: E402
from pracmln.logic.common import Logic  # noqa: E402
from pracmln.mln import mrf as _mrf_mod  # noqa: E402
from pracmln.mln import util as _util  # noqa: E402
from pracmln.mln.base import parse_mln  # noqa: E402
from pracmln.mln.constants import HARD  # noqa: E402
from pracmln.mln.errors import SatisfiabilityException  # noqa: E402
from pracmln.mln.grounding import default as _default_grounding  # noqa: E402
from pracmln.mln.grounding import fastconj as _fastconj  # noqa: E402
from pracmln.mln.inference import mcsat as _mcsat  # noqa: E402
from pracmln.mln.inference.exact import EnumerationAsk  # noqa: E402
from pracmln.mln.inference.mcsat import MCSAT  # noqa: E402
from pracmln.mln.learning.bpll import BPLL, BPLL_CG, DBPLL_CG, DPLL  # noqa: E402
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

PRACMLN_VERSION: str = str(getattr(pracmln._version, "__version__", "unknown"))


def _pracmln_modules() -> list[Any]:
    """pracmln's modules (untyped: the patches add and replace module-level names)."""
    return [
        m
        for n, m in list(sys.modules.items())
        if m is not None and (n == "pracmln" or n.startswith("pracmln."))
    ]


# --------------------------------------------------------------------------------------------
# 2. silence
# --------------------------------------------------------------------------------------------
# pracmln calls ``print()`` unconditionally in code paths we use (an empty line at the start of
# every MC-SAT run, a stopwatch summary after every ``MLNLearn.run``, ...). Swapping
# ``sys.stdout`` would also swallow other threads' output, so instead every ``pracmln.*``
# module gets a module-level ``print`` that discards. Its loggers (dnutils creates them
# detached from the logging tree, each with its own colour console handler) are re-attached
# under the standard ``pracmln`` logger hierarchy, without handlers, at level ERROR, so the
# application's logging configuration decides what is shown.


def _discard_print(*args: Any, **kwargs: Any) -> None:
    # Output explicitly directed elsewhere (print(..., file=f)) is kept; only stdout is muted.
    file = kwargs.get("file")
    if file is not None and file is not sys.stdout:
        builtins.print(*args, **kwargs)


def _silence() -> None:
    for mod in _pracmln_modules():
        mod.print = _discard_print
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


# --------------------------------------------------------------------------------------------
# 3. reproducibility
# --------------------------------------------------------------------------------------------
# pracmln's samplers and its grounder (which shuffles formulas into random batches) use the
# global :mod:`random` module. Those modules get a private :class:`random.Random` so that
# :func:`seed` makes MC-SAT and learning reproducible even when other threads use
# :mod:`random`, and so pracmln never disturbs the global state. ``util.mergedom`` merged
# domains through a ``set`` of strings, so the order of domain values (hence of ground atoms)
# changed with ``PYTHONHASHSEED``. (WalkSAT's clause choice, which indexed a ``set``, is fixed
# in section 4.)


def _isolate_random() -> None:
    for mod in _pracmln_modules():
        if getattr(mod, "random", None) is _stdlib_random:
            mod.random = _RNG


def seed(value: int) -> None:
    """Seed the random generator pracmln's samplers and grounder use (not the global one)."""
    _RNG.seed(value)


def _ordered_mergedom(*domains: dict[str, Any]) -> dict[str, list[Any]]:
    """``pracmln.mln.util.mergedom`` without the ``set``: same values, first-seen order."""
    full: dict[str, dict[Any, None]] = {}
    for domain in domains:
        for name, values in list(domain.items()):
            full.setdefault(name, {}).update(dict.fromkeys(values))
    return {name: list(values) for name, values in full.items()}


def _order_mergedom() -> None:
    original_mergedom = _util.mergedom  # imported by name into base, mrf, database, ...
    for mod in _pracmln_modules():
        if getattr(mod, "mergedom", None) is original_mergedom:
            mod.mergedom = _ordered_mergedom


# --------------------------------------------------------------------------------------------
# 4. MC-SAT's SampleSAT
# --------------------------------------------------------------------------------------------
# In 1.2.4, ``SampleSAT.run`` builds the list of *all* possible worlds of the network, keeps
# those satisfying the sampled clauses and picks one; the WalkSAT code after that ``return`` is
# dead. Each MC-SAT step therefore costs as much as exact enumeration, exactly where MC-SAT is
# needed (networks too large to enumerate). The replacement runs WalkSAT (pracmln's greedy
# move, picking among *sorted* unsatisfied clauses: pracmln indexed a ``set`` whose order
# depended on object addresses) mixed with simulated-annealing moves (pracmln's, fixed to
# compare against the current state instead of the evidence), bounded by
# :data:`SAMPLESAT_MAX_FLIPS`, then :data:`SAMPLESAT_MIX_SWEEPS` sweeps of
# satisfaction-preserving random flips to reduce WalkSAT's bias towards solutions near its
# start. If no satisfying state is found in time it keeps the chain's previous state, which
# satisfies the sampled clauses by construction (they were drawn from those it satisfies).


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
    """WalkSAT/SA replacement for ``SampleSAT.run`` (see the comment above)."""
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


def _patch_samplesat() -> None:
    _mcsat.SampleSAT.run = _samplesat_run
    _mcsat.SampleSAT._walksat_move = _samplesat_walksat_move
    _mcsat.SampleSAT._sa_move = _samplesat_sa_move


# --------------------------------------------------------------------------------------------
# 5. scipy's optimiser output
# --------------------------------------------------------------------------------------------
# Weight learning calls ``scipy.optimize.fmin_bfgs`` & co. without ``disp``, so scipy prints a
# convergence report to stdout on every learning run.


def _quiet_optimizer(original: Any) -> Any:
    @functools.wraps(original)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        kwargs.setdefault("disp", False)
        return original(*args, **kwargs)

    return wrapper


def _quiet_optimizers() -> None:
    optimize = sys.modules.get("pracmln.mln.learning.optimize")
    for name in ("fmin_bfgs", "fmin_cg", "fmin_ncg", "fmin", "fmin_powell"):
        if optimize is not None and callable(getattr(optimize, name, None)):
            setattr(optimize, name, _quiet_optimizer(getattr(optimize, name)))


# --------------------------------------------------------------------------------------------
# 6. speed (same results)
# --------------------------------------------------------------------------------------------
# ``EnumerationAsk`` re-evaluates *every* ground formula in every world, including the
# (usually many) that the evidence already decides; those contribute the same factor to every
# world, which cancels in the normalisation. Its grounder is wrapped to keep only the ground
# formulas that are not constant given the evidence (hard ones violated by the evidence are
# kept, so unsatisfiable evidence still fails). ``EnumerationAsk.soft_evidence_formula`` is
# memoised per ground formula: it depends only on the evidence but was recomputed for every
# formula in every world. In the WalkSAT moves, ``SampleSAT._Clause.turns_false_with`` and
# ``turns_true_with`` walked every atom of a mutex block for each candidate value; they now use
# an atom -> position map (and no longer insert empty entries into the clause's defaultdict).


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
    @functools.wraps(original_init)
    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:
        original_init(self, *args, **kwargs)
        self.grounder = _UndecidedGroundings(self.grounder)

    return __init__


def _memoized_soft_evidence_formula(original: Any) -> Any:
    # The answer depends only on the MRF's evidence, which is fixed while EnumerationAsk
    # enumerates, but pracmln recomputes it for every ground formula in every world.
    @functools.wraps(original)
    def soft_evidence_formula(self: Any, gf: Any) -> Any:
        memo = self.__dict__.setdefault("_affirl_softev", {})
        key = id(gf)  # the ground formulas stay alive in _UndecidedGroundings
        if key not in memo:
            memo[key] = original(self, gf)
        return memo[key]

    return soft_evidence_formula


def _atom_positions(var: Any) -> dict[int, int]:
    """Ground-atom index -> position in the variable's value tuple (cached on the variable)."""
    pos: dict[int, int] | None = var.__dict__.get("_affirl_atom_pos")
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


def _speed_up() -> None:
    _mcsat.SampleSAT._Clause.turns_false_with = _clause_turns_false_with
    _mcsat.SampleSAT._Clause.turns_true_with = _clause_turns_true_with
    EnumerationAsk.__init__ = _patch_enumeration_grounder(EnumerationAsk.__init__)
    EnumerationAsk.soft_evidence_formula = _memoized_soft_evidence_formula(
        EnumerationAsk.soft_evidence_formula
    )


# --------------------------------------------------------------------------------------------
# 7. cancellation
# --------------------------------------------------------------------------------------------
# pracmln has no way to stop a running inference. The hot loops (world enumeration, formula
# grounding, MC-SAT steps, WalkSAT flips) call :func:`checkpoint`.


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
    @functools.wraps(original)
    def wrapper(*args: Any, **kwargs: Any) -> Iterator[Any]:
        for item in original(*args, **kwargs):
            checkpoint()
            yield item

    return wrapper


def _checked_method(original: Any) -> Any:
    @functools.wraps(original)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        checkpoint()
        return original(*args, **kwargs)

    return wrapper


def _add_checkpoints() -> None:
    _mrf_mod.MRF.worlds = _checked_generator(_mrf_mod.MRF.worlds)
    _default_grounding.DefaultGroundingFactory._itergroundings = _checked_generator(
        _default_grounding.DefaultGroundingFactory._itergroundings
    )
    _fastconj.FastConjunctionGrounding._itergroundings = _checked_generator(
        _fastconj.FastConjunctionGrounding._itergroundings
    )
    _mcsat.MCSAT._satisfy_subset = _checked_method(_mcsat.MCSAT._satisfy_subset)


# --------------------------------------------------------------------------------------------
# 8. hard formulas under MC-SAT
# --------------------------------------------------------------------------------------------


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
# applying the patches
# --------------------------------------------------------------------------------------------

_PATCHED = False


def _apply_patches() -> None:
    global _PATCHED
    if _PATCHED:
        return
    _silence()
    _isolate_random()
    _patch_samplesat()
    _order_mergedom()
    _speed_up()
    _add_checkpoints()
    _quiet_optimizers()
    _PATCHED = True


_apply_patches()

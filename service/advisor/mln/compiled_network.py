"""Exact marginals from a network ground once, evaluated with sparse matrix products.

pracmln's ``EnumerationAsk`` grounds the formulas anew for every query, with the evidence, and
then evaluates each ground formula in each world in Python. :class:`CompiledNetwork` grounds a
materialised MLN once per domain set, without evidence (pracmln's own grounding), keeps each
ground formula that is a conjunction of literals as its positive and negative atoms, and
evaluates all of them in all the worlds the evidence leaves open with sparse matrix products;
for learning, in the worlds where one variable takes each of its values
(:meth:`CompiledNetwork.value_counts`). Networks with other formulas, hard ones, or variables
other than binary and mutex ones are not compiled: :meth:`CompiledNetwork.ground` returns
None and the caller uses pracmln's ``EnumerationAsk`` (or its learners) instead.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np
from scipy import sparse

from service.advisor.mln.pracmln_adapter import (
    HARD,
    BinaryVariable,
    FunctionalPredicate,
    Logic,
    MutexVariable,
)

__all__ = ["COMPILED_MAX_CELLS", "CompiledNetwork"]

#: Largest worlds x ground formulas matrix a compiled query evaluates at once (8 bytes each).
COMPILED_MAX_CELLS = 4_000_000


class CompiledNetwork:
    """A ground network of conjunctions, for exact marginals by vectorised enumeration.

    The semantics are those of ``EnumerationAsk`` with ``cw=True`` after the engine's
    evidence: atoms of non-query predicates that are neither given nor of a mutex predicate
    are false; every mutex block not fixed by a true atom ranges over its values not given
    false; binary atoms of query predicates that are not given range over both values. Each
    world's weight is ``exp(sum_g w_g [g true])`` over the ground formulas ``g``."""

    def __init__(
        self,
        atoms: list[str],
        predicates: list[str],
        blocks: list[list[int]],
        functional: frozenset[str],
        positive: sparse.csr_matrix,
        negative: sparse.csr_matrix,
        formulas: np.ndarray,
        weights: np.ndarray,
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
    def ground(cls, mln: Any, db: Any) -> CompiledNetwork | None:
        """Ground a materialised ``mln`` over the domains of ``db`` (a pracmln database; its
        evidence is not used); None if the network has formulas this evaluation does not
        cover."""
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
        rows: list[int] = []
        negated: list[bool] = []
        columns: list[int] = []
        gf_formulas: list[int] = []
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
        rows_a, columns_a, negated_a = (
            np.asarray(x, dtype=np.int64) for x in (rows, columns, negated)
        )

        def incidence(keep: np.ndarray) -> sparse.csr_matrix:
            return sparse.csr_matrix(
                (np.ones(int(keep.sum())), (rows_a[keep], columns_a[keep])), shape=shape
            )

        functional = frozenset(p.name for p in mln.predicates if isinstance(p, FunctionalPredicate))
        return cls(
            [str(a) for a in mrf.gndatoms],
            [a.predname for a in mrf.gndatoms],
            blocks,
            functional,
            incidence(negated_a == 0),
            incidence(negated_a == 1),
            np.asarray(gf_formulas, dtype=np.int64),
            np.asarray([weights[f] for f in gf_formulas]),
        )

    def marginals(
        self,
        evidence: Iterable[tuple[str, bool]],
        query_predicates: frozenset[str],
        wanted: Callable[[str], bool],
    ) -> dict[str, float] | None:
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
        for free in np.flatnonzero((truth < 0) & ~self.in_block):
            choices.append([([], [int(free)]), ([int(free)], [])])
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

    def value_counts(
        self,
        truth: np.ndarray,
        atoms: np.ndarray | Sequence[int],
        values: Sequence[Sequence[int]],
        n_formulas: int,
    ) -> np.ndarray:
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

"""Learning the weights of an MLN template's formulas from training databases, with pracmln.

:func:`learn_weights` checks the databases against the template's declarations
(:class:`~service.advisor.mln.model.MLNModel`), groups equal databases, and runs pracmln's
learner over the distinct ones, each counted (:func:`learn_counted`; or, ``naive=True``,
``MLN.learn`` over every database); it returns ``.mln`` text that
:class:`~service.advisor.mln.inference.MLNEngine` loads.

``MLN.learn`` grounds every training database and sums their pseudo-log-likelihoods and
gradients in Python loops over every database, variable, formula and value at every optimiser
step, once per database even when databases are equal, which qualitative abstraction makes
common. :func:`learn_counted` grounds each distinct database once, counts how often it occurs,
and (for the BPLL family) computes the objective and its gradient from the stacked sufficient
statistics with sparse matrix products; the Gaussian prior is added once, outside the sum, as
in pracmln. For the discriminative learners the statistics come from the network all databases
share, ground once (:class:`~service.advisor.mln.compiled_network.CompiledNetwork`), instead of
pracmln's grounder per database. The objective, and so the learned weights, are pracmln's.
"""

from __future__ import annotations

import io
import os
import re
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from scipy import sparse

from service.advisor.mln import pracmln_adapter as pq
from service.advisor.mln.compiled_network import CompiledNetwork
from service.advisor.mln.model import MLNInputError, MLNModel

__all__ = ["LEARNING_METHODS", "learn_counted", "learn_weights"]

#: Learning methods that work with pracmln 1.2.4 on Python 3.11 (CLL/DCLL crash on a
#: ``None`` truth value during grounding). The ``D*`` ones are discriminative and need
#: ``qpreds=[...]``.
LEARNING_METHODS: tuple[str, ...] = ("BPLL", "BPLL_CG", "DBPLL_CG", "DPLL", "LL")
_DISCRIMINATIVE = {"DBPLL_CG", "DPLL"}

# A formula line whose weight is the learning placeholder "?" (pracmln cannot evaluate "?").
_PLACEHOLDER_RE = re.compile(r"^(\s*)\?(?=\s)", re.MULTILINE)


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

    Returns pracmln ``.mln`` text, with a header comment, that ``MLNEngine`` loads.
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

    # The template's declarations check the literals; its MLN is also the one we learn on.
    model = MLNModel.parse(text, grammar, logic, searchpath)
    allowed, _ = model.check_domains(domains)
    checked: list[list[str]] = []
    for i, lits in enumerate(databases):
        try:
            truths, _ = model.check_evidence(lits, allowed)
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
    # once and counted as often as it occurs (the same objective, see learn_counted).
    distinct = Counter(map(tuple, checked))
    groups = [(lits, 1) for lits in checked] if naive else list(distinct.items())
    with pq.PRACMLN_LOCK:
        dbs = []
        for lits, _ in groups:
            db = pq.Database(model.mln)
            if extra:
                db.domain(extra)
            for atom in lits:
                db.add(atom, 1)
            dbs.append(db)
        pq.seed(seed)
        try:
            method_class = pq.LearningMethods.clazz(method_id)
            learned = (
                model.mln.learn(dbs, method_class, **params)
                if naive
                else learn_counted(model.mln, dbs, [n for _, n in groups], method_class, **params)
            )
        except pq.QueryCancelled:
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
        declared = model.predicates
        decls = "\n".join(f"{p.name}({','.join(declared[p.name])})" for p in missing)
        body = body.replace("// formulas\n", f"{decls}\n\n// formulas\n", 1)
    body = re.sub(r"\n{3,}", "\n\n", body)
    header = (
        f"// Learned by service.advisor.mln.weight_learning.learn_weights: method={method_id}, "
        f"databases={len(checked)} ({len(distinct)} distinct), pracmln {pq.PRACMLN_VERSION}, "
        f"seed={seed}\n"
    )
    return header + body


#: Learners whose objective is ``BPLL._f``/``_grad`` over their sufficient statistics.
_PSEUDO_LIKELIHOOD = (pq.BPLL, pq.BPLL_CG, pq.DPLL, pq.DBPLL_CG)


class _Stacked(NamedTuple):
    """The sufficient statistics of all databases: a row per database, variable and value."""

    matrix: sparse.csr_matrix  # rows x formulas: true groundings
    row_weight: np.ndarray  # the count of the row's database
    is_true: np.ndarray  # whether the row's value is the variable's value in the database
    var_start: np.ndarray  # first row of each variable


class _CountedDatabaseLearner(pq.MultipleDatabaseLearner):
    """pracmln's multi-database learner over distinct databases, each counted as often as it
    occurs, with the pseudo-likelihood of the BPLL family computed by sparse matrix products.

    The objective only needs each learner's sufficient statistics
    (``_stat[formula][variable][value]``, how many groundings of a formula a value of a
    variable makes true), so they are stacked once into a matrix ``N`` (a row per database,
    variable and value; a column per formula). Then, with ``c`` the database counts,
    ``s = N w`` and ``p`` the softmax of ``s`` within each variable:
    ``f = sum c log p[true value]`` and ``grad = N^T (c ([true value] - p))``, which is
    pracmln's ``BPLL._pl``/``_f``/``_grad`` summed over the databases (``DPLL``, the
    discriminative one, keeps only the query predicates' variables). For the discriminative
    learners the statistics are evaluated on the network all databases share, ground once
    (:meth:`CompiledNetwork.value_counts`), not by pracmln's grounder per database. Other
    learners and MLNs with hard formulas fall back to pracmln's own code, weighted by the
    counts.
    """

    def __init__(
        self, mln: Any, dbs: list[Any], counts: list[int], method: type, **params: Any
    ) -> None:
        self.counts = np.asarray(counts, dtype=float)
        self._stacked: _Stacked | None = None
        super().__init__(mln, dbs, method, **params)

    def _prepare(self) -> None:
        vectorised = all(type(lrn) in _PSEUDO_LIKELIHOOD for lrn in self.learners) and not any(
            f.weight == pq.HARD for f in self.mln.formulas
        )
        network = self._network() if vectorised else None
        if network is None:
            super()._prepare()  # each learner grounds its database and counts its statistics
        self._stacked = self._stack(network) if vectorised else None

    def _network(self) -> CompiledNetwork | None:
        """The network all databases share (the MLN is materialised over all of them), when
        the statistics can come from it: discriminative learners (only the query
        predicates' variables count) and databases that give every atom a value."""
        if not all(isinstance(lrn, pq.DPLL) for lrn in self.learners) or any(
            None in lrn.mrf.evidence for lrn in self.learners
        ):
            return None
        domains = pq.Database(self.mln)
        for db in self.dbs:
            for domain, values in db.domains.items():
                domains.domain({domain: list(values)})
        network = CompiledNetwork.ground(self.mln, domains)
        atoms = {str(a) for lrn in self.learners for a in lrn.mrf.gndatoms}
        return network if network is not None and atoms <= network.index.keys() else None

    def _stack(self, network: CompiledNetwork | None) -> _Stacked:
        """The stacked statistics: counted by pracmln's grounder for each learner, or, with
        a ``network``, by evaluating its ground formulas (the same counts)."""
        rows: list[int] = []
        cols: list[int] = []
        vals: list[int] = []
        row_weight: list[float] = []
        is_true: list[bool] = []
        var_start: list[int] = []
        n_formulas = len(self.mln.formulas)
        for count, learner in zip(self.counts, self.learners, strict=True):
            epreds = set(learner.epreds) if isinstance(learner, pq.DPLL) else set()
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
                counts = network.value_counts(
                    truth,
                    position[[a.idx for a in var.gndatoms]],
                    [value for _, value in var.itervalues()],
                    n_formulas,
                )
                value_rows, formula_cols = np.nonzero(counts)
                rows += (first_row[var.idx] + value_rows).tolist()
                cols += formula_cols.tolist()
                vals += counts[value_rows, formula_cols].tolist()
        shape = (len(row_weight), n_formulas)
        matrix = sparse.csr_matrix((vals, (rows, cols)), shape=shape)
        return _Stacked(matrix, np.asarray(row_weight), np.asarray(is_true), np.asarray(var_start))

    @staticmethod
    def _log_p(stacked: _Stacked, w: Any) -> tuple[np.ndarray, np.ndarray]:
        """Per-row log-probability and probability of each value given the others."""
        s = stacked.matrix @ np.asarray(w, dtype=float)
        top = np.maximum.reduceat(s, stacked.var_start)
        sizes = np.diff(np.append(stacked.var_start, len(s)))
        shifted = s - np.repeat(top, sizes)
        log_z = np.log(np.add.reduceat(np.exp(shifted), stacked.var_start))
        log_p = shifted - np.repeat(log_z, sizes)
        return log_p, np.exp(log_p)

    def _f(self, w: Any) -> float:
        stacked = self._stacked
        if stacked is None:
            return sum(c * lrn._f(w) for c, lrn in zip(self.counts, self.learners, strict=True))
        log_p, _ = self._log_p(stacked, w)
        return float(np.sum(stacked.row_weight[stacked.is_true] * log_p[stacked.is_true]))

    def _grad(self, w: Any) -> Any:
        stacked = self._stacked
        if stacked is None:
            return sum(c * lrn._grad(w) for c, lrn in zip(self.counts, self.learners, strict=True))
        _, p = self._log_p(stacked, w)
        return stacked.matrix.T @ (stacked.row_weight * (stacked.is_true - p))

    def _hessian(self, w: Any) -> Any:
        return sum(c * lrn._hessian(w) for c, lrn in zip(self.counts, self.learners, strict=True))


def learn_counted(mln: Any, dbs: list[Any], counts: list[int], method: type, **params: Any) -> Any:
    """``mln.learn(dbs repeated by counts, method)`` grounding each database once.

    What ``MLN.learn`` does for several databases, minus what this project never uses
    (database files, probability constraints): materialise the MLN over the databases, run
    the learner, return the materialised MLN (a pracmln ``MLN``) with the learned weights.
    """
    learned = mln.materialize(*dbs)
    learned.weights = _CountedDatabaseLearner(learned, dbs, counts, method, **params).run(**params)
    return learned

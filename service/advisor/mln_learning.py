"""Learning the weights of an MLN template's formulas from training databases, with pracmln.

:func:`learn_weights` checks the databases against the template's declarations
(:class:`~service.advisor.mln_model.MLNModel`), groups equal databases, and runs pracmln's
learner through :func:`~service.advisor.counted_learning.learn_counted` (or, ``naive=True``,
``MLN.learn`` over every database); it returns ``.mln`` text that
:class:`~service.advisor.mln_engine.MLNEngine` loads.
"""

from __future__ import annotations

import io
import os
import re
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from service.advisor import pracmln_quirks as pq
from service.advisor.counted_learning import learn_counted
from service.advisor.mln_model import MLNInputError, MLNModel

__all__ = ["LEARNING_METHODS", "learn_weights"]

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
    # once and counted as often as it occurs (the same objective, see counted_learning).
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
        f"// Learned by service.advisor.mln_learning.learn_weights: method={method_id}, "
        f"databases={len(checked)} ({len(distinct)} distinct), pracmln {pq.PRACMLN_VERSION}, "
        f"seed={seed}\n"
    )
    return header + body

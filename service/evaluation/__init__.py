"""The evaluation harness (``affirl evaluate``): cross-validated intent recognition.

Protocols: ``loso`` trains on every subject but one and tests on that one, for each subject;
with a single subject it falls back to leave-one-demonstration-out (``lodo``) and says so.

Levels: ``symbolic`` reads the ground-truth segments and labels (the paper's assumptions
2-4); ``qualitative`` reads only the per-frame relations and ``metric`` only the frames:
SCAE segments them and the MLN infers actions and affordances. Below the symbolic level the
MLN of a fold is learned from labelled segments of that fold's training demonstrations only
(under ``lodo``, from the other ``mln_folds`` groups of them, so a test demonstration's labels
are never read and the MLN is learned a handful of times rather than once per video); under
``split`` (``train=``), from the training set. Every result carries the plain baseline of its
level on the same folds (:mod:`service.baselines`).

:mod:`~service.evaluation.folds` plans the folds, :mod:`~service.evaluation.fitting` fits and
ranks each (with the per-fold MLNs of :mod:`~service.evaluation.fold_networks`) and
:mod:`~service.evaluation.summary` reports; :func:`evaluate` composes them.
"""

from __future__ import annotations

from collections.abc import Sequence

from tqdm import tqdm

from service.advisor.ontology import OntologyKB
from service.demonstration import Demonstration
from service.evaluation.fitting import fit_fold, prepare_folds, shown_model
from service.evaluation.folds import plan_folds, unoffered_notes
from service.evaluation.options import EvaluationOptions
from service.evaluation.summary import EvaluationResult, summarise


def evaluate(
    demos: Sequence[Demonstration],
    options: EvaluationOptions | None = None,
    *,
    train: Sequence[Demonstration] | None = None,
    ontology: OntologyKB | None = None,
) -> EvaluationResult:
    """Cross-validated recognition accuracy of ``options.method`` at ``options.level``, with
    the plain nearest-neighbour baseline of the level on the same folds.

    ``train``: learn from these demonstrations (the MLN too, below the symbolic level) and
    test on ``demos``, one fold (protocol ``split``), instead of cross-validating ``demos``.
    """
    options = options or EvaluationOptions()
    plan = plan_folds(demos, options, train)
    ontology = ontology or OntologyKB.load(world=options.world)
    notes = plan.notes + unoffered_notes(plan, options.level, ontology)
    inputs = prepare_folds(plan, options, ontology)
    desc = f"{plan.protocol}/{options.level}/{options.method}"
    total = sum(map(len, plan.tests))
    with tqdm(total=total, desc=desc, disable=not options.progress, unit="demo") as bar:
        outcomes = [fit_fold(inputs, k, options, bar) for k in range(len(plan.tests))]
    requested = options.protocol if train is None and plan.protocol != options.protocol else None
    return summarise(plan, options, outcomes, notes, shown_model(inputs, options), requested)

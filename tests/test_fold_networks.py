"""Tests of the per-fold MLNs of an evaluation (service.evaluation.fold_networks): learned
in parallel or one by one alike, cached on disk."""

from functools import partial

from service.advisor.mln.evidence import object_properties
from service.advisor.mln.from_demonstrations import learn_into
from service.evaluation import fold_networks


def _head(demo, last_frame: int):
    """The demonstration's first frames: a training set small enough to learn in seconds."""
    return demo.model_copy(
        update={
            "segments": [s for s in demo.segments if s.end <= last_frame],
            "relations": [r for r in demo.relations if r.frame <= last_frame],
        }
    )


def test_folds_learned_in_parallel_are_those_learned_one_by_one(
    sample, ontology, tmp_path, monkeypatch
):
    monkeypatch.setenv("AFFIRL_CACHE", str(tmp_path / "cache"))
    labelled = [d for d in sample if d.segments and d.relations]
    folds = [[_head(labelled[0], 120)], [_head(labelled[1], 120)]]
    fold_networks.learn_folds(ontology, folds, jobs=2, progress=False)
    folders = [fold_networks.fold_folder(f) for f in folds]
    assert all(
        (f / "action.learned.mln").exists() and (f / "affordance.learned.mln").exists()
        for f in folders
    )
    # the same fold learned here, in this process, gives the same networks
    alone = tmp_path / "alone"
    learn_into(folds[0], partial(object_properties, ontology), alone)
    for name in ("action.learned.mln", "affordance.learned.mln"):
        assert (alone / name).read_text() == (folders[0] / name).read_text()

    # cached folds are not learned again
    def no_learning(*args, **kwargs):
        raise AssertionError("learned a cached fold again")

    monkeypatch.setattr(fold_networks, "learn_into", no_learning)
    fold_networks.learn_folds(ontology, folds, jobs=2, progress=False)
    learned = fold_networks.learned_advisor(ontology, folds[1])
    assert learned.reasoner.action_engine.text == (folders[1] / "action.learned.mln").read_text()

import json

import pytest

from service.evaluation import evaluate, folds_of, write_json
from service.plots import evaluation_plots


@pytest.fixture(scope="module")
def result(sample):
    return evaluate(sample, protocol="loso", level="symbolic", method="likelihood",
                    progress=False)


def test_single_subject_falls_back_to_leave_one_out_and_says_so(result):
    assert result.protocol == "lodo"
    assert any("leave-one-demonstration-out" in n for n in result.notes)
    assert len(result.folds) == result.n == 28 and result.skipped == 3  # having_meal: no labels


def test_counts_are_consistent(result):
    assert sum(r["n"] for r in result.per_intent.values()) == result.n
    assert sum(sum(row.values()) for row in result.confusion.values()) == result.n
    correct = sum(r["correct"] for r in result.per_intent.values())
    assert result.accuracy == pytest.approx(correct / result.n)
    assert all(result.confusion[t].get(t, 0) == r["correct"] for t, r in result.per_intent.items())


def test_json_has_the_documented_keys(result, tmp_path):
    path = tmp_path / "out.json"
    write_json(result, path)
    data = json.loads(path.read_text())
    for key in ("protocol", "level", "method", "n", "skipped", "accuracy", "per_intent",
                "confusion", "folds"):
        assert key in data
    assert set(data["folds"][0]) >= {"test", "n", "accuracy"}


def test_plots_are_written(result, tmp_path):
    paths = evaluation_plots(result, tmp_path)
    assert len(paths) == 3
    assert all(p.stat().st_size > 5000 and p.read_bytes()[:4] == b"\x89PNG" for p in paths)


def test_loso_folds_follow_subjects(sample):
    demos = [d.model_copy(update={"subject": f"S{i % 3}"}) for i, d in enumerate(sample)]
    protocol, folds = folds_of(demos, "loso")
    assert protocol == "loso" and len(folds) == 3
    for fold in folds:
        assert len({demos[i].subject for i in fold}) == 1


def test_unknown_level_is_refused(sample):
    with pytest.raises(ValueError, match="unknown level"):
        evaluate(sample, level="pixels", progress=False)

import json
import math

import pytest

from service import early
from service.early import EARLY_FRACTIONS, EarlyAnswer, decided_fraction, early_summary, prefix
from service.evaluation import evaluate
from service.evaluation.folds import folds_of
from service.evaluation.options import EvaluationOptions
from service.evaluation.summary import LeftOutAnswer, open_set_summary, write_json
from service.plots import (
    PANEL_COLUMNS,
    TOP_FEATURES,
    calibration_figure,
    early_figure,
    evaluation_plots,
    reward_weights_figure,
)
from service.recognizer import IntentRecognizer
from service.scae.engine import SCAE, LevelUnavailable
from service.worlds import load_world


@pytest.fixture(scope="module")
def result(sample, ontology):
    return evaluate(
        sample,
        EvaluationOptions(
            protocol="loso",
            level="symbolic",
            method="likelihood",
            progress=False,
            early=True,  # ranks prefixes besides; the whole demonstrations as without it
        ),
        ontology=ontology,
    )


def test_two_subjects_make_two_folds_each_beside_the_baseline(result):
    assert result.protocol == "loso"
    assert [(f["test"], f["train"], f["n"]) for f in result.folds] == [
        ("Subject1", ["Subject3"], 28),
        ("Subject3", ["Subject1"], 28),
    ]
    assert result.n == 56 and result.skipped == 6  # having_meal: no labels
    for fold in result.folds:
        assert fold["accuracy"] == fold["correct"] / fold["n"]
        assert fold["baseline_accuracy"] == fold["baseline_correct"] / fold["n"]
    table = result.table()
    assert "1-NN over label bags" in table and "Subject3" in table.splitlines()[3]


def test_the_label_bag_baseline_is_the_reference_one(result):
    # the reference script (cosine 1-NN over label bags and their bigrams, one subject
    # learning from the other) gets 51 of the 56 labelled videos
    assert sum(f["baseline_correct"] for f in result.folds) == 51


def test_single_subject_falls_back_to_leave_one_out_and_says_so(sample, ontology):
    subject1 = [d for d in sample if d.subject == "Subject1"]
    result = evaluate(
        subject1,
        EvaluationOptions(
            protocol="loso",
            level="symbolic",
            method="ahp",
            progress=False,
            # the protocol is under test, not the confidence: 28 folds need not calibrate
            recognizer=lambda: IntentRecognizer(method="ahp", calibrate=False),
        ),
        ontology=ontology,
    )
    assert result.protocol == "lodo" and result.requested == "loso"
    assert result.protocol_text.startswith("loso requested; lodo")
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
    for key in (
        "protocol",
        "level",
        "method",
        "n",
        "skipped",
        "accuracy",
        "per_intent",
        "confusion",
        "folds",
    ):
        assert key in data
    assert set(data["folds"][0]) >= {"test", "n", "accuracy"}


def test_the_shown_weights_say_which_demonstrations_they_come_from(result):
    assert result.requested is None  # loso, as asked
    assert result.weights_from == (
        "learned from all 56 evaluated demonstrations (Subject1, Subject3), "
        "not from one fold's training set"
    )


def test_the_evaluation_reports_how_sure_its_answers_were(result):
    """Every prediction carries its confidence and whether it is decided, as /recognize
    answers; the summary has the calibration error, the decided share and how many of the
    decided are right, which the table prints."""
    assert all(p.confidence is not None and 0 <= p.confidence <= 1 for p in result.predictions)
    assert all(p.decided == (p.undecided is None) for p in result.predictions)
    calibration = result.calibration
    decided = [p for p in result.predictions if p.decided]
    assert calibration["decided"] == len(decided)
    assert calibration["decided_right"] == sum(p.correct for p in decided)
    assert 0 <= calibration["ece"] <= 1
    assert sum(b["n"] for b in calibration["reliability"]) == result.n
    assert "expected calibration error" in result.table()


def test_plots_are_written(result, tmp_path):
    paths = evaluation_plots(result, tmp_path)
    names = [p.name for p in paths]
    assert names[-1] == "symbolic_likelihood_early.png" and len(paths) == 5
    assert "symbolic_likelihood_calibration.png" in names
    assert all(p.stat().st_size > 5000 and p.read_bytes()[:4] == b"\x89PNG" for p in paths)


@pytest.mark.parametrize("n_intents", [1, 4, 7])
def test_the_reward_charts_show_each_intents_leading_features_on_one_scale(result, n_intents):
    weights = dict(sorted(result.intent_weights.items())[:n_intents])
    fig = reward_weights_figure(weights, "t", result.weights_from, "the JSON")
    assert [ax.get_title() for ax in fig.axes] == sorted(weights)
    for ax, intent in zip(fig.axes, sorted(weights), strict=True):
        named = [t.get_text() for t in ax.get_yticklabels()]
        assert 0 < len(named) <= TOP_FEATURES and set(named) <= set(weights[intent])
    assert all(ax.get_xlim() == fig.axes[-1].get_xlim() for ax in fig.axes)
    # the weight scale is named under the bottom panel of every column
    columns = min(PANEL_COLUMNS, n_intents)
    assert [ax.get_xlabel() for ax in fig.axes[-columns:]] == ["reward weight"] * columns


def test_loso_folds_follow_subjects(sample):
    demos = [d.model_copy(update={"subject": f"S{i % 3}"}) for i, d in enumerate(sample)]
    protocol, folds = folds_of(demos, "loso")
    assert protocol == "loso" and len(folds) == 3
    for fold in folds:
        assert len({demos[i].subject for i in fold}) == 1


def test_unknown_level_and_no_jobs_are_refused(sample):
    with pytest.raises(ValueError, match="unknown level"):
        EvaluationOptions(level="pixels", progress=False)
    with pytest.raises(ValueError, match="jobs must be at least 1"):
        EvaluationOptions(level="qualitative", jobs=0, progress=False)


def test_a_level_the_data_lacks_names_the_levels_it_has(sample):
    labels_only = [d.model_copy(update={"relations": []}) for d in sample]
    with pytest.raises(
        ValueError,
        match=r"nothing to cross-validate; these could be "
        r"evaluated with --level symbolic \(56\)$",
    ):
        evaluate(labels_only, EvaluationOptions(level="qualitative", progress=False))


def test_a_training_set_of_its_own_is_the_cross_subject_fold(sample, ontology, result):
    subject1 = [d for d in sample if d.subject == "Subject1"]
    subject3 = [d for d in sample if d.subject == "Subject3"]
    symbolic = EvaluationOptions(level="symbolic", progress=False)
    split = evaluate(subject3, symbolic, train=subject1, ontology=ontology)
    assert split.protocol == "split" and len(split.folds) == 1
    assert split.folds[0]["train"] == ["Subject1"] and split.folds[0]["n"] == 28
    fold = next(f for f in result.folds if f["test"] == "Subject3")
    assert split.folds[0] | {"test": fold["test"]} == fold
    assert [p.predicted for p in split.predictions] == [
        p.predicted for p in result.predictions if p.subject == "Subject3"
    ]
    # the test demonstrations among the training ones are said not to be held out
    leaky = evaluate(subject3, symbolic, train=sample, ontology=ontology)
    assert any("28 test demonstrations are among the training ones" in n for n in leaky.notes)
    with pytest.raises(ValueError, match="no training demonstration carries an intent"):
        evaluate(
            subject3,
            symbolic,
            train=[d.model_copy(update={"segments": None}) for d in subject1],
            ontology=ontology,
        )


def test_early_ranks_every_fraction_and_the_whole_one_as_the_plain_evaluation(result):
    early = result.early
    assert early["fractions"] == list(EARLY_FRACTIONS) and early["n"] == result.n
    assert len(early["accuracy"]) == len(early["correct"]) == len(EARLY_FRACTIONS)
    assert early["accuracy"][-1] == result.accuracy
    assert early["correct"] == [round(a * result.n) for a in early["accuracy"]]
    assert set(early["per_demonstration"]) == {p.id for p in result.predictions}
    for p in result.predictions:
        tops = early["per_demonstration"][p.id]
        assert len(tops) == len(EARLY_FRACTIONS)
        assert (tops[-1]["top"] == p.intent) == p.correct
        # the whole demonstration's answer is the plain evaluation's, confidence and all
        assert (tops[-1]["confidence"], tops[-1]["decided"]) == (p.confidence, p.decided)
    assert "median fraction observed" in result.table()
    assert json.loads(json.dumps(result.to_json()))["early"]["n"] == result.n


def test_a_symbolic_prefix_is_the_first_labelled_segments(sample):
    demo = next(d for d in sample if d.segments and len(d.segments) >= 10)
    full = SCAE(None).trajectory(demo, "symbolic")
    parts = early.prefix_trajectories(full, demo, "symbolic", None, EARLY_FRACTIONS, load_world())
    n = len(demo.segments)
    assert [len(t.steps) for t in parts] == [math.ceil(round(f * n, 6)) for f in EARLY_FRACTIONS]
    assert parts[-1] is full and parts[0].steps == full.steps[: len(parts[0].steps)]
    assert early.head_count(range(30), 0.1) == 3 and early.head_count(range(3), 0.1) == 1


def test_below_the_symbolic_level_a_prefix_is_the_first_frames_without_labels(sample):
    demo = next(d for d in sample if d.segments and d.relations)
    half = prefix(demo, 0.5)
    assert half.segments is None and half.intent is None
    assert half.relations == demo.relations[: math.ceil(len(demo.relations) / 2)]

    class FewFrames:
        """An SCAE that infers nothing from fewer than a third of the relation frames."""

        def trajectory(self, cut, level):
            if len(cut.relations) < len(demo.relations) / 3:
                raise LevelUnavailable("too few frames")
            return SCAE(None).trajectory(demo, "symbolic")

    full = SCAE(None).trajectory(demo, "symbolic")
    parts = early.prefix_trajectories(
        full, demo, "qualitative", FewFrames(), EARLY_FRACTIONS, load_world()
    )
    assert parts[:2] == [None, None] and parts[-1] is full
    assert early.top_of(None, "likelihood", None).top is None  # counted wrong, not ranked


def test_the_decided_fraction_is_where_the_top_intent_becomes_right_and_stays_right():
    fractions = (0.1, 0.25, 0.5, 0.75, 1.0)
    assert decided_fraction(fractions, [True, False, True, True, True]) == 0.5
    assert decided_fraction(fractions, [True] * 5) == 0.1
    assert decided_fraction(fractions, [True, True, True, True, False]) is None
    truth = {"a": "x", "b": "x", "c": "y", "d": "y"}
    seen = {
        "a": ["x", "x", "x", "x", "x"],  # decided at 0.1
        "b": [None, "y", "x", "x", "x"],  # at 0.5
        "c": ["y", "x", "tie:x+y", "y", "y"],  # at 0.75 (a tie is not right)
        "d": ["y", "y", "y", "y", "x"],  # never: counted as 1.0
    }
    # decided from 0.5 on, whatever the top: decided answers right are counted apart
    answers = {
        i: [EarlyAnswer(top, 0.95, k >= 2) for k, top in enumerate(tops)]
        for i, tops in seen.items()
    }
    summary = early_summary(fractions, truth, answers)
    assert summary["correct"] == [3, 2, 3, 4, 3]
    assert summary["accuracy"] == [0.75, 0.5, 0.75, 1.0, 0.75]
    assert summary["decided"] == [0, 0, 4, 4, 4]
    assert summary["decided_accuracy"] == [None, None, 0.75, 1.0, 0.75]
    assert summary["median_decided_fraction"] == (0.5 + 0.75) / 2
    assert summary["never_decided"] == 1
    assert [a["top"] for a in summary["per_demonstration"]["c"]] == seen["c"]


def test_the_early_figure_draws_a_line_per_run_beside_its_baseline(result):
    fig = early_figure([result])
    ax = fig.axes[0]
    lines = ax.get_lines()
    assert list(lines[0].get_ydata()) == [100 * a for a in result.early["accuracy"]]
    assert lines[1].get_ydata()[0] == 100 * result.baseline_accuracy


def test_the_calibration_figure_draws_the_reliability_bins_under_a_whole_title(result):
    fig = calibration_figure(result)
    ax = fig.axes[0]
    bins = result.calibration["reliability"]
    assert [round(p.get_height(), 9) for p in ax.patches] == [round(b["accuracy"], 9) for b in bins]
    renderer = fig.canvas.get_renderer()
    title = ax.title.get_window_extent(renderer)
    page = fig.bbox
    assert page.x0 <= title.x0 and title.x1 <= page.x1 and title.y1 <= page.y1


def test_the_open_set_summary_counts_left_out_intents_apart_from_the_others():
    answers = [
        LeftOutAnswer("a", "a", True, False),  # a left-out intent's video: none of these
        LeftOutAnswer("a", "a", False, False),  # ... named as another
        LeftOutAnswer("a", "b", False, True),  # a known intent's, right
        LeftOutAnswer("a", "b", True, True),  # right, but refused by the open-set rule
    ]
    summary = open_set_summary(answers)
    assert (summary["novel"], summary["none_of_these"], summary["none_of_these_share"]) == (
        2,
        1,
        0.5,
    )
    assert summary["accuracy_without_rule"] == 1.0 and summary["accuracy_with_rule"] == 0.5
    assert summary["per_intent"] == {"a": {"n": 2, "none_of_these": 1}}

"""The evaluation's and the model store's figures stand alone, read without the docs: asserted on
the matplotlib Figure objects, not on pixels."""

import matplotlib.colors as mcolors
import numpy as np
import pytest

from service.api.services.models import _trained_from
from service.evaluation.summary import EvaluationResult, Prediction
from service.models import train_model
from service.plots import (
    PALETTE,
    TOP_FEATURES,
    early_figure,
    intent_scores_figure,
    reward_weights_figure,
)

INTENTS = [f"intent_{k}" for k in range(10)]  # CAD-120 has ten: more than the palette


def prediction(i: int, truth: str, predicted: str) -> Prediction:
    scores = {intent: 0.02 for intent in INTENTS}
    scores[predicted] = 1 - 0.02 * (len(INTENTS) - 1)
    return Prediction(f"d{i}", "S1", truth, predicted, [], truth == predicted, scores)


def result(protocol: str = "lodo", requested: str | None = "loso") -> EvaluationResult:
    predictions = [
        prediction(0, "intent_0", "intent_0"),
        prediction(1, "intent_0", "intent_3"),  # wrong
        prediction(2, "intent_9", "intent_9"),
    ]
    return EvaluationResult(
        protocol=protocol,
        level="symbolic",
        method="ahp",
        n=3,
        skipped=0,
        accuracy=2 / 3,
        per_intent={},
        confusion={},
        folds=[],
        predictions=predictions,
        requested=requested,
        weights_from="learned from all 3 evaluated demonstrations (S1)",
    )


def weights() -> dict[str, dict[str, float]]:
    return {
        "cleaning": {"Cup:movable": 0.5, "Cup:pourable": -0.25},
        "eating": {"Cup:movable": -2.0, "Cup:pourable": 0.1},
        "stacking": {"Cup:movable": 0.0, "Cup:pourable": 0.05},
    }


def test_reward_figure_says_where_the_weights_come_from_on_one_scale():
    fig = reward_weights_figure(
        weights(), "Learned reward weights", "from fold X's training set", "the JSON"
    )
    suptitle = fig.get_suptitle()
    assert "Learned reward weights" in suptitle and "from fold X's training set" in suptitle
    assert "on the same scale in every panel" in suptitle and "every weight: the JSON" in suptitle
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == ["cleaning", "eating", "stacking"]
    assert len({ax.get_xlim() for ax in axes}) == 1  # shared, so small weights look small
    low, high = axes[0].get_xlim()
    assert low <= -2.0 and high >= 0.5
    assert all(ax.get_xlabel() == "reward weight" for ax in axes)
    # the two colours and the dashed line are explained
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "weight > 0 (the intent seeks it)",
        "weight < 0 (the intent avoids it)",
        "the intent's median weight",
    ]


def _extents(texts, renderer):
    return [t.get_window_extent(renderer) for t in texts if t.get_visible() and t.get_text()]


def _drawn_x_labels(ax):
    """The x tick labels drawn: matplotlib keeps labels for ticks beyond the limits, undrawn."""
    low, high = ax.get_xlim()
    return [
        label
        for tick, label in zip(ax.get_xticks(), ax.get_xticklabels(), strict=True)
        if low <= tick <= high
    ]


def test_reward_figure_reads_with_hundreds_of_features():
    """A model's figure (9 intents, 270 features): per intent only the features that depart
    most from its median, named horizontally; no label overlaps another or leaves the
    figure, and the title is whole (it was cut at both edges, the x labels a smear)."""
    rng = np.random.default_rng(0)
    names = [f"MicrowaveOven:feature_{k}|after" for k in range(270)]
    intents = {f"intent_number_{i}": rng.normal(-0.5, 0.3, len(names)) for i in range(9)}
    model = {i: dict(zip(names, v.tolist(), strict=True)) for i, v in intents.items()}
    source = "learned from the model's 56 training demonstrations " * 6  # a long line
    fig = reward_weights_figure(model, "Reward weights of model m", source, "GET /models/m")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    whole = fig.bbox
    labels = []
    for ax, values in zip(fig.axes, (intents[i] for i in sorted(intents)), strict=True):
        shown = [t.get_text() for t in ax.get_yticklabels()]
        assert len(shown) == TOP_FEATURES  # bounded, whatever the number of features
        departure = np.abs(values - np.median(values))
        assert shown[0] == names[int(np.argmax(departure))]  # the largest first
        labels += _extents(ax.get_yticklabels() + _drawn_x_labels(ax), renderer)
        labels += _extents([ax.title, ax.xaxis.label], renderer)
    for k, box in enumerate(labels):
        assert whole.x0 <= box.x0 and box.x1 <= whole.x1 and whole.y0 <= box.y0
        assert not any(box.overlaps(other) for other in labels[k + 1 :]), box
    title = fig._suptitle.get_window_extent(renderer)
    assert whole.x0 <= title.x0 and title.x1 <= whole.x1 and title.y1 <= whole.y1
    assert not any(title.overlaps(box) for box in labels)
    legend = fig.legends[0].get_window_extent(renderer)
    assert not any(legend.overlaps(box) for box in labels)


def test_intent_scores_mark_predicted_and_true_intent_on_a_0_to_1_scale():
    fig = intent_scores_figure(result())
    (ax,) = fig.axes
    ticks = list(ax.get_yticks())
    assert ticks[0] == 0 and 1 in ticks and ax.get_ylim() == (0, 1)
    marks = {c.get_label(): c.get_offsets() for c in ax.collections}
    predicted, true = marks["predicted intent"], marks["true intent"]
    assert len(predicted) == len(true) == 3
    # on the wrong one (d1, second bar) the marks are on different segments
    assert predicted[1][1] != true[1][1]
    assert predicted[0][1] == pytest.approx(true[0][1]) and predicted[2][1] == pytest.approx(
        true[2][1]
    )
    # the predicted intent's segment is the tall one: its middle above half the bar
    assert predicted[0][1] > 0.4
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"predicted intent", "true intent", *INTENTS} <= set(legend)
    assert [t.get_text() for t in ax.get_xticklabels()][1] == "intent_0 d1 ✗"


def test_intent_colours_come_from_the_colour_blind_safe_palette_and_never_repeat():
    fig = intent_scores_figure(result())
    (ax,) = fig.axes
    looks = {}
    for container in ax.containers:
        patch = container.patches[0]
        looks[container.get_label()] = (mcolors.to_hex(patch.get_facecolor()), patch.get_hatch())
    assert sorted(looks) == INTENTS
    assert {colour for colour, _ in looks.values()} <= {c.lower() for c in PALETTE}
    assert len(set(looks.values())) == len(INTENTS)  # past eight, hatched


def test_titles_say_the_protocol_used_and_the_one_requested():
    fallback = intent_scores_figure(result()).axes[0].get_title()
    assert "loso requested; lodo (leave one demonstration out) used" in fallback
    assert "because the data has a single subject" in fallback
    plain = intent_scores_figure(result("loso", None)).axes[0].get_title()
    assert "loso (leave one subject out)" in plain and "requested" not in plain
    assert "3 test demonstrations, 66.7% right" in plain and "symbolic level, ahp" in plain
    early = result()
    early.early = {"fractions": [0.5, 1.0], "accuracy": [0.5, 0.67]}
    assert "loso requested" in early_figure([early]).axes[0].get_title()


def test_a_stored_models_reward_figure_names_its_training_set(sample):
    model = train_model(sample[:12], None, model_id="m", levels=["symbolic"])
    text = _trained_from(model, "symbolic")
    trained = model.training["levels"]["symbolic"]
    assert f"the model's {trained['demonstrations']} training demonstrations" in text
    assert "Subject3" in text and model.training["data_sha256"][:16] in text
    assert "not a cross-validation fold" in text
    older = train_model(sample[:12], None, model_id="m", levels=["symbolic"])
    older.training = {}
    assert "not recorded" in _trained_from(older, "symbolic")

"""Figures of an evaluation (matplotlib, PNG): learned rewards, intent scores, confusion, and
accuracy against the fraction of each test demonstration observed (``--early``)."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display on servers and CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from service.evaluation.summary import EvaluationResult  # noqa: E402

# Okabe and Ito's colour-blind-safe palette (black left for the marks); a second round of
# intents takes the same colours hatched, so no two intents look alike
PALETTE = ("#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7", "#999999")
HATCHES = ("", "//", "..", "xx")
POSITIVE, NEGATIVE = "#0072B2", "#D55E00"  # blue and vermillion: apart for every reader


def _title(result: EvaluationResult, what: str) -> str:
    tag = " — SYNTHETIC DATA" if result.synthetic else ""
    return f"{what} ({result.level} level, {result.method}; {result.protocol_text}){tag}"


# Per intent: what a reader takes in at a glance (hundreds of features do not fit an axis
# readably); every weight is in the JSON the figure names.
TOP_FEATURES = 8
PANEL_COLUMNS = 3


def reward_weights(
    weights: Mapping[str, Mapping[str, float]], path: Path, title: str, source: str, table: str
) -> Path:
    """Each intent's reward weights that matter most (paper Figure 4a, cut to what reads)."""
    fig = reward_weights_figure(weights, title, source, table)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def reward_weights_figure(
    weights: Mapping[str, Mapping[str, float]], title: str, source: str, table: str
) -> plt.Figure:
    """One panel per intent, in a grid on one weight scale: the TOP_FEATURES features whose
    weights depart most from the intent's median weight, largest departure first, as bars
    named beside them, with the median dashed. MLIRL leaves the features an intent's
    demonstrations never activate near one common weight, the median; what the recognizer
    tells intents apart by is what departs from it. ``source`` says which demonstrations
    the weights were learned from, ``table`` where every weight is."""
    intents = sorted(weights)
    columns = min(PANEL_COLUMNS, max(1, len(intents)))
    rows = max(1, -(-len(intents) // columns))
    fig, axes = plt.subplots(
        rows,
        columns,
        figsize=(5.6 * columns, (0.24 * TOP_FEATURES + 0.9) * rows + 2.0),
        squeeze=False,
        sharex=True,
        layout="constrained",
    )
    features = 0
    for ax, intent in zip(axes.flat, intents, strict=False):
        names = list(weights[intent])
        values = np.array([weights[intent][f] for f in names])
        features = max(features, len(names))
        median = float(np.median(values)) if len(values) else 0.0
        top = np.argsort(-np.abs(values - median), kind="stable")[:TOP_FEATURES]
        y = np.arange(len(top))
        ax.barh(y, values[top], color=np.where(values[top] >= 0, POSITIVE, NEGATIVE))
        ax.axvline(0, color="black", linewidth=0.6)
        ax.axvline(median, color="black", linewidth=0.9, linestyle="--")
        ax.set_yticks(y, [names[i] for i in top], fontsize=7)
        ax.set_ylim(TOP_FEATURES - 0.5, -0.5)  # the largest departure on top, panels alike
        ax.set_title(intent, fontsize=9)
        ax.tick_params(axis="x", labelsize=7, labelbottom=True)
        ax.grid(axis="x", color="#dddddd", linewidth=0.5)
        ax.set_axisbelow(True)
    for ax in axes.flat[len(intents) :]:
        fig.delaxes(ax)
    for ax in fig.axes[-columns:]:
        ax.set_xlabel("reward weight", fontsize=8)
    fig.legend(
        handles=[
            Patch(color=POSITIVE, label="weight > 0 (the intent seeks it)"),
            Patch(color=NEGATIVE, label="weight < 0 (the intent avoids it)"),
            Line2D([], [], color="black", linestyle="--", label="the intent's median weight"),
        ],
        loc="outside lower center",
        ncols=3,
        fontsize=8,
        frameon=False,
    )
    lines = [
        title,
        source,
        f"per intent, the {TOP_FEATURES} of its {features} features whose weights depart most "
        f"from its median weight, on the same scale in every panel; every weight: {table}",
    ]
    fig.suptitle(wrapped(fig, lines, 10), fontsize=10)
    return fig


def wrapped(fig: plt.Figure, lines: Sequence[str], fontsize: float) -> str:
    """``lines`` wrapped to the figure's width: a line wider than the figure is cut at both
    edges."""
    width = int(fig.get_figwidth() * 72 / (0.62 * fontsize))
    return "\n".join(textwrap.fill(line, width) for line in lines)


def intent_scores(result: EvaluationResult, path: Path) -> Path:
    """Stacked intent scores of every test demonstration, grouped by true intent (Figure 8)."""
    fig = intent_scores_figure(result)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def intent_scores_figure(result: EvaluationResult) -> plt.Figure:
    """One stacked bar per test demonstration, its intents' scores in colours (hatched too
    past eight intents); on each bar a triangle marks the predicted intent and a ring the
    true one (both on the same segment when it is right)."""
    preds = sorted(result.predictions, key=lambda p: (p.intent, p.id))
    intents = sorted({i for p in preds for i in p.scores})
    fig, ax = plt.subplots(figsize=(max(8, 0.32 * len(preds)) + 3.5, 5.5), layout="constrained")
    bottom = np.zeros(len(preds))
    middle: dict[str, np.ndarray] = {}  # where each intent's segment of each bar is
    for k, intent in enumerate(intents):
        values = np.array([p.scores.get(intent, 0.0) for p in preds])
        ax.bar(
            range(len(preds)),
            values,
            bottom=bottom,
            color=PALETTE[k % len(PALETTE)],
            hatch=HATCHES[(k // len(PALETTE)) % len(HATCHES)],
            edgecolor="white",
            linewidth=0.4,
            label=intent,
        )
        middle[intent] = bottom + values / 2
        bottom += values
    x = np.arange(len(preds))
    ax.scatter(
        x,
        [middle[p.predicted][i] for i, p in enumerate(preds)],
        marker="v",
        s=30,
        color="black",
        zorder=3,
        label="predicted intent",
    )
    scored = [i for i, p in enumerate(preds) if p.intent in middle]  # the model knows it
    ax.scatter(
        scored,
        [middle[preds[i].intent][i] for i in scored],
        marker="o",
        s=70,
        facecolors="none",
        edgecolors="black",
        linewidths=1.2,
        zorder=3,
        label="true intent",
    )
    ax.set_xticks(
        x,
        [f"{p.intent} {p.id}" + ("" if p.correct else " ✗") for p in preds],
        rotation=90,
        fontsize=6,
    )
    # scores that sum to one (but for rounding) end at the 1 tick; others above it
    tallest = float(bottom.max(initial=0.0))
    top = tallest if tallest > 1 + 1e-6 else 1.0
    ax.set_ylim(0, top)
    ax.set_yticks(sorted({0.0, 0.25, 0.5, 0.75, 1.0, top}))
    ax.set_xlabel("test demonstration: true intent and id (✗: predicted wrongly)")
    ax.set_ylabel("intent score (stacked)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(
        _title(
            result,
            f"Intent scores of {result.n} test demonstrations, {100 * result.accuracy:.1f}% right",
        ),
        fontsize=9,
    )
    return fig


def confusion(result: EvaluationResult, path: Path) -> Path:
    truths = sorted(result.confusion)
    predicted = sorted({p for row in result.confusion.values() for p in row} | set(truths))
    matrix = np.array([[result.confusion[t].get(p, 0) for p in predicted] for t in truths])
    fig, ax = plt.subplots(figsize=(1 + 0.6 * len(predicted), 1 + 0.5 * len(truths)))
    ax.imshow(matrix, cmap="Blues")
    for (i, j), v in np.ndenumerate(matrix):
        if v:
            ax.text(
                j,
                i,
                str(v),
                ha="center",
                va="center",
                fontsize=8,
                color="white" if v > matrix.max() / 2 else "black",
            )
    ax.set_xticks(range(len(predicted)), predicted, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(truths)), truths, fontsize=7)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true intent")
    ax.set_title(_title(result, f"Confusion, accuracy {100 * result.accuracy:.1f}%"), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def early_figure(results: Sequence[EvaluationResult]) -> plt.Figure:
    """Accuracy against the fraction of each test demonstration observed, one line per
    evaluation run with ``early`` (a level and method), its baseline's accuracy on whole
    demonstrations dotted in the same colour for reference."""
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for k, result in enumerate(r for r in results if r.early):
        early = result.early or {}
        percent = [100 * f for f in early["fractions"]]
        ax.plot(
            percent,
            [100 * a for a in early["accuracy"]],
            marker="o",
            color=PALETTE[k % len(PALETTE)],
            label=f"{result.level} / {result.method}",
        )
        ax.axhline(
            100 * result.baseline_accuracy,
            color=PALETTE[k % len(PALETTE)],
            linestyle=":",
            linewidth=1,
            label=f"{result.baseline}, whole demonstration",
        )
    ax.set_xlim(0, 100)
    ax.set_ylim(0, 100)
    ax.set_xlabel("% of the demonstration observed (frames; segments at the symbolic level)")
    ax.set_ylabel("% top intent right")
    ax.grid(color="#dddddd", linewidth=0.5)
    ax.legend(fontsize=7, loc="lower right")
    tag = " — SYNTHETIC DATA" if any(r.synthetic for r in results) else ""
    ax.set_title(f"Recognition before the end ({results[0].protocol_text}){tag}", fontsize=9)
    fig.tight_layout()
    return fig


def early(result: EvaluationResult, path: Path) -> Path:
    fig = early_figure([result])
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def calibration_figure(result: EvaluationResult) -> plt.Figure:
    """The reliability diagram of ``result``'s confidences: per confidence bin, the share of
    answers right against the mean confidence, with the count in each bar; a calibrated
    model's bars reach the diagonal."""
    fig, ax = plt.subplots(figsize=(5.2, 4.6))
    summary = result.calibration or {}
    bins = summary.get("reliability", [])
    ax.plot([0, 1], [0, 1], color="#999999", linestyle=":", linewidth=1, label="calibrated")
    for b in bins:
        ax.bar(
            (b["low"] + b["high"]) / 2,
            b["accuracy"],
            width=(b["high"] - b["low"]) * 0.9,
            color=PALETTE[0],
            alpha=0.8,
        )
        ax.text(
            (b["low"] + b["high"]) / 2, b["accuracy"] + 0.02, str(b["n"]), ha="center", fontsize=7
        )
    ax.plot(
        [b["confidence"] for b in bins],
        [b["accuracy"] for b in bins],
        marker="o",
        color=PALETTE[1],
        linewidth=1,
        label="mean confidence of the bin",
    )
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.1)
    ax.set_xlabel("confidence of the top intent")
    ax.set_ylabel("share of those answers right")
    ax.legend(fontsize=7, loc="upper left")
    ece = summary.get("ece")
    what = f"Calibration, ECE {ece:.3f}" if ece is not None else "Calibration: no confidences"
    ax.set_title(wrapped(fig, [_title(result, what)], 9), fontsize=9)
    fig.tight_layout()
    return fig


def calibration(result: EvaluationResult, path: Path) -> Path:
    fig = calibration_figure(result)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def evaluation_plots(result: EvaluationResult, folder: str | Path) -> list[Path]:
    """The figures of ``result`` in ``folder``, named by level and method so that runs of
    several can share it (``LEVEL_METHOD_early.png`` too, when it was evaluated ``early``)."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{result.level}_{result.method}"
    return [
        reward_weights(
            result.intent_weights,
            out / f"{stem}_reward_weights.png",
            _title(result, "Learned reward weights"),
            f"The weights are {result.weights_from}.",
            "the evaluation's JSON (--json), intent_weights",
        ),
        intent_scores(result, out / f"{stem}_intent_scores.png"),
        confusion(result, out / f"{stem}_confusion.png"),
        calibration(result, out / f"{stem}_calibration.png"),
    ] + ([early(result, out / f"{stem}_early.png")] if result.early else [])

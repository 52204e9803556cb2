"""Figures of an evaluation (matplotlib, PNG): learned rewards, intent scores, confusion, and
accuracy against the fraction of each test demonstration observed (``--early``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display on servers and CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from service.evaluation import EvaluationResult  # noqa: E402

# Okabe and Ito's colour-blind-safe palette (black left for the marks); a second round of
# intents takes the same colours hatched, so no two intents look alike
PALETTE = ("#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7", "#999999")
HATCHES = ("", "//", "..", "xx")
POSITIVE, NEGATIVE = "#0072B2", "#D55E00"  # blue and vermillion: apart for every reader


def _title(result: EvaluationResult, what: str) -> str:
    tag = " — SYNTHETIC DATA" if result.synthetic else ""
    return f"{what} ({result.level} level, {result.method}; {result.protocol_text}){tag}"


def reward_weights(
    weights: Mapping[str, Mapping[str, float]], path: Path, title: str, source: str
) -> Path:
    """One bar chart per intent of its reward weights over the features (paper Figure 4a)."""
    fig = reward_weights_figure(weights, title, source)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def reward_weights_figure(
    weights: Mapping[str, Mapping[str, float]], title: str, source: str
) -> plt.Figure:
    """The intents' charts one above the other on one feature axis, named once at the
    bottom, and on one weight scale: a feature's weights line up and compare across intents.
    ``source`` says which demonstrations the weights were learned from."""
    intents = sorted(weights)
    features = list(next(iter(weights.values()))) if weights else []
    rows = max(1, len(intents))
    fig, axes = plt.subplots(
        rows,
        1,
        figsize=(14, 1.7 * rows + 2.2),
        squeeze=False,
        sharex=True,
        sharey=True,
        layout="constrained",  # keeps the suptitle clear of the first panel
    )
    x = np.arange(len(features))
    for ax, intent in zip(axes[:, 0], intents, strict=False):
        values = np.array([weights[intent][f] for f in features])
        ax.bar(x, values, color=np.where(values >= 0, POSITIVE, NEGATIVE))
        ax.axhline(0, color="black", linewidth=0.6)
        ax.set_title(intent, fontsize=9)
        ax.set_ylabel("weight", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", color="#dddddd", linewidth=0.5)
        ax.set_axisbelow(True)
    axes[-1, 0].set_xticks(x, features, rotation=90, fontsize=6)
    axes[-1, 0].set_xlabel("reward feature")
    fig.suptitle(
        f"{title}\n{source}\nreward weight per feature, one panel per intent, the same "
        "y scale in every panel",
        fontsize=10,
    )
    return fig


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
    ax.set_title(_title(result, what), fontsize=9)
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
        ),
        intent_scores(result, out / f"{stem}_intent_scores.png"),
        confusion(result, out / f"{stem}_confusion.png"),
        calibration(result, out / f"{stem}_calibration.png"),
    ] + ([early(result, out / f"{stem}_early.png")] if result.early else [])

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


def _title(result: EvaluationResult, what: str) -> str:
    tag = " — SYNTHETIC DATA" if result.synthetic else ""
    return f"{what} ({result.protocol}, {result.level}, {result.method}){tag}"


def reward_weights(weights: Mapping[str, Mapping[str, float]], path: Path, title: str) -> Path:
    """One bar chart per intent of its reward weights over the features (paper Figure 4a)."""
    fig = reward_weights_figure(weights, title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def reward_weights_figure(weights: Mapping[str, Mapping[str, float]], title: str) -> plt.Figure:
    """The intents' charts one above the other on one feature axis, named once at the
    bottom: a feature's weights line up across intents."""
    intents = sorted(weights)
    features = list(next(iter(weights.values()))) if weights else []
    rows = max(1, len(intents))
    fig, axes = plt.subplots(rows, 1, figsize=(14, 1.7 * rows + 1.6), squeeze=False, sharex=True)
    x = np.arange(len(features))
    for ax, intent in zip(axes[:, 0], intents, strict=False):
        values = np.array([weights[intent][f] for f in features])
        ax.bar(x, values, color=np.where(values >= 0, "#2b7bba", "#c8553d"))
        ax.axhline(0, color="black", linewidth=0.6)
        ax.set_title(intent, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", color="#dddddd", linewidth=0.5)
        ax.set_axisbelow(True)
    axes[-1, 0].set_xticks(x, features, rotation=90, fontsize=6)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def intent_scores(result: EvaluationResult, path: Path) -> Path:
    """Stacked intent scores of every test demonstration, grouped by true intent (Figure 8)."""
    preds = sorted(result.predictions, key=lambda p: (p.intent, p.id))
    intents = sorted({i for p in preds for i in p.scores})
    fig, ax = plt.subplots(figsize=(max(8, 0.32 * len(preds)) + 2.5, 5))
    bottom = np.zeros(len(preds))
    cmap = plt.get_cmap("tab10")
    for k, intent in enumerate(intents):
        values = np.array([p.scores.get(intent, 0.0) for p in preds])
        ax.bar(range(len(preds)), values, bottom=bottom, color=cmap(k % 10), label=intent)
        bottom += values
    ax.set_xticks(
        range(len(preds)),
        [f"{p.intent} {p.id}" + ("" if p.correct else " ✗") for p in preds],
        rotation=90,
        fontsize=6,
    )
    ax.set_ylabel("score")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(_title(result, "Intent scores per demonstration"))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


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
    cmap = plt.get_cmap("tab10")
    for k, result in enumerate(r for r in results if r.early):
        early = result.early or {}
        percent = [100 * f for f in early["fractions"]]
        ax.plot(
            percent,
            [100 * a for a in early["accuracy"]],
            marker="o",
            color=cmap(k % 10),
            label=f"{result.level} / {result.method}",
        )
        ax.axhline(
            100 * result.baseline_accuracy,
            color=cmap(k % 10),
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
    ax.set_title(f"Recognition before the end ({results[0].protocol}){tag}", fontsize=9)
    fig.tight_layout()
    return fig


def early(result: EvaluationResult, path: Path) -> Path:
    fig = early_figure([result])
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
        ),
        intent_scores(result, out / f"{stem}_intent_scores.png"),
        confusion(result, out / f"{stem}_confusion.png"),
    ] + ([early(result, out / f"{stem}_early.png")] if result.early else [])

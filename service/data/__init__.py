"""Demonstration data: the bundled CAD-120 and Breakfast samples, loaders and a synthetic
generator.

The sample paths are resolved from this package so they work from a source checkout and from an
installed wheel alike (``pyproject.toml`` ships ``cad120/**`` and ``breakfast/**`` as package
data).
"""

from __future__ import annotations

from pathlib import Path

SAMPLE_ROOT: Path = Path(__file__).resolve().parent / "cad120"
"""The bundled CAD-120 development sample (Subject 1, real annotations)."""

SAMPLE_DEMOS: Path = SAMPLE_ROOT / "demos"
"""The sample in the project's ``demonstration/v1`` JSON format, one file per video."""

SAMPLE_ANNOTATIONS: Path = SAMPLE_ROOT / "Subject1_annotations"
"""The sample in the dataset's own annotation layout (activityLabel.txt, labeling.txt)."""

BREAKFAST_SAMPLE_ROOT: Path = Path(__file__).resolve().parent / "breakfast"
"""The bundled Breakfast sample (people P16 to P34, real annotations; its README.md)."""

BREAKFAST_SAMPLE: Path = BREAKFAST_SAMPLE_ROOT / "segmentation_coarse"
"""The sample in the dataset's coarse-segmentation layout, one file per person, camera and
activity."""

__all__ = [
    "BREAKFAST_SAMPLE",
    "BREAKFAST_SAMPLE_ROOT",
    "SAMPLE_ANNOTATIONS",
    "SAMPLE_DEMOS",
    "SAMPLE_ROOT",
]

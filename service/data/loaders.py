"""Load demonstrations into the one internal model, ``list[Demonstration]``.

Three sources are read:

- ``demonstration/v1`` JSON files (the project's interchange format),
- the CAD-120 annotation layout (``SubjectN_annotations/<activity>/...``), including, when the
  user has the full dataset, the skeleton and object-track files, which become metric frames in
  image pixels, and
- the Breakfast label files (frame labels or coarse segmentations, :mod:`service.data.
  breakfast_files`).

Loading is forgiving by default: every fault is reported as a :class:`LoadIssue` (path, 1-based
line, reason) and only the faulty part is skipped, so one bad line does not cost a whole dataset.
With ``strict=True`` the first fault raises :class:`LoadError` instead, for pipelines that must
not silently train on partial data.

A segment starting on the frame the previous one ends on (a glitch of real CAD-120 labelings)
is not a fault: it is resolved as the model resolves it (``service.demonstration.
resolve_boundary``: the frame stays with the earlier segment, this one starts a frame later)
and reported as a :class:`LoadIssue` at the segment's line, in strict mode too, since nothing
is skipped.

This module holds the entry points and what joins the two sources; reading each source is in
:mod:`service.data.json_files` and :mod:`service.data.cad120_files`, the reports and the issue
collector in :mod:`service.data.reports`.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from service.data.breakfast_files import is_breakfast_root, load_breakfast
from service.data.cad120_files import is_cad120_root, load_activity, subject_dirs, subject_name
from service.data.json_files import line_at, read_demonstration_file
from service.data.reports import Issues, LoadReport
from service.demonstration import SCHEMA, Demonstration
from service.faults import faults
from service.worlds import World, load_world

__all__ = [
    "CAD120_SOURCE",
    "detect_and_load",
    "join_reports",
    "load_cad120",
    "load_demonstrations",
]

CAD120_SOURCE = "cad120"


def load_demonstrations(
    root: Path, *, strict: bool = False, world: World | None = None
) -> LoadReport:
    """Load every ``*.json`` under ``root`` (recursively, sorted by path) as ``demonstration/v1``.

    A file that is not valid JSON (reported at the JSON error's line), violates the schema
    (pydantic's message, at the line of the offending field) or repeats a demonstration id
    already loaded from an earlier file is reported and skipped; in strict mode it raises.
    ``root`` may also be a single JSON file. The demonstrations are read in ``world``
    (default: CAD-120): one that names what the world lacks is reported and skipped.
    """
    world = world or load_world()
    root = Path(root)
    if not root.exists():
        raise FileNotFoundError(f"no such file or directory: {root}")
    paths = [root] if root.is_file() else sorted(p for p in root.rglob("*.json") if p.is_file())
    issues = Issues(strict)
    demos: list[Demonstration] = []
    first_seen: dict[str, Path] = {}
    for path in paths:
        parsed = read_demonstration_file(path, issues, world)
        if parsed is None:
            continue
        demo, text = parsed
        if demo.id in first_seen:
            issues.add(
                path,
                line_at(text, ("id",)),
                f"duplicate demonstration id {demo.id!r} (already loaded from "
                f"{first_seen[demo.id]}); skipped",
            )
            continue
        first_seen[demo.id] = path
        demos.append(demo)
    origins: dict[str, tuple[Path, int | None]] = {i: (p, None) for i, p in first_seen.items()}
    return LoadReport(demos, issues.items, SCHEMA, origins, world=world.name)


def load_cad120(
    root: Path, *, strict: bool = False, subject: str | None = None, world: World | None = None
) -> LoadReport:
    """Load CAD-120 annotations from a ``SubjectN_annotations`` folder or a folder of them.

    Per activity folder: ``activityLabel.txt`` gives each video's activity and objects
    (``o1..ok``), ``labeling.txt`` its segments (``aff_obj<k>`` becomes the affordance of
    ``o<k>``); when the skeleton ``<id>.txt`` exists, metric frames in image pixels
    (``units="px"``) are built from it and from the object tracks ``<id>_obj<k>.txt`` (box
    centres). The subject is taken from the folder name (``Subject1_annotations`` ->
    ``Subject1``); ``subject`` restricts loading to that one (case-insensitive).

    Each malformed line is reported with its file and 1-based line number and skipped; a video
    left with neither segments nor frames is reported and skipped. In strict mode the first
    fault raises :class:`LoadError`. The demonstrations are read in ``world`` (default: CAD-120).
    """
    world = world or load_world()
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"no such directory: {root}")
    issues = Issues(strict)
    folders = subject_dirs(root)
    if subject is not None:
        folders = [d for d in folders if subject_name(d).lower() == subject.lower()]
    if not folders:
        wanted = f" for subject {subject!r}" if subject is not None else ""
        issues.add(
            root,
            None,
            f"no CAD-120 annotation folder{wanted} (expected "
            "SubjectN_annotations/<activity>/activityLabel.txt)",
        )
    demos: list[Demonstration] = []
    first_seen: dict[str, tuple[Path, int]] = {}
    for sdir in folders:
        name = subject_name(sdir)
        for label_file in sorted(sdir.glob("*/activityLabel.txt")):
            for demo, line in load_activity(label_file.parent, name, issues, world):
                if demo.id in first_seen:
                    issues.add(
                        label_file,
                        line,
                        f"duplicate video id {demo.id!r} (already "
                        f"loaded from {first_seen[demo.id][0]}); "
                        "skipped",
                    )
                    continue
                first_seen[demo.id] = (label_file, line)
                demos.append(demo)
    return LoadReport(demos, issues.items, CAD120_SOURCE, dict(first_seen), world=world.name)


def detect_and_load(root: Path, *, strict: bool = False, world: World | None = None) -> LoadReport:
    """Load ``root`` with the right loader: CAD-120 if it (or a child folder) is a
    ``*_annotations`` folder holding ``<activity>/activityLabel.txt`` files, else
    ``demonstration/v1`` JSON. A root with both (annotation folders beside demonstration/v1
    files, as ``service/data/cad120/`` and the sample it comes from are laid out) loads both
    and joins each video's parts (:func:`join_reports`). A folder of Breakfast label files
    (either of its layouts, :mod:`service.data.breakfast_files`) is read as Breakfast's.
    Every demonstration is read in ``world`` (default: CAD-120; Breakfast's for its files)."""
    root = Path(root)
    if is_breakfast_root(root):
        return load_breakfast(root, strict=strict, world=world)
    if not is_cad120_root(root):
        return load_demonstrations(root, strict=strict, world=world)
    annotations = load_cad120(root, strict=strict, world=world)
    files = load_demonstrations(root, strict=strict, world=world)
    if not files.demonstrations and not files.issues:  # no demonstration/v1 file there
        return annotations
    return join_reports(annotations, files, strict=strict)


def join_reports(annotations: LoadReport, files: LoadReport, *, strict: bool = False) -> LoadReport:
    """The videos of a CAD-120 annotation root and of demonstration/v1 files, each once.

    A video in both is its file's demonstration with what only the annotations have added
    (intent, subject, labelled segments, the metric frames of the skeleton and object files):
    CAD-120's annotations carry no relations, the sample's files do. Where the two disagree on
    the intent, the subject or the objects, nothing of the annotations is added and the
    disagreement is reported at the annotation's line."""
    issues = Issues(strict)
    issues.items = [*annotations.issues, *files.issues]
    labelled = {d.id: d for d in annotations.demonstrations}
    origins = annotations.origins | files.origins
    demos = []
    for demo in files.demonstrations:
        labels = labelled.pop(demo.id, None)
        if labels is not None:
            unknown = (Path(demo.id), None)  # a report built without origins
            demo = _joined(
                demo,
                labels,
                files.origins.get(demo.id, unknown)[0],
                annotations.origins.get(demo.id, unknown),
                issues,
            )
        demos.append(demo)
    demos += labelled.values()
    return LoadReport(
        demos, issues.items, f"{CAD120_SOURCE}+{SCHEMA}", origins, world=annotations.world
    )


def _joined(
    demo: Demonstration,
    labels: Demonstration,
    file: Path,
    label_origin: tuple[Path, int | None],
    issues: Issues,
) -> Demonstration:
    """``demo`` (read from ``file``) with the parts only ``labels``, the same video's
    annotations, have."""
    for name in ("intent", "subject", "objects"):
        mine, theirs = getattr(demo, name), getattr(labels, name)
        if mine is not None and mine != theirs:
            if name == "objects":
                mine, theirs = ([f"{o.id}:{o.type}" for o in v] for v in (mine, theirs))
            issues.add(
                *label_origin,
                f"video {demo.id}: the annotations' {name} is {theirs}, "
                f"{file} says {mine}; only the file is used",
            )
            return demo
    data = dict(demo) | {
        "intent": demo.intent or labels.intent,
        "subject": demo.subject or labels.subject,
        "segments": demo.segments or labels.segments,
    }
    if demo.frames is None and labels.frames is not None:
        data |= {"frames": labels.frames, "units": labels.units}
    try:
        return Demonstration.model_validate(data)
    except ValidationError as exc:
        issues.add(
            *label_origin,
            f"video {demo.id}: the annotations do not fit {file} "
            f"({next(faults(exc.errors(include_url=False)))}); only the "
            "file is used",
        )
        return demo

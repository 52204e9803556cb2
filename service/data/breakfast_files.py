"""Reading the Breakfast Actions layouts (Kuehne et al. 2014): the labels of each video, as the
dataset's users have them, made into demonstration/v1 data of the Breakfast world.

Two layouts, told apart by a file's content rather than its folder:

* frame labels (the ``groundTruth`` folder commonly distributed with the dataset's features):
  one label per line, line ``n`` the label of frame ``n``;
* coarse segmentations (the dataset's own ``segmentation_coarse``): ``start-end label`` lines,
  frames inclusive, ``1-30 SIL`` then ``31-150 take_bowl``.

Either is named ``P<person>_<camera>_P<person>_<activity>.txt`` in one folder, or
``P<person>_<activity>.txt`` in ``<P<person>>/<camera>/``, as the dataset stores its coarse
segmentations. Frames are numbered from 1 in both, as CAD-120's ``labeling.txt`` numbers them.

Each video was filmed by several cameras at once: their files are copies of one demonstration
(person, activity), which is read once (:func:`merged`). What each label says (the action, the
affordance of each object it names) is the world's ``[labels.map]``; nothing here names one.
"""

from __future__ import annotations

import re
from collections import Counter, defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from service.data.reports import Issues, LoadReport
from service.demonstration import SCHEMA, Demonstration
from service.errors import OutsideWorld
from service.faults import faults
from service.worlds import World, load_world, unknown_name

__all__ = [
    "BREAKFAST_SOURCE",
    "Copy",
    "Run",
    "identify",
    "is_breakfast_root",
    "load_breakfast",
    "merged",
    "read_breakfast",
    "read_runs",
]

BREAKFAST_SOURCE = "breakfast"
# the world whose [labels.map] reads the dataset's labels
_WORLD = "breakfast"

_FLAT = re.compile(r"^(P\d+)_([A-Za-z]+\d*)_\1_([A-Za-z]+)\.txt$")
_NESTED = re.compile(r"^(P\d+)_([A-Za-z]+)\.txt$")
_RANGE = re.compile(r"^(\d+)\s*-\s*(\d+)\s+(\S+)$")


@dataclass(frozen=True)
class Run:
    """One run of a label: frames ``start`` to ``end`` inclusive."""

    start: int
    end: int
    label: str


@dataclass(frozen=True)
class Copy:
    """One camera's file of a demonstration."""

    path: Path
    camera: str
    runs: tuple[Run, ...]

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(r.label for r in self.runs)


def identify(path: Path) -> tuple[str, str, str] | None:
    """(person, camera, activity) of a Breakfast label file, from its name (and, in the nested
    layout, its two parent folders); None for any other file."""
    if match := _FLAT.match(path.name):
        return match.group(1), match.group(2), match.group(3)
    match = _NESTED.match(path.name)
    if match and path.parent.parent.name == match.group(1):
        return match.group(1), path.parent.name, match.group(2)
    return None


def is_breakfast_root(root: Path) -> bool:
    """Whether a file under ``root`` is named as Breakfast label files are."""
    return root.is_dir() and any(identify(p) for p in root.rglob("*.txt"))


def read_runs(path: Path, world: World, issues: Issues) -> tuple[Run, ...] | None:
    """The label runs of one file of either layout (told apart by its first line), every label
    checked against the world; None, reported, if any line is not understood."""
    lines = [
        (number, line.strip())
        for number, line in enumerate(
            path.read_text(encoding="utf-8", errors="replace").splitlines(), start=1
        )
        if line.strip()
    ]
    if not lines:
        issues.add(path, None, "no labels; skipped")
        return None
    coarse = _RANGE.match(lines[0][1]) is not None
    known = [*world.labels, *sorted(world.idle_labels)]
    runs: list[Run] = []
    for frame, (number, line) in enumerate(lines, start=1):
        if coarse:
            match = _RANGE.match(line)
            if match is None:
                issues.add(path, number, f"expected 'start-end label', found {line!r}; skipped")
                return None
            start, end, label = int(match.group(1)), int(match.group(2)), match.group(3)
        elif len(line.split()) != 1:
            issues.add(path, number, f"expected one label per line, found {line!r}; skipped")
            return None
        else:
            start, end, label = frame, frame, line
        if label not in world.labels and label not in world.idle_labels:
            issues.add(path, number, f"{unknown_name('label', label, known, world.name)}; skipped")
            return None
        if runs and runs[-1].label == label and runs[-1].end + 1 == start:
            # a label that goes on: one run, whichever layout wrote it
            runs[-1] = Run(runs[-1].start, end, label)
        else:
            runs.append(Run(start, end, label))
    return tuple(runs)


def merged(copies: list[Copy]) -> tuple[Copy, list[Copy]]:
    """The copy a demonstration is read from, and the copies that disagree with it.

    The cameras' files label the same demonstration, but their first and last boundaries differ
    by a few frames and, rarely, a camera's labels differ. The labels most cameras agree on are
    kept (a tie goes to the first camera in name order), with the boundaries of the first
    camera, in name order, that has them: the choice depends on the files, not on their order."""
    ordered = sorted(copies, key=lambda c: c.camera)
    votes = Counter(c.labels for c in ordered)
    best = max(votes.values())
    chosen = next(c for c in ordered if votes[c.labels] == best)
    return chosen, [c for c in ordered if c.labels != chosen.labels]


def _segment(run: Run, world: World) -> dict[str, Any]:
    rule = world.labels.get(run.label)
    return {
        "start": run.start,
        "end": run.end,
        "action": rule.action if rule else world.idle_action,
        "affordances": dict(rule.objects) if rule else {},
    }


def read_breakfast(
    root: Path, world: World | str | None = None, issues: Issues | None = None
) -> Iterator[tuple[dict[str, Any], Path]]:
    """demonstration/v1 data (dicts) of every demonstration under ``root``, in (person,
    activity) order, each with the file it was read from.

    A demonstration's id is ``<person>_<activity>`` and the cameras read for it
    (``P16_cereals.cam01.webcam02``); its objects are one per type its labels name (the id is the
    type), in the order they first appear. ``world`` reads the labels (default: Breakfast)."""
    of = load_world(world or _WORLD)
    issues = issues if issues is not None else Issues(strict=False)
    copies: dict[tuple[str, str], list[Copy]] = defaultdict(list)
    for path in sorted(root.rglob("*.txt")):
        found = identify(path)
        if found is None:
            continue
        person, camera, activity = found
        runs = read_runs(path, of, issues)
        if runs is not None:
            copies[person, activity].append(Copy(path, camera, runs))
    for (person, activity), group in sorted(copies.items()):
        chosen, dissent = merged(group)
        cameras = sorted(c.camera for c in group)
        for copy in dissent:
            issues.warn(
                copy.path,
                None,
                f"{person} {activity}: camera {copy.camera} labels the demonstration otherwise "
                f"than {chosen.camera}, which is read; this copy is not used",
            )
        intent = of.intent_labels.get(activity, activity)
        if intent not in of.intents:
            issues.add(
                chosen.path,
                None,
                f"{unknown_name('activity', activity, of.intent_labels or of.intents, of.name)}"
                "; skipped",
            )
            continue
        segments = [_segment(r, of) for r in chosen.runs]
        types = dict.fromkeys(t for s in segments for t in s["affordances"])
        yield (
            {
                "schema": SCHEMA,
                "id": ".".join([f"{person}_{activity}", *cameras]),
                "subject": person,
                "intent": intent,
                "objects": [{"id": t, "type": t} for t in types],
                "segments": segments,
            },
            chosen.path,
        )


def load_breakfast(
    root: Path, *, strict: bool = False, world: World | str | None = None
) -> LoadReport:
    """Load the Breakfast label files under ``root`` (either layout, any mix of cameras).

    A file that is not understood (a line of neither layout, an unknown label: named with its
    line and the nearest known label) is reported and skipped, and so is a demonstration that
    does not validate; a camera whose labels differ from those read is reported as a warning.
    In strict mode the first fault raises :class:`LoadError`. The demonstrations are read in
    ``world`` (default: Breakfast)."""
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"no such directory: {root}")
    of = load_world(world or _WORLD)
    issues = Issues(strict)
    demos: list[Demonstration] = []
    origins: dict[str, tuple[Path, int | None]] = {}
    for data, path in read_breakfast(root, of, issues):
        try:
            demo = of.admit(Demonstration.model_validate(data))
        except ValidationError as exc:
            for fault in faults(exc.errors(include_url=False)):
                issues.add(path, None, f"demonstration {data['id']}: {fault}")
            continue
        except OutsideWorld as exc:
            issues.add(path, None, f"demonstration {data['id']}: {exc}; skipped")
            continue
        demos.append(demo)
        origins[demo.id] = (path, None)
    if not demos and not issues.items:
        issues.add(root, None, "no Breakfast label files (P<person>_<camera>_P<person>_<x>.txt)")
    return LoadReport(demos, issues.items, BREAKFAST_SOURCE, origins, world=of.name)

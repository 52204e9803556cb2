"""Load demonstrations into the one internal model, ``list[Demonstration]``.

Two sources are read:

- ``demonstration/v1`` JSON files (the project's interchange format), and
- the CAD-120 annotation layout (``SubjectN_annotations/<activity>/...``), including, when the
  user has the full dataset, the skeleton and object-track files, which become metric frames in
  image pixels.

Loading is forgiving by default: every fault is reported as a :class:`LoadIssue` (path, 1-based
line, reason) and only the faulty part is skipped, so one bad line does not cost a whole dataset.
With ``strict=True`` the first fault raises :class:`LoadError` instead, for pipelines that must
not silently train on partial data.

A segment starting on the frame the previous one ends on (a glitch of real CAD-120 labelings)
is not a fault: it is resolved as the model resolves it (``service.demonstration.
resolve_boundary``: the frame stays with the earlier segment, this one starts a frame later)
and reported as a :class:`LoadIssue` at the segment's line, in strict mode too, since nothing
is skipped.
"""

from __future__ import annotations

import json
import json.decoder
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from service.demonstration import SCHEMA, Demonstration, Segment, resolve_boundary
from service.vocabulary import JOINTS

__all__ = [
    "CAD120_SOURCE",
    "KINECT_CX",
    "KINECT_CY",
    "KINECT_FX",
    "KINECT_FY",
    "SKELETON_VALUES",
    "LoadError",
    "LoadIssue",
    "LoadReport",
    "detect_and_load",
    "load_cad120",
    "load_demonstrations",
    "project",
    "repair_issues",
]

CAD120_SOURCE = "cad120"

# Kinect (v1) RGB intrinsics used by CAD-120: joints are in millimetres in the camera frame while
# object boxes are in pixels, so joints are projected to put both in one space.
KINECT_FX = 525.0
KINECT_FY = 525.0
KINECT_CX = 319.5
KINECT_CY = 239.5

# Skeleton line layout: frame number, then 11 joints with orientation (9) + confidence +
# position (3) + confidence, then 4 joints with position (3) + confidence.
_FULL_JOINTS = 11
_FULL_WIDTH = 14
_POINT_WIDTH = 4
SKELETON_VALUES = 1 + _FULL_JOINTS * _FULL_WIDTH + (len(JOINTS) - _FULL_JOINTS) * _POINT_WIDTH


def _skeleton_columns() -> tuple[np.ndarray, np.ndarray]:
    """Column indices (within a line, frame number at 0) of each joint's x,y,z and confidence."""
    pos, conf = [], []
    for j in range(len(JOINTS)):
        if j < _FULL_JOINTS:
            base = 1 + j * _FULL_WIDTH + 10  # skip the 3x3 orientation and its confidence
        else:
            base = 1 + _FULL_JOINTS * _FULL_WIDTH + (j - _FULL_JOINTS) * _POINT_WIDTH
        pos.append([base, base + 1, base + 2])
        conf.append(base + 3)
    return np.array(pos), np.array(conf)


_POS_COLUMNS, _CONF_COLUMNS = _skeleton_columns()
_MAX_SCHEMA_ISSUES = 10  # per file: a file with 10 000 bad frames should not flood the report


@dataclass
class LoadIssue:
    """One fault found while loading: where (file, 1-based line if known) and why."""

    path: Path
    line: int | None
    message: str

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line is not None else f"{self.path}"
        return f"{where}: {self.message}"


@dataclass
class LoadReport:
    """What a loader produced: the valid demonstrations, every fault, and the source format."""

    demonstrations: list[Demonstration]
    issues: list[LoadIssue]
    source: str  # "demonstration/v1" | "cad120" | "cad120+demonstration/v1"
    origins: dict[str, tuple[Path, int | None]] = field(default_factory=dict)  # id -> where


class LoadError(Exception):
    """Raised in strict mode on the first fault; ``issues`` holds the faults found so far."""

    def __init__(self, issues: list[LoadIssue]) -> None:
        self.issues = list(issues)
        super().__init__("; ".join(str(i) for i in self.issues) or "load failed")


class _Issues:
    """Collects issues; in strict mode the first one raises."""

    def __init__(self, strict: bool) -> None:
        self.strict = strict
        self.items: list[LoadIssue] = []

    def add(self, path: Path, line: int | None, message: str) -> None:
        self.items.append(LoadIssue(Path(path), line, message))
        if self.strict:
            raise LoadError(self.items)

    def warn(self, path: Path, line: int | None, message: str) -> None:
        """Record a change made to the data that skipped nothing (a resolved glitch): reported
        like a fault, but strict mode does not stop on it."""
        self.items.append(LoadIssue(Path(path), line, message))


def project(points: np.ndarray) -> np.ndarray:
    """Project camera-frame points (..., 3) in mm to Kinect image pixels (..., 2).

    The camera frame has y up while image rows grow downwards, hence ``v = cy - fy*y/z``.
    Points with ``z <= 0`` give non-finite pixels; callers mask them.
    """
    points = np.asarray(points, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = points[..., 2]
        u = KINECT_FX * points[..., 0] / z + KINECT_CX
        v = KINECT_CY - KINECT_FY * points[..., 1] / z
    return np.stack([u, v], axis=-1)


# --------------------------------------------------------------------------------------------
# demonstration/v1 JSON
# --------------------------------------------------------------------------------------------


def load_demonstrations(root: Path, *, strict: bool = False) -> LoadReport:
    """Load every ``*.json`` under ``root`` (recursively, sorted by path) as ``demonstration/v1``.

    A file that is not valid JSON (reported at the JSON error's line), violates the schema
    (pydantic's message, at the line of the offending field) or repeats a demonstration id
    already loaded from an earlier file is reported and skipped; in strict mode it raises.
    ``root`` may also be a single JSON file.
    """
    root = Path(root)
    if not root.exists():
        raise FileNotFoundError(f"no such file or directory: {root}")
    paths = [root] if root.is_file() else sorted(p for p in root.rglob("*.json") if p.is_file())
    issues = _Issues(strict)
    demos: list[Demonstration] = []
    first_seen: dict[str, Path] = {}
    for path in paths:
        parsed = _read_json_demo(path, issues)
        if parsed is None:
            continue
        demo, text = parsed
        if demo.id in first_seen:
            issues.add(
                path,
                _line_of(text, _value_offset(text, ("id",))),
                f"duplicate demonstration id {demo.id!r} (already loaded from "
                f"{first_seen[demo.id]}); skipped",
            )
            continue
        first_seen[demo.id] = path
        demos.append(demo)
    return LoadReport(demos, issues.items, SCHEMA, {i: (p, None) for i, p in first_seen.items()})


def _read_json_demo(path: Path, issues: _Issues) -> tuple[Demonstration, str] | None:
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        issues.add(path, raw.count(b"\n", 0, exc.start) + 1, f"not UTF-8 text: {exc.reason}")
        return None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        issues.add(path, exc.lineno, f"invalid JSON: {exc.msg} (column {exc.colno})")
        return None
    try:
        demo = Demonstration.model_validate(data)
    except ValidationError as exc:
        faults = list(_schema_faults(exc, text))
        for line, message in faults[:_MAX_SCHEMA_ISSUES]:
            issues.add(path, line, f"schema violation: {message}")
        if len(faults) > _MAX_SCHEMA_ISSUES:
            issues.add(
                path, None, f"schema violation: ... and {len(faults) - _MAX_SCHEMA_ISSUES} more"
            )
        return None
    for issue in repair_issues(path, text, demo):
        issues.warn(issue.path, issue.line, issue.message)
    return demo, text


def repair_issues(path: Path, text: str, demo: Demonstration) -> list[LoadIssue]:
    """What validating the JSON ``text`` of ``path`` repaired in ``demo``
    (``Demonstration.repairs``), each at the line of the field it changed."""
    return [
        LoadIssue(Path(path), _line_of(text, _value_offset(text, repair.loc)), str(repair))
        for repair in demo.repairs
    ]


def _schema_faults(exc: ValidationError, text: str) -> Iterator[tuple[int, str]]:
    """(line, message) per pydantic error, located at the offending field in the JSON text."""
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        msg = err["msg"]
        if loc:
            where = ".".join(str(p) for p in loc)
            yield _line_of(text, _value_offset(text, loc)), f"{where}: {msg}"
            continue
        # Model-level checks (Demonstration._consistent) join several faults with "; ", each
        # starting with the field path it concerns: split them and locate each one.
        msg = msg.removeprefix("Value error, ")
        for part in msg.split("; "):
            yield _line_of(text, _value_offset(text, _path_in_message(part))), part


_PATH_HEAD = re.compile(r"^([A-Za-z_]\w*)")
_PATH_STEP = re.compile(r"\[(\d+)\]|\['((?:[^'\\]|\\.)*)'\]|\[\"([^\"]*)\"\]|\.([A-Za-z_]\w*)")


def _path_in_message(message: str) -> tuple[str | int, ...]:
    """The field path a model-level message starts with, e.g. ``segments[2].affordances['o9']``."""
    head = _PATH_HEAD.match(message)
    if head is None:
        return ()
    loc: list[str | int] = [head.group(1)]
    pos = head.end()
    while (step := _PATH_STEP.match(message, pos)) is not None:
        index, single, double, attr = step.groups()
        loc.append(
            int(index)
            if index is not None
            else next(s for s in (single, double, attr) if s is not None)
        )
        pos = step.end()
    return tuple(loc)


_WS = re.compile(r"[ \t\n\r]*")
# the decoder's own string scanner: typeshed does not declare it, json.decoder has it
scanstring = json.decoder.scanstring  # type: ignore[attr-defined]


def _skip(text: str, pos: int) -> int:
    """The offset of the first non-blank character from ``pos`` on."""
    blank = _WS.match(text, pos)
    assert blank is not None, "[ \t\n\r]* matches everywhere"
    return blank.end()


_DECODER = json.JSONDecoder()


def _value_offset(text: str, loc: Iterable[str | int]) -> int:
    """Character offset of the JSON value at ``loc`` (keys and list indices) in ``text``.

    Stops at the deepest value that exists, so a missing field points at its parent object.
    ``text`` is known to be valid JSON, but any surprise falls back to the last offset reached.
    """
    pos = _skip(text, 0)
    for key in loc:
        try:
            child = _child_offset(text, pos, key)
        except (ValueError, IndexError):
            child = None
        if child is None:
            break
        pos = child
    return pos


def _child_offset(text: str, pos: int, key: str | int) -> int | None:
    opener = text[pos]
    if opener not in "{[":
        return None
    closer = "}" if opener == "{" else "]"
    i = _skip(text, pos + 1)
    index = 0
    while text[i] != closer:
        if opener == "{":
            name, i = scanstring(text, i + 1)
            i = _skip(text, i) + 1  # past ':'
            i = _skip(text, i)
            hit = name == str(key)
        else:
            hit = isinstance(key, int) and index == key
        if hit:
            return i
        _, i = _DECODER.raw_decode(text, i)
        i = _skip(text, i)
        if text[i] == ",":
            i = _skip(text, i + 1)
        index += 1
    return None


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


# --------------------------------------------------------------------------------------------
# CAD-120 annotation layout
# --------------------------------------------------------------------------------------------


@dataclass
class _Video:
    """One activityLabel.txt line, and what the other files add to it."""

    id: str
    activity: str
    line: int
    object_types: list[str]
    segments: list[tuple[int, Segment]]  # (labeling.txt line, segment)


def load_cad120(root: Path, *, strict: bool = False, subject: str | None = None) -> LoadReport:
    """Load CAD-120 annotations from a ``SubjectN_annotations`` folder or a folder of them.

    Per activity folder: ``activityLabel.txt`` gives each video's activity and objects
    (``o1..ok``), ``labeling.txt`` its segments (``aff_obj<k>`` becomes the affordance of
    ``o<k>``); when the skeleton ``<id>.txt`` exists, metric frames in image pixels
    (``units="px"``) are built from it and from the object tracks ``<id>_obj<k>.txt`` (box
    centres). The subject is taken from the folder name (``Subject1_annotations`` ->
    ``Subject1``); ``subject`` restricts loading to that one (case-insensitive).

    Each malformed line is reported with its file and 1-based line number and skipped; a video
    left with neither segments nor frames is reported and skipped. In strict mode the first
    fault raises :class:`LoadError`.
    """
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"no such directory: {root}")
    issues = _Issues(strict)
    subject_dirs = _subject_dirs(root)
    if subject is not None:
        subject_dirs = [d for d in subject_dirs if _subject_name(d).lower() == subject.lower()]
    if not subject_dirs:
        wanted = f" for subject {subject!r}" if subject is not None else ""
        issues.add(
            root,
            None,
            f"no CAD-120 annotation folder{wanted} (expected "
            "SubjectN_annotations/<activity>/activityLabel.txt)",
        )
    demos: list[Demonstration] = []
    first_seen: dict[str, tuple[Path, int]] = {}
    for sdir in subject_dirs:
        name = _subject_name(sdir)
        for label_file in sorted(sdir.glob("*/activityLabel.txt")):
            for demo, line in _load_activity(label_file.parent, name, issues):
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
    return LoadReport(demos, issues.items, CAD120_SOURCE, dict(first_seen))


def detect_and_load(root: Path, *, strict: bool = False) -> LoadReport:
    """Load ``root`` with the right loader: CAD-120 if it (or a child folder) is a
    ``*_annotations`` folder holding ``<activity>/activityLabel.txt`` files, else
    ``demonstration/v1`` JSON. A root with both (annotation folders beside demonstration/v1
    files, as ``service/data/cad120/`` and the sample it comes from are laid out) loads both
    and joins each video's parts (:func:`join_reports`)."""
    root = Path(root)
    if not _is_cad120_root(root):
        return load_demonstrations(root, strict=strict)
    annotations = load_cad120(root, strict=strict)
    files = load_demonstrations(root, strict=strict)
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
    issues = _Issues(strict)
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
    return LoadReport(demos, issues.items, f"{CAD120_SOURCE}+{SCHEMA}", origins)


def _joined(
    demo: Demonstration,
    labels: Demonstration,
    file: Path,
    label_origin: tuple[Path, int | None],
    issues: _Issues,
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
            f"({exc.errors(include_url=False)[0]['msg']}); only the "
            "file is used",
        )
        return demo


def _is_cad120_root(root: Path) -> bool:
    if not root.is_dir():
        return False
    candidates = [root, *(c for c in root.iterdir() if c.is_dir())]
    return any(
        c.name.endswith("_annotations") and any(c.glob("*/activityLabel.txt")) for c in candidates
    )


def _subject_dirs(root: Path) -> list[Path]:
    if any(root.glob("*/activityLabel.txt")):
        return [root]
    return sorted(
        c
        for c in root.iterdir()
        if c.is_dir() and c.name.endswith("_annotations") and any(c.glob("*/activityLabel.txt"))
    )


def _subject_name(folder: Path) -> str:
    return folder.name.removesuffix("_annotations")


def _fields(line: str) -> list[str]:
    """Comma-separated fields, without the trailing empty ones CAD-120 lines end with."""
    parts = [p.strip() for p in line.strip().split(",")]
    while parts and parts[-1] == "":
        parts.pop()
    return parts


def _numbered_lines(path: Path) -> Iterator[tuple[int, str]]:
    """Non-blank lines with their 1-based numbers (any encoding garbage is replaced, then
    reported by the field checks rather than aborting the whole file)."""
    text = path.read_text(encoding="utf-8", errors="replace")
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip():
            yield number, line


def _load_activity(
    folder: Path, subject: str, issues: _Issues
) -> Iterator[tuple[Demonstration, int]]:
    """The demonstrations of one activity folder, each with its activityLabel.txt line."""
    label_file = folder / "activityLabel.txt"
    videos = _read_activity_labels(label_file, issues)
    _read_labeling(folder / "labeling.txt", videos, issues)
    for video in videos.values():
        frames = _read_frames(folder, video, issues)
        segments = _checked_segments(folder / "labeling.txt", video, frames, issues)
        if not segments and not frames:
            issues.add(
                label_file,
                video.line,
                f"video {video.id}: no labelled segments and no "
                "skeleton frames; nothing to load, skipped",
            )
            continue
        data = {
            "schema": SCHEMA,
            "id": video.id,
            "subject": subject,
            "intent": video.activity,
            "objects": [{"id": f"o{k}", "type": t} for k, t in enumerate(video.object_types, 1)],
            "units": "px" if frames else "m",
            "segments": [s.model_dump() for s in segments] or None,
            "frames": frames or None,
        }
        try:
            yield Demonstration.model_validate(data), video.line
        except ValidationError as exc:
            for err in exc.errors(include_url=False):
                where = ".".join(str(p) for p in err["loc"])
                issues.add(
                    label_file,
                    video.line,
                    f"video {video.id}: {where + ': ' if where else ''}{err['msg']}",
                )


def _read_activity_labels(path: Path, issues: _Issues) -> dict[str, _Video]:
    videos: dict[str, _Video] = {}
    for number, line in _numbered_lines(path):
        parts = _fields(line)
        if len(parts) < 3 or not parts[0] or not parts[1]:
            issues.add(path, number, "expected 'id,activity,subject,1:type,...'; skipped")
            continue
        vid, activity = parts[0], parts[1]
        types: list[str] = []
        for k, spec in enumerate(parts[3:], start=1):
            index, _, kind = spec.partition(":")
            if index.strip() != str(k) or not kind.strip():
                issues.add(
                    path,
                    number,
                    f"object field {spec!r} should be '{k}:<type>'; video {vid} skipped",
                )
                break
            types.append(kind.strip())
        else:  # every object field was well formed
            if not types:
                issues.add(path, number, f"video {vid} lists no objects; skipped")
            elif vid in videos:
                issues.add(
                    path,
                    number,
                    f"video {vid} is listed twice (first at line {videos[vid].line}); skipped",
                )
            else:
                videos[vid] = _Video(vid, activity, number, types, [])
    return videos


def _read_labeling(path: Path, videos: dict[str, _Video], issues: _Issues) -> None:
    if not path.is_file():
        return  # a video without labels can still load from its frames
    for number, line in _numbered_lines(path):
        parts = _fields(line)
        if len(parts) < 4:
            issues.add(path, number, "expected 'id,start,end,sub_activity,aff_obj1,...'; skipped")
            continue
        vid = parts[0]
        video = videos.get(vid)
        if video is None:
            issues.add(path, number, f"video {vid!r} is not in activityLabel.txt; skipped")
            continue
        try:
            start, end = int(parts[1]), int(parts[2])
        except ValueError:
            issues.add(
                path,
                number,
                f"start/end frames {parts[1]!r}, {parts[2]!r} are not integers; skipped",
            )
            continue
        labels = parts[4:]
        if len(labels) > len(video.object_types):
            issues.add(
                path,
                number,
                f"{len(labels)} affordance labels for {len(video.object_types)} objects; skipped",
            )
            continue
        try:
            segment = Segment(
                start=start,
                end=end,
                action=parts[3],
                affordances={f"o{k}": a for k, a in enumerate(labels, start=1)},
            )
        except ValidationError as exc:
            reasons = "; ".join(
                e["msg"].removeprefix("Value error, ") for e in exc.errors(include_url=False)
            )
            issues.add(path, number, f"{reasons}; skipped")
            continue
        video.segments.append((number, segment))


def _checked_segments(
    path: Path, video: _Video, frames: list[dict] | None, issues: _Issues
) -> list[Segment]:
    """Segments in time order, resolving boundary glitches, dropping overlaps and clipping to
    the recorded frames."""
    span = (frames[0]["frame"], frames[-1]["frame"]) if frames else None
    kept: list[Segment] = []
    for number, seg in sorted(video.segments, key=lambda item: (item[1].start, item[0])):
        if kept and seg.start <= kept[-1].end:
            # Resolved here rather than left to the model so that it happens before the
            # clipping below (which could otherwise leave the moved segment empty), with the
            # same rule and message; len(kept) is the segment's index in the demonstration.
            repair = resolve_boundary(len(kept), kept[-1].end, seg.start, seg.end)
            if repair is None:
                issues.add(
                    path,
                    number,
                    f"segment {seg.start}-{seg.end} overlaps the previous "
                    f"one ({kept[-1].start}-{kept[-1].end}); skipped",
                )
                continue
            issues.warn(path, number, f"video {video.id}: {repair}")
            seg = seg.model_copy(update={"start": repair.value})
        if span is not None and (seg.start < span[0] or seg.end > span[1]):
            lo, hi = max(seg.start, span[0]), min(seg.end, span[1])
            if lo > hi:
                issues.add(
                    path,
                    number,
                    f"segment {seg.start}-{seg.end} is outside the "
                    f"skeleton's frames {span[0]}-{span[1]}; skipped",
                )
                continue
            issues.add(
                path,
                number,
                f"segment {seg.start}-{seg.end} extends beyond the "
                f"skeleton's frames {span[0]}-{span[1]}; clipped",
            )
            seg = seg.model_copy(update={"start": lo, "end": hi})
        kept.append(seg)
    return kept


def _read_frames(folder: Path, video: _Video, issues: _Issues) -> list[dict] | None:
    """Metric frames in pixels (as dicts for one-shot validation), or None without skeleton."""
    skeleton = folder / f"{video.id}.txt"
    if not skeleton.is_file():
        return None
    numbers, values = _read_skeleton(skeleton, issues)
    if not numbers:
        return None
    positions = values[:, _POS_COLUMNS - 1]  # (frames, joints, 3); values drop the frame column
    confidence = values[:, _CONF_COLUMNS - 1]
    pixels = np.round(project(positions), 2)
    visible = (confidence > 0) & (positions[..., 2] > 0)
    tracks = _read_object_tracks(folder, video, issues)
    frames = []
    for i, number in enumerate(numbers):
        joints = {JOINTS[j]: pixels[i, j].tolist() for j in np.flatnonzero(visible[i])}
        objects = {oid: track[number] for oid, track in tracks.items() if number in track}
        frames.append({"frame": number, "joints": joints, "objects": objects})
    return frames


def _read_skeleton(path: Path, issues: _Issues) -> tuple[list[int], np.ndarray]:
    numbers: list[int] = []
    rows: list[list[float]] = []
    ended = False
    last = 0
    for number, line in _numbered_lines(path):
        last = number
        if line.strip() == "END":
            ended = True
            break
        parts = _fields(line)
        if len(parts) != SKELETON_VALUES:
            issues.add(
                path,
                number,
                f"expected {SKELETON_VALUES} values, found {len(parts)}; frame skipped",
            )
            continue
        try:
            row = [float(p) for p in parts]
        except ValueError as exc:
            issues.add(path, number, f"{exc}; frame skipped")
            continue
        frame = row[0]
        if not np.all(np.isfinite(row)):
            issues.add(path, number, "non-finite value; frame skipped")
            continue
        if not frame.is_integer() or frame < 0:
            issues.add(
                path,
                number,
                f"frame number {parts[0]!r} is not a non-negative integer; frame skipped",
            )
            continue
        if numbers and frame <= numbers[-1]:
            issues.add(
                path, number, f"frame {int(frame)} does not follow frame {numbers[-1]}; skipped"
            )
            continue
        numbers.append(int(frame))
        rows.append(row[1:])
    if not ended:
        issues.add(
            path, last or None, "no final END line (truncated file?); frames read so far are kept"
        )
    values = np.array(rows, dtype=float).reshape(len(rows), SKELETON_VALUES - 1)
    return numbers, values


_OBJECT_FILE = re.compile(r"_obj(\d+)\.txt$")


def _read_object_tracks(
    folder: Path, video: _Video, issues: _Issues
) -> dict[str, dict[int, list[float]]]:
    """Box centre in pixels per frame, per object id (``o<k>``)."""
    tracks: dict[str, dict[int, list[float]]] = {}
    for path in sorted(folder.glob(f"{video.id}_obj*.txt")):
        match = _OBJECT_FILE.search(path.name)
        if match is None or path.name != f"{video.id}_obj{match.group(1)}.txt":
            continue
        k = int(match.group(1))
        if not 1 <= k <= len(video.object_types):
            issues.add(
                path,
                None,
                f"object {k} is not listed for video {video.id} in activityLabel.txt; ignored",
            )
            continue
        tracks[f"o{k}"] = _read_object_track(path, issues)
    return tracks


def _read_object_track(path: Path, issues: _Issues) -> dict[int, list[float]]:
    track: dict[int, list[float]] = {}
    for number, line in _numbered_lines(path):
        parts = _fields(line)
        if len(parts) < 6:
            issues.add(path, number, "expected 'frame,object_id,x1,y1,x2,y2,t1..t6'; skipped")
            continue
        try:
            frame = int(parts[0])
            x1, y1, x2, y2 = (float(p) for p in parts[2:6])
        except ValueError as exc:
            issues.add(path, number, f"{exc}; skipped")
            continue
        if not np.all(np.isfinite([x1, y1, x2, y2])):
            issues.add(path, number, "non-finite box; skipped")
            continue
        if x1 == y1 == x2 == y2 == 0:
            continue  # an all-zero box is how a missing detection is written
        if frame in track:
            issues.add(path, number, f"frame {frame} appears twice; the later line is skipped")
            continue
        track[frame] = [round((x1 + x2) / 2, 2), round((y1 + y2) / 2, 2)]
    return track

"""Reading the CAD-120 annotation layout (``SubjectN_annotations/<activity>/...``): the
``activityLabel.txt`` and ``labeling.txt`` of an activity folder and, where they exist, each
video's skeleton and object-track files, made into metric frames in image pixels with the
Kinect projection."""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from service.data.reports import Issues
from service.demonstration import SCHEMA, Demonstration, Segment, resolve_boundary
from service.errors import OutsideWorld
from service.faults import faults
from service.vocabulary import JOINTS
from service.worlds import World

__all__ = [
    "KINECT_CX",
    "KINECT_CY",
    "KINECT_FX",
    "KINECT_FY",
    "SKELETON_VALUES",
    "is_cad120_root",
    "load_activity",
    "project",
    "subject_dirs",
    "subject_name",
]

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


@dataclass
class _Video:
    """One activityLabel.txt line, and what the other files add to it."""

    id: str
    activity: str
    line: int
    object_types: list[str]
    segments: list[tuple[int, Segment]]  # (labeling.txt line, segment)


def is_cad120_root(root: Path) -> bool:
    """Whether ``root`` or a child folder of it is a ``*_annotations`` folder of activities."""
    if not root.is_dir():
        return False
    candidates = [root, *(c for c in root.iterdir() if c.is_dir())]
    return any(
        c.name.endswith("_annotations") and any(c.glob("*/activityLabel.txt")) for c in candidates
    )


def subject_dirs(root: Path) -> list[Path]:
    """The ``SubjectN_annotations`` folders of ``root``: itself, or its children that are."""
    if any(root.glob("*/activityLabel.txt")):
        return [root]
    return sorted(
        c
        for c in root.iterdir()
        if c.is_dir() and c.name.endswith("_annotations") and any(c.glob("*/activityLabel.txt"))
    )


def subject_name(folder: Path) -> str:
    """``Subject1_annotations`` -> ``Subject1``."""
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


def load_activity(
    folder: Path, subject: str, issues: Issues, world: World
) -> Iterator[tuple[Demonstration, int]]:
    """The demonstrations of one activity folder read in ``world``, each with its
    activityLabel.txt line."""
    label_file = folder / "activityLabel.txt"
    videos = _read_activity_labels(label_file, issues)
    _read_labeling(folder / "labeling.txt", videos, issues, world)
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
            yield world.admit(Demonstration.model_validate(data)), video.line
        except ValidationError as exc:
            for fault in faults(exc.errors(include_url=False)):
                issues.add(label_file, video.line, f"video {video.id}: {fault}")
        except OutsideWorld as exc:
            issues.add(label_file, video.line, f"video {video.id}: {exc}; skipped")


def _read_activity_labels(path: Path, issues: Issues) -> dict[str, _Video]:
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


def _read_labeling(path: Path, videos: dict[str, _Video], issues: Issues, world: World) -> None:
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
        named = [world.action_fault(parts[3]), *map(world.affordance_fault, labels)]
        if any(named):
            issues.add(path, number, f"{'; '.join(f for f in named if f)}; skipped")
            continue
        try:
            segment = Segment(
                start=start,
                end=end,
                action=parts[3],
                affordances={f"o{k}": a for k, a in enumerate(labels, start=1)},
            )
        except ValidationError as exc:
            reasons = "; ".join(map(str, faults(exc.errors(include_url=False))))
            issues.add(path, number, f"{reasons}; skipped")
            continue
        video.segments.append((number, segment))


def _checked_segments(
    path: Path, video: _Video, frames: list[dict] | None, issues: Issues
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


def _read_frames(folder: Path, video: _Video, issues: Issues) -> list[dict] | None:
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


def _read_skeleton(path: Path, issues: Issues) -> tuple[list[int], np.ndarray]:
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
    folder: Path, video: _Video, issues: Issues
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


def _read_object_track(path: Path, issues: Issues) -> dict[int, list[float]]:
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

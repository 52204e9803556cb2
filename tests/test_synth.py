"""The synthetic CAD-120-layout generator, read back through the real CAD-120 loader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from service.data.loaders import load_cad120
from service.data.reports import LoadReport
from service.data.synth import generate
from service.data.synth_scripts import SCRIPTS
from service.demonstration import Demonstration
from service.vocabulary import JOINTS
from service.worlds import load_world

SEED = 7


@pytest.fixture(scope="module")
def synth(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Path], LoadReport]:
    out = tmp_path_factory.mktemp("synth")
    files = generate(out, videos_per_intent=1, seed=SEED)
    return out, files, load_cad120(out)


def _acting(demo: Demonstration) -> tuple[str, str]:
    """(acting hand, idle hand): Synth2 is left-handed by default."""
    return ("left_hand", "right_hand") if demo.subject == "Synth2" else ("right_hand", "left_hand")


def _frame(demo: Demonstration, number: int):
    return demo.frames[number - demo.frames[0].frame]


def _dist(a: list[float], b: list[float]) -> float:
    return float(np.hypot(a[0] - b[0], a[1] - b[1]))


def _frames_close(demo: Demonstration, joint: str, radius: float = 25) -> int:
    """Frames in which ``joint`` is within ``radius`` px of some object's centre."""
    return sum(
        joint in f.joints and min(_dist(f.joints[joint], p) for p in f.objects.values()) < radius
        for f in demo.frames
    )


def test_loads_all_videos_with_pixel_frames(synth) -> None:
    _, _, report = synth
    assert report.issues == []
    demos = report.demonstrations
    assert len(demos) == 20
    assert sorted((d.subject, d.intent) for d in demos) == sorted(
        (s, i) for s in ("Synth1", "Synth2") for i in load_world().intents
    )
    for demo in demos:
        assert demo.units == "px" and demo.frames
        numbers = [f.frame for f in demo.frames]
        assert numbers == list(range(1, len(numbers) + 1))
        ids = set(demo.object_ids)
        for f in demo.frames:
            assert set(f.objects) == ids
            assert {"head", "left_hand", "right_hand", "torso"} <= set(f.joints)
            for u, v in [*f.joints.values(), *f.objects.values()]:
                assert 0 <= u < 640 and 0 <= v < 480


def test_segments_follow_the_scripts(synth) -> None:
    _, _, report = synth
    for demo in report.demonstrations:
        script = SCRIPTS[demo.intent]
        assert len(demo.objects) == len(script.objects)
        for obj, (choices, _) in zip(demo.objects, script.objects, strict=True):
            assert obj.type in (choices or script.objects[0][0])
        if script.same_type:
            assert len({o.type for o in demo.objects}) == 1
        assert [s.action for s in demo.segments] == [st.action for st in script.steps]
        for seg, step in zip(demo.segments, script.steps, strict=True):
            # every object has its label, not only o1
            assert seg.affordances == {f"o{k}": a for k, a in enumerate(step.affordances, 1)}
        # contiguous segments covering the whole video, with varied lengths
        assert demo.segments[0].start == 1 and demo.segments[-1].end == demo.frames[-1].frame
        for a, b in zip(demo.segments, demo.segments[1:], strict=False):
            assert b.start == a.end + 1
        assert all(15 <= s.end - s.start + 1 <= 100 for s in demo.segments)


def test_marked_synthetic(synth) -> None:
    out, files, report = synth
    note = (out / "SYNTHETIC.md").read_text()
    assert "SYNTHETIC" in note and f"seed {SEED}" in note and "affordance-irl" in note
    assert out / "SYNTHETIC.md" in files and all(f.is_file() for f in files)
    assert all(f.is_relative_to(out) for f in files)
    assert {p.name for p in out.iterdir()} == {
        "SYNTHETIC.md",
        "Synth1_annotations",
        "Synth2_annotations",
    }
    for demo in report.demonstrations:
        assert len(demo.id) == 10 and demo.id.isdigit() and demo.id.startswith("9")
    for label_file in out.glob("*/*/activityLabel.txt"):
        subject = label_file.parent.parent.name.removesuffix("_annotations").lower()
        for line in label_file.read_text().splitlines():
            fields = line.split(",")
            assert fields[0].startswith("9") and fields[2] == subject and line.endswith(",")
    for folder in out.glob("*/*"):
        names = {p.name for p in folder.iterdir()}
        vid = next(n for n in names if n.endswith("_globalTransform.txt")).split("_")[0]
        assert {f"{vid}.txt", "labeling.txt", f"{vid}_obj1.txt"} <= names
    first_track = next(out.glob("*/*/*_obj1.txt")).read_text().splitlines()[0]
    assert first_track.endswith(",1,0,0,0,1,0")


def test_deterministic_for_a_seed(synth, tmp_path: Path) -> None:
    out, files, _ = synth
    again = generate(tmp_path / "again", videos_per_intent=1, seed=SEED)
    assert [p.relative_to(tmp_path / "again") for p in again] == [p.relative_to(out) for p in files]
    for a, b in zip(files, again, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    other = generate(tmp_path / "other", videos_per_intent=1, seed=SEED + 1, subjects=("Synth1",))
    skeletons = [p for p in other if p.name.endswith(".txt") and p.stem.isdigit()]
    assert skeletons
    for p in skeletons:
        assert p.read_bytes() != (out / p.relative_to(tmp_path / "other")).read_bytes()


def test_acting_hand_is_the_one_that_touches(synth) -> None:
    _, _, report = synth
    for demo in report.demonstrations:
        hand, idle = _acting(demo)
        for seg in demo.segments:
            if seg.action != "reaching":
                continue
            target = next(o for o, a in seg.affordances.items() if a == "reachable")
            f = _frame(demo, seg.end)
            acting_gap = _dist(f.joints[hand], f.objects[target])
            assert acting_gap < 45, (demo.id, seg)
            assert _dist(f.joints[idle], f.objects[target]) > acting_gap + 15, (demo.id, seg)
        # Over the whole video, only the acting hand spends time close to objects.
        assert _frames_close(demo, hand) > 3 * _frames_close(demo, idle) + 10, demo.id


def test_kinematics_per_sub_activity(synth) -> None:
    _, _, report = synth
    for demo in report.demonstrations:
        hand, _ = _acting(demo)
        types = demo.object_types
        for seg in demo.segments:
            first, last = _frame(demo, seg.start), _frame(demo, seg.end)
            active = [o for o, a in seg.affordances.items() if a != "stationary"]
            moved = [o for o, a in seg.affordances.items() if a in ("movable", "placeable")]
            if seg.action in ("moving", "placing") and moved:
                (held,) = moved
                gaps = [
                    _dist(_frame(demo, n).joints[hand], _frame(demo, n).objects[held])
                    for n in range(seg.start, seg.end + 1)
                ]
                assert max(gaps) < 45, (demo.id, seg)  # the object moves with the hand
            if seg.action == "null" and _dist(first.joints[hand], last.joints[hand]) > 30:
                # the hand went back to rest: away from every object
                assert min(_dist(last.joints[hand], p) for p in last.objects.values()) > 25
            if seg.action == "drinking":
                (cup,) = active
                assert _dist(last.objects[cup], last.joints["head"]) < 60
            if seg.action == "pouring":
                source = next(o for o, a in seg.affordances.items() if a == "pourable")
                into = next(o for o, a in seg.affordances.items() if a == "pourto")
                mid = _frame(demo, (seg.start + seg.end) // 2)
                du = mid.objects[source][0] - mid.objects[into][0]
                dv = mid.objects[into][1] - mid.objects[source][1]
                assert abs(du) < 30 and 0 < dv < 80, (demo.id, du, dv)
            if seg.action == "scrubbing":
                cloth = next(o for o, a in seg.affordances.items() if a == "scrubber")
                wiped = next(o for o, a in seg.affordances.items() if a == "scrubbable")
                track = np.array(
                    [_frame(demo, n).objects[cloth] for n in range(seg.start, seg.end + 1)]
                )
                target = np.array(last.objects[wiped])
                quarter = len(track) // 4
                assert np.all(np.hypot(*(track[quarter:] - target).T) < 60)
                assert np.ptp(track[quarter:, 0]) > 20  # it rubs back and forth
            if seg.action == "placing" and demo.intent == "stacking_objects":
                (top,) = active
                below = f"o{int(top[1:]) - 1}"
                du = last.objects[top][0] - last.objects[below][0]
                dv = last.objects[below][1] - last.objects[top][1]
                assert abs(du) < 15 and 0 < dv < 60, (demo.id, du, dv)
        if demo.intent == "microwaving_food":
            food = next(o for o, t in types.items() if t != "microwave")
            end = demo.frames[-1]
            assert _dist(end.objects[food], end.objects["o1"]) < 40  # it is in the microwave


def test_joint_layout_written(synth) -> None:
    out, _, _ = synth
    line = next(out.glob("Synth1_annotations/picking_objects/9*[0-9].txt")).read_text()
    first, *_, last = line.splitlines()
    assert last == "END"
    values = first.rstrip(",").split(",")
    assert len(values) == 171 and values[0] == "1"
    assert len(JOINTS) == 15
    head_z = float(values[1 + 12])  # head: 9 orientation + confidence, then x, y, z
    assert 2000 < head_z < 3300


def test_refuses_to_write_beside_other_data(tmp_path: Path) -> None:
    (tmp_path / "Subject1_annotations").mkdir()
    with pytest.raises(FileExistsError):
        generate(tmp_path, videos_per_intent=1)

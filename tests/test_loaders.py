"""Loaders: demonstration/v1 JSON and the CAD-120 layout, on the bundled sample and on
small hand-written faulty folders."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from service.data import SAMPLE_ANNOTATIONS, SAMPLE_DEMOS, SAMPLE_ROOT
from service.data.cad120_files import SKELETON_VALUES
from service.data.loaders import detect_and_load, load_cad120, load_demonstrations
from service.data.reports import LoadError, LoadIssue
from service.vocabulary import JOINTS
from service.worlds import load_world

VALID = {
    "schema": "demonstration/v1",
    "id": "demo-ok",
    "intent": "picking_objects",
    "objects": [{"id": "o1", "type": "cup"}],
    "segments": [{"start": 1, "end": 10, "action": "reaching", "affordances": {"o1": "reachable"}}],
}


def _issue_for(issues: list[LoadIssue], name: str) -> list[LoadIssue]:
    return [i for i in issues if i.path.name == name]


# -- the bundled sample ---------------------------------------------------------------------


def test_sample_paths() -> None:
    assert SAMPLE_ROOT.name == "cad120"
    assert SAMPLE_DEMOS == SAMPLE_ROOT / "demos" and SAMPLE_DEMOS.is_dir()
    assert SAMPLE_ANNOTATIONS == SAMPLE_ROOT / "Subject1_annotations"
    assert SAMPLE_ANNOTATIONS.is_dir()


def test_sample_json_demos() -> None:
    report = load_demonstrations(SAMPLE_DEMOS)
    assert report.source == "demonstration/v1"
    assert report.issues == []
    assert len(report.demonstrations) == 62  # Subjects 1 and 3, 31 videos each
    assert {d.intent for d in report.demonstrations} == set(load_world().intents)
    assert {d.subject for d in report.demonstrations} == {"Subject1", "Subject3"}
    ids = [d.id for d in report.demonstrations]
    assert ids == sorted(ids)  # files are read in path order


def test_sample_cad120_matches_json() -> None:
    report = load_cad120(SAMPLE_ANNOTATIONS)
    assert report.source == "cad120"
    assert report.issues == []
    assert len(report.demonstrations) == 28  # having_meal has no labels in the sample
    assert "having_meal" not in {d.intent for d in report.demonstrations}
    by_id = {d.id: d for d in load_demonstrations(SAMPLE_DEMOS).demonstrations}
    for demo in report.demonstrations:
        ref = by_id[demo.id]
        assert demo.subject == ref.subject == "Subject1"
        assert demo.intent == ref.intent
        assert demo.objects == ref.objects
        assert demo.segments == ref.segments
        assert demo.frames is None


def test_cad120_root_of_subjects_and_subject_filter(tmp_path: Path) -> None:
    shutil.copytree(
        SAMPLE_ANNOTATIONS / "picking_objects",
        tmp_path / "Subject1_annotations" / "picking_objects",
    )
    shutil.copytree(
        SAMPLE_ANNOTATIONS / "arranging_objects",
        tmp_path / "Subject3_annotations" / "arranging_objects",
    )
    assert len(load_cad120(tmp_path).demonstrations) == 6
    only = load_cad120(tmp_path, subject="subject3")
    assert {d.subject for d in only.demonstrations} == {"Subject3"}
    assert len(only.demonstrations) == 3
    missing = load_cad120(tmp_path, subject="Subject9")
    assert missing.demonstrations == [] and len(missing.issues) == 1


def test_detect_and_load() -> None:
    assert detect_and_load(SAMPLE_ANNOTATIONS).source == "cad120"
    json_report = detect_and_load(SAMPLE_DEMOS)
    assert json_report.source == "demonstration/v1"
    assert len(json_report.demonstrations) == 62
    # The sample's root holds both: the annotations and the files (with the relations).
    joined = detect_and_load(SAMPLE_ROOT)
    assert joined.source == "cad120+demonstration/v1" and joined.issues == []
    assert joined.demonstrations == json_report.demonstrations  # the files say it all
    assert joined.origins["0510175411"] == (SAMPLE_DEMOS / "0510175411.json", None)


def _annotated_video(root: Path, file_part: dict) -> Path:
    """An annotation root with the sample's picking videos and the file of one of them,
    ``file_part`` replacing parts of that file (which has relations, 399 frames, and no
    segments); returns the file's path."""
    relations = [{"frame": f, "pairs": {"right_hand|o1": "near"}} for f in range(1, 400)]
    shutil.copytree(
        SAMPLE_ANNOTATIONS / "picking_objects", root / "Subject1_annotations" / "picking_objects"
    )
    data = (
        json.loads((SAMPLE_DEMOS / "0510175855.json").read_text())
        | {"segments": None, "relations": relations}
        | file_part
    )
    path = root / "demos" / "0510175855.json"
    path.parent.mkdir()
    path.write_text(json.dumps({k: v for k, v in data.items() if v is not None}))
    return path


def test_annotations_and_files_joined_by_video(tmp_path: Path) -> None:
    _annotated_video(tmp_path, {"subject": None})
    report = detect_and_load(tmp_path)
    assert report.issues == []
    by_id = {d.id: d for d in report.demonstrations}
    assert len(by_id) == 3  # the file's video once, the two others from the annotations
    labelled = {d.id: d for d in load_cad120(tmp_path).demonstrations}
    joined = by_id["0510175855"]
    assert joined.relations is not None and len(joined.relations) == 399  # the file's
    assert joined.segments == labelled["0510175855"].segments  # the annotations'
    assert joined.subject == "Subject1"
    assert report.origins["0510175829"][0].name == "activityLabel.txt"


def test_annotations_disagreeing_with_a_file_are_reported_and_not_used(tmp_path: Path) -> None:
    path = _annotated_video(tmp_path, {"intent": "taking_food"})
    report = detect_and_load(tmp_path)
    demo = next(d for d in report.demonstrations if d.id == "0510175855")
    assert demo.intent == "taking_food" and demo.segments is None  # the file alone
    [issue] = report.issues
    assert issue.path.name == "activityLabel.txt" and issue.line is not None
    assert "intent is picking_objects" in issue.message and str(path) in issue.message
    with pytest.raises(LoadError):
        detect_and_load(tmp_path, strict=True)


def test_annotations_that_do_not_fit_a_file_are_reported_and_not_used(tmp_path: Path) -> None:
    short = [{"frame": f, "pairs": {"right_hand|o1": "near"}} for f in range(1, 50)]
    _annotated_video(tmp_path, {"relations": short})  # the labelled segments end at 165
    report = detect_and_load(tmp_path)
    demo = next(d for d in report.demonstrations if d.id == "0510175855")
    assert demo.segments is None and len(demo.relations or ()) == 49
    [issue] = report.issues
    assert issue.path.name == "activityLabel.txt" and "do not fit" in issue.message


# -- faulty JSON folders --------------------------------------------------------------------


def _faulty_json_folder(root: Path) -> None:
    (root / "sub").mkdir(parents=True)
    (root / "a_valid.json").write_text(json.dumps(VALID, indent=2))
    # Broken JSON: the doubled comma on line 3.
    (root / "b_broken.json").write_text(
        '{\n  "schema": "demonstration/v1",\n  "id": "x",,\n  "objects": []\n}\n'
    )
    # Schema-invalid: an unknown action (the issue must point at its line).
    bad = json.loads(json.dumps(VALID))
    bad["id"] = "demo-bad"
    bad["segments"][0]["action"] = "juggling"
    (root / "sub" / "c_invalid.json").write_text(json.dumps(bad, indent=2))


def test_json_faults_reported_with_path_and_line(tmp_path: Path) -> None:
    _faulty_json_folder(tmp_path)
    report = load_demonstrations(tmp_path)
    assert [d.id for d in report.demonstrations] == ["demo-ok"]
    assert len(report.issues) == 2
    broken, invalid = report.issues
    assert broken.path == tmp_path / "b_broken.json" and broken.line == 3
    assert "invalid JSON" in broken.message
    assert invalid.path == tmp_path / "sub" / "c_invalid.json"
    text = invalid.path.read_text().splitlines()
    assert '"juggling"' in text[invalid.line - 1]
    # the service's path style: "segments[0].action: unknown action", no "Value error, "
    assert "segments[0].action: unknown action" in invalid.message
    assert "Value error" not in invalid.message
    assert str(broken) == f"{tmp_path / 'b_broken.json'}:3: {broken.message}"


def test_a_near_miss_of_a_field_name_is_told_the_name(tmp_path: Path) -> None:
    bad = json.loads(json.dumps(VALID))
    bad["segments"][0]["affordance"] = bad["segments"][0].pop("affordances")
    path = tmp_path / "typo.json"
    path.write_text(json.dumps(bad, indent=2))
    (issue,) = load_demonstrations(tmp_path).issues
    assert "segments[0].affordance: Extra inputs are not permitted" in issue.message
    assert issue.message.endswith("did you mean 'affordances'?")
    assert '"affordance"' in path.read_text().splitlines()[issue.line - 1]


def test_json_model_level_fault_located(tmp_path: Path) -> None:
    bad = json.loads(json.dumps(VALID))
    bad["segments"][0]["affordances"] = {"o9": "reachable"}
    path = tmp_path / "ghost.json"
    path.write_text(json.dumps(bad, indent=2))
    (issue,) = load_demonstrations(tmp_path).issues
    assert "unknown object id" in issue.message
    assert '"o9"' in path.read_text().splitlines()[issue.line - 1]


def test_json_duplicate_ids_across_files(tmp_path: Path) -> None:
    (tmp_path / "one.json").write_text(json.dumps(VALID, indent=2))
    (tmp_path / "two.json").write_text(json.dumps(VALID, indent=2))
    report = load_demonstrations(tmp_path)
    assert len(report.demonstrations) == 1
    (issue,) = report.issues
    assert issue.path.name == "two.json" and issue.line == 3  # the "id" line
    assert "duplicate" in issue.message and "one.json" in issue.message


def test_json_strict_raises(tmp_path: Path) -> None:
    _faulty_json_folder(tmp_path)
    with pytest.raises(LoadError) as info:
        load_demonstrations(tmp_path, strict=True)
    assert len(info.value.issues) == 1
    assert info.value.issues[0].path.name == "b_broken.json"
    with pytest.raises(FileNotFoundError):
        load_demonstrations(tmp_path / "nowhere")


# -- faulty CAD-120 folders -----------------------------------------------------------------


def test_cad120_corrupted_labeling_line(tmp_path: Path) -> None:
    subject = tmp_path / "Subject1_annotations"
    shutil.copytree(SAMPLE_ANNOTATIONS / "arranging_objects", subject / "arranging_objects")
    labeling = subject / "arranging_objects" / "labeling.txt"
    lines = labeling.read_text().splitlines()
    lines[2] = "0510175411,ninety,228,moving,movable"  # line 3
    lines[6] = "0510175431,100,188,juggling,movable"  # line 7
    labeling.write_text("\n".join(lines) + "\n")
    report = load_cad120(subject)
    assert [(i.path, i.line) for i in report.issues] == [(labeling, 3), (labeling, 7)]
    assert "juggling" in report.issues[1].message
    assert len(report.demonstrations) == 3  # the rest loads
    first = next(d for d in report.demonstrations if d.id == "0510175411")
    assert [s.action for s in first.segments] == ["null", "reaching", "placing"]
    with pytest.raises(LoadError) as info:
        load_cad120(subject, strict=True)
    assert info.value.issues[0].line == 3


def test_cad120_bad_activity_label_line(tmp_path: Path) -> None:
    folder = tmp_path / "Subject1_annotations" / "picking_objects"
    shutil.copytree(SAMPLE_ANNOTATIONS / "picking_objects", folder)
    labels = folder / "activityLabel.txt"
    lines = labels.read_text().splitlines()
    lines[1] = "0510175855,picking_objects,subject1,2:remote,"
    labels.write_text("\n".join(lines) + "\n")
    report = load_cad120(folder.parent)
    assert len(report.demonstrations) == 2
    issues = [(i.path.name, i.line) for i in report.issues]
    assert ("activityLabel.txt", 2) in issues
    # Its labeling lines now name an unknown video: each is reported too.
    assert sum(name == "labeling.txt" for name, _ in issues) == 3


# -- skeleton and object tracks -------------------------------------------------------------


def _skeleton_line(frame: int, points: dict[str, tuple[float, float, float, int]]) -> str:
    """A CAD-120 skeleton line with the given joints (x, y, z mm, confidence); others at
    (0, 0, 2000) with confidence 1."""
    values: list[float] = [frame]
    for j, name in enumerate(JOINTS):
        x, y, z, conf = points.get(name, (0.0, 0.0, 2000.0, 1))
        if j < 11:
            values += [1, 0, 0, 0, 1, 0, 0, 0, 1, 1]
        values += [x, y, z, conf]
    assert len(values) == SKELETON_VALUES
    return ",".join(str(v) for v in values) + ","


def test_cad120_metric_frames_in_pixels(tmp_path: Path) -> None:
    folder = tmp_path / "Subject7_annotations" / "making_cereal"
    folder.mkdir(parents=True)
    (folder / "activityLabel.txt").write_text(
        "1111111111,making_cereal,subject7,1:bowl,2:milk,\n"
        "2222222222,making_cereal,subject7,1:bowl,\n"  # labels only
        "3333333333,making_cereal,subject7,1:bowl,\n"  # nothing usable
    )
    (folder / "labeling.txt").write_text(
        "1111111111,1,2,reaching,reachable,stationary\n"
        "1111111111,3,3,moving,movable,stationary\n"
        "2222222222,1,5,null,stationary\n"
    )
    (folder / "1111111111.txt").write_text(
        "\n".join(
            [
                _skeleton_line(
                    1, {"head": (100.0, 200.0, 2100.0, 1), "right_hand": (0, 0, 2000, 0)}
                ),
                _skeleton_line(2, {"head": (-300.0, -50.0, 2500.0, 1), "left_foot": (5, 5, 0, 1)}),
                _skeleton_line(3, {}),
                "END",
            ]
        )
        + "\n"
    )
    (folder / "1111111111_obj1.txt").write_text(
        "1,1,100,200,140,260,1,0,0,0,1,0\n"
        "2,1,0,0,0,0,1,0,0,0,1,0\n"  # an all-zero box: no detection in that frame
        "3,1,102,200,142,262,1,0,0,0,1,0\n"
        "9,1,1,1,3,3,1,0,0,0,1,0\n"  # no skeleton frame 9: ignored
    )
    (folder / "1111111111_obj2.txt").write_text("2,2,300,300,310,320,1,0,0,0,1,0\n")
    report = load_cad120(folder.parent)
    ids = [d.id for d in report.demonstrations]
    assert ids == ["1111111111", "2222222222"]
    assert [(i.path.name, i.line) for i in report.issues] == [("activityLabel.txt", 3)]

    demo = report.demonstrations[0]
    assert demo.units == "px" and [f.frame for f in demo.frames] == [1, 2, 3]
    f1, f2, f3 = demo.frames
    u, v = 525 * 100 / 2100 + 319.5, 239.5 - 525 * 200 / 2100
    assert np.allclose(f1.joints["head"], [u, v], atol=0.01)
    assert np.allclose(f2.joints["head"], [525 * -300 / 2500 + 319.5, 239.5 + 525 * 50 / 2500])
    assert "right_hand" not in f1.joints  # confidence 0
    assert "left_foot" not in f2.joints  # z <= 0
    assert len(f3.joints) == len(JOINTS)
    assert f1.objects == {"o1": [120.0, 230.0]}
    assert f2.objects == {"o2": [305.0, 310.0]}
    assert f3.objects == {"o1": [122.0, 231.0]}
    assert [s.affordances for s in demo.segments] == [
        {"o1": "reachable", "o2": "stationary"},
        {"o1": "movable", "o2": "stationary"},
    ]
    assert report.demonstrations[1].frames is None


def test_cad120_malformed_skeleton_and_track_lines(tmp_path: Path) -> None:
    folder = tmp_path / "Subject7_annotations" / "having_meal"
    folder.mkdir(parents=True)
    (folder / "activityLabel.txt").write_text("4444444444,having_meal,subject7,1:cup,\n")
    skeleton = folder / "4444444444.txt"
    skeleton.write_text(
        "\n".join(
            [
                _skeleton_line(1, {}),
                "2,1,2,3",
                _skeleton_line(3, {}),
                _skeleton_line(3, {}),
            ]
        )
        + "\n"
    )  # no END either
    track = folder / "4444444444_obj1.txt"
    track.write_text("1,1,a,0,10,10\n3,1,0,0,10,10,1,0,0,0,1,0\n")
    report = load_cad120(folder.parent)
    (demo,) = report.demonstrations  # no labeling.txt: loads from its frames (like having_meal)
    assert demo.segments is None and [f.frame for f in demo.frames] == [1, 3]
    assert [(i.path.name, i.line) for i in report.issues] == [
        ("4444444444.txt", 2),
        ("4444444444.txt", 4),
        ("4444444444.txt", 4),
        ("4444444444_obj1.txt", 1),
    ]
    assert demo.frames[1].objects == {"o1": [5.0, 5.0]}


# -- the CAD-120 boundary glitch ------------------------------------------------------------


def test_cad120_segment_on_the_previous_end_loads_resolved_with_a_warning(tmp_path: Path) -> None:
    subject = tmp_path / "Subject1_annotations"
    shutil.copytree(SAMPLE_ANNOTATIONS / "arranging_objects", subject / "arranging_objects")
    labeling = subject / "arranging_objects" / "labeling.txt"
    lines = labeling.read_text().splitlines()
    assert lines[1].startswith("0510175411,25,92,") and lines[2].startswith("0510175411,93,")
    lines[2] = "0510175411,92,228,moving,movable"  # line 3 starts on the frame line 2 ends on
    labeling.write_text("\n".join(lines) + "\n")
    for strict in (False, True):  # nothing is skipped, so strict mode loads it too
        report = load_cad120(subject, strict=strict)
        assert len(report.demonstrations) == 3
        (issue,) = report.issues
        assert (issue.path, issue.line) == (labeling, 3)
        assert issue.message.startswith(
            "video 0510175411: segments[2].start: 92 moved to 93: "
            "the segment started on the frame segments[1] ends on"
        )
        demo = next(d for d in report.demonstrations if d.id == "0510175411")
        # Frame 92 stays with the earlier segment: exactly the sample's unglitched labels.
        reference = next(
            d for d in load_cad120(SAMPLE_ANNOTATIONS).demonstrations if d.id == demo.id
        )
        assert demo.segments == reference.segments
    # One frame more of overlap is not the glitch: that segment is skipped, as before.
    lines[2] = "0510175411,91,228,moving,movable"
    labeling.write_text("\n".join(lines) + "\n")
    report = load_cad120(subject)
    (issue,) = report.issues
    assert issue.line == 3 and "overlaps the previous one (25-92); skipped" in issue.message
    demo = next(d for d in report.demonstrations if d.id == "0510175411")
    assert [s.action for s in demo.segments] == ["null", "reaching", "placing"]


def test_json_segment_on_the_previous_end_loads_resolved_with_a_warning(tmp_path: Path) -> None:
    data = json.loads(json.dumps(VALID))
    data["segments"].append(
        {"start": 10, "end": 20, "action": "moving", "affordances": {"o1": "movable"}}
    )
    path = tmp_path / "glitch.json"
    path.write_text(json.dumps(data, indent=2))
    for strict in (False, True):
        report = load_demonstrations(tmp_path, strict=strict)
        (demo,) = report.demonstrations
        assert [(s.start, s.end) for s in demo.segments] == [(1, 10), (11, 20)]
        (issue,) = report.issues
        assert issue.path == path and issue.message.startswith(
            "segments[1].start: 10 moved to 11: the segment started on the frame segments[0]"
        )
        # The line is that of the moved start (the first segment's "end": 10 comes earlier).
        text = path.read_text().splitlines()
        assert text[issue.line - 1].strip() == '"start": 10,'
    # A real overlap is still a schema violation, located at the segment.
    data["segments"][1]["start"] = 9
    path.write_text(json.dumps(data, indent=2))
    report = load_demonstrations(tmp_path)
    assert report.demonstrations == []
    (issue,) = report.issues
    assert "schema violation: segments[1]: overlaps or precedes segments[0]" in issue.message
    assert path.read_text().splitlines()[issue.line - 1].strip() == "{"  # segments[1] opens

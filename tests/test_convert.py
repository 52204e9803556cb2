"""``affirl convert``: what the loaders read, written as demonstration/v1 files that load back
into the same demonstrations in the same world."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from service.cli import main
from service.data import BREAKFAST_SAMPLE_ROOT, SAMPLE_ANNOTATIONS
from service.data.loaders import detect_and_load, load_demonstrations
from service.demonstration import Demonstration
from service.worlds import load_world


def _values(demos: list[Demonstration]) -> dict[str, dict]:
    # by value, not ==: a demonstration the loader repaired (a CAD-120 boundary glitch)
    # carries its repairs as a private attribute, which its written copy no longer needs
    return {d.id: d.model_dump() for d in demos}


def test_the_breakfast_sample_converts_to_files_that_load_back_equal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "json"
    assert main(["convert", str(BREAKFAST_SAMPLE_ROOT), str(out)]) == 0
    printed = capsys.readouterr()
    source = detect_and_load(BREAKFAST_SAMPLE_ROOT)
    n = len(source.demonstrations)
    assert f"wrote {n} demonstration/v1 files to {out} (world 'breakfast'" in printed.out
    # the sample's one camera disagreeing with the others is told, as every command tells it
    assert "warning:" in printed.err and "P34_friedegg" in printed.err

    files = sorted(out.glob("*.json"))
    assert [f.name for f in files] == sorted(f"{d.id}.json" for d in source.demonstrations)
    back = load_demonstrations(out, world=load_world("breakfast"))
    assert not back.issues
    assert _values(back.demonstrations) == _values(source.demonstrations)
    # each file is the body POST /recognize takes as it is
    one = json.loads(files[0].read_text())
    assert one["schema"] == "demonstration/v1" and one["segments"]


def test_cad120_annotations_convert_with_their_aliases_resolved(tmp_path: Path) -> None:
    data = tmp_path / "annotations" / SAMPLE_ANNOTATIONS.name
    shutil.copytree(SAMPLE_ANNOTATIONS, data)
    out = tmp_path / "json"
    assert main(["convert", str(data.parent), str(out), "--world", "cad120"]) == 0

    cad120 = load_world("cad120")
    source = detect_and_load(data.parent, world=cad120)
    back = load_demonstrations(out, world=cad120)
    assert not back.issues and len(back.demonstrations) == len(source.demonstrations) > 0
    assert _values(back.demonstrations) == _values(source.demonstrations)
    # the annotations say "cleaning" and "cleanable"; the files say what they stand for
    written = " ".join(p.read_text() for p in out.glob("*.json"))
    assert '"cleaning"' not in written and '"cleanable"' not in written
    assert '"scrubbing"' in written and '"scrubbable"' in written


def test_existing_files_are_kept_unless_forced(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = tmp_path / "annotations" / SAMPLE_ANNOTATIONS.name
    shutil.copytree(SAMPLE_ANNOTATIONS, data)
    out = tmp_path / "json"
    assert main(["convert", str(data.parent), str(out)]) == 0
    kept = next(out.glob("*.json"))
    kept.write_text("mine")
    capsys.readouterr()

    assert main(["convert", str(data.parent), str(out)]) == 2
    refused = capsys.readouterr().err
    assert "already exist" in refused and "--force overwrites them" in refused
    assert kept.read_text() == "mine"
    assert main(["convert", str(data.parent), str(out), "--force"]) == 0
    assert json.loads(kept.read_text())["id"] == kept.stem


def test_an_unknown_world_names_the_nearest_bundled_one(tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["convert", str(BREAKFAST_SAMPLE_ROOT), str(tmp_path / "out"), "--world", "brekfast"])
    assert "unknown world 'brekfast'" in str(exc.value)
    assert "did you mean 'breakfast'?" in str(exc.value)
    assert not (tmp_path / "out").exists()

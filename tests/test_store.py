"""The model store (service.store.ModelStore): round trips, corrupt files, crashes between
a model's file and the manifest, and two stores on one folder."""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest

from service.data import SAMPLE_DEMOS
from service.models import IntentModel, train_model
from service.store import ModelStore


@functools.cache
def _tiny_document() -> str:
    from service.data.loaders import load_demonstrations

    demos = [
        d
        for d in load_demonstrations(SAMPLE_DEMOS).demonstrations
        if d.id in ("0510175431", "0510175855")
    ]
    return json.dumps(train_model(demos, None, model_id="tiny", levels=["symbolic"]).to_dict())


def _tiny_model(model_id: str) -> IntentModel:
    return IntentModel.from_dict({**json.loads(_tiny_document()), "id": model_id})


def test_store_round_trip_and_corrupt_files(tmp_path: Path) -> None:
    store = ModelStore(tmp_path)
    for name in ("a", "b", "c"):
        store.save(_tiny_model(name))
    assert store.ids() == ["a", "b", "c"]
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    # Corrupt b (truncated) and delete c's file: a new store serves a alone and says why.
    b_file = tmp_path / manifest["models"]["b"]["file"]
    b_file.write_bytes(b_file.read_bytes()[:100])
    (tmp_path / manifest["models"]["c"]["file"]).unlink()
    reopened = ModelStore(tmp_path)
    assert reopened.ids() == ["a"]
    listing = {i.id: i for i in reopened.listing()}
    assert "checksum" in listing["b"].error and "missing" in listing["c"].error
    assert reopened.get("a").to_dict() == store.get("a").to_dict()
    # Replacing a refused model repairs it; deleting removes its file.
    reopened.save(_tiny_model("b"))
    assert ModelStore(tmp_path).ids() == ["a", "b"]
    assert reopened.delete("a") and not reopened.delete("a")
    assert not any(p.name.startswith("a.") for p in tmp_path.iterdir())


def test_store_crash_between_file_and_manifest_keeps_the_old_model(
    tmp_path: Path, monkeypatch
) -> None:
    store = ModelStore(tmp_path)
    old = _tiny_model("m")
    store.save(old)
    new = _tiny_model("m")
    new.description = "newer"

    def crash(entries) -> None:
        raise OSError("power cut")

    monkeypatch.setattr(store, "_write_manifest", crash)
    with pytest.raises(OSError):
        store.save(new)
    files = sorted(p.name for p in tmp_path.glob("m.*.json"))
    assert len(files) == 2  # the new file was written, the manifest was not
    reopened = ModelStore(tmp_path)
    assert reopened.get("m").description == ""
    assert len(list(tmp_path.glob("m.*.json"))) == 1  # the orphan was removed


def test_corrupt_manifest_is_set_aside(tmp_path: Path) -> None:
    store = ModelStore(tmp_path)
    store.save(_tiny_model("a"))
    (tmp_path / "manifest.json").write_text("{not json")
    broken = ModelStore(tmp_path)
    assert broken.ids() == []
    broken.save(_tiny_model("b"))
    assert list(tmp_path.glob("manifest.json.corrupt-*"))
    assert ModelStore(tmp_path).ids() == ["b"]


def test_two_stores_on_one_directory_see_each_other(tmp_path: Path) -> None:
    one, two = ModelStore(tmp_path), ModelStore(tmp_path)
    one.save(_tiny_model("shared"))
    assert two.get("shared").to_dict() == one.get("shared").to_dict()
    two.delete("shared")
    assert one.get("shared") is None

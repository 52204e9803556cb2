"""The Breakfast world (service/worlds/breakfast), its loader (service/data/breakfast_files)
and its bundled sample (service/data/breakfast)."""

from __future__ import annotations

from collections.abc import Iterator
from itertools import groupby
from pathlib import Path

import pytest

from service.data import BREAKFAST_SAMPLE
from service.data.breakfast_files import identify, is_breakfast_root, read_breakfast
from service.data.loaders import detect_and_load
from service.data.reports import Issues, LoadError
from service.demonstration import Demonstration
from service.worlds import World, load_world


@pytest.fixture(scope="module")
def world() -> World:
    return load_world("breakfast")


@pytest.fixture(scope="module")
def sample() -> list[dict]:
    issues = Issues(strict=False)
    demos = [d for d, _ in read_breakfast(BREAKFAST_SAMPLE, issues=issues)]
    # the one camera of the sample that labels its demonstration otherwise (P34's fried egg)
    assert [i.path.parts[-3:] for i in issues.items] == [("P34", "cam01", "P34_friedegg.txt")]
    return demos


@pytest.fixture(scope="module")
def kb(world: World) -> Iterator[object]:
    from service.advisor.ontology import OntologyKB

    yield OntologyKB.load(world=world)


def test_the_world_names_the_dataset(world: World) -> None:
    assert world.intents == (
        "cereals", "coffee", "fried_egg", "juice", "milk",
        "pancake", "salad", "sandwich", "scrambled_egg", "tea",
    )  # fmt: skip
    assert world.intent_labels["salat"] == "salad"
    assert len(world.labels) == 47 and world.idle_labels == {"SIL"}
    assert world.labels["put_egg2plate"].objects == {"egg": "placeable", "plate": "containable"}
    named = {t for rule in world.labels.values() for t in rule.objects}
    assert named == set(world.object_types)


@pytest.mark.java
def test_the_ontology_reasons_every_type(world: World, kb) -> None:
    assert kb.known_types == list(world.object_types)
    # what a label says an object does is what O-PrO says its type offers, so the Advisor can
    # infer it
    for label, rule in world.labels.items():
        for kind, affordance in rule.objects.items():
            assert affordance in kb.object(kind).affordances, (label, kind)
    assert "cutter" in kb.object("knife").affordances
    assert "squeezer" in kb.object("squeezer").affordances
    assert "heatable" in kb.object("pan").affordances
    assert "drinkable" not in kb.object("bowl").affordances


@pytest.mark.java
@pytest.mark.parametrize("one, other", [("cup", "glass"), ("bowl", "plate")])
def test_objects_of_one_use_afford_the_same(world: World, kb, one: str, other: str) -> None:
    assert world.use_of(kb.object(one).affordances) == world.use_of(kb.object(other).affordances)


def test_the_sample_has_every_demonstration_once(sample: list[dict]) -> None:
    assert len(sample) == 183
    assert len({d["subject"] for d in sample}) == 19
    assert len({d["intent"] for d in sample}) == 10
    assert len({(d["subject"], d["intent"]) for d in sample}) == 183


def test_every_label_of_the_sample_maps(world: World) -> None:
    labels = {
        line.split()[1]
        for path in BREAKFAST_SAMPLE.rglob("*.txt")
        for line in path.read_text().splitlines()
    }
    # all of mapping.txt's labels but pour_sugar and stir_tea, which only other people's
    # videos have
    assert (set(world.labels) | world.idle_labels) - labels == {"pour_sugar", "stir_tea"}


def test_segments_say_what_the_labels_say(sample: list[dict], world: World) -> None:
    (demo,) = (d for d in sample if d["id"].startswith("P16_cereals."))
    assert demo["id"] == "P16_cereals.cam01.stereo01.webcam01.webcam02"
    assert demo["objects"] == [{"id": "cereals", "type": "cereals"}, {"id": "milk", "type": "milk"}]
    assert demo["segments"][:2] == [
        {"start": 1, "end": 9, "action": world.idle_action, "affordances": {}},
        {"start": 10, "end": 269, "action": "pouring", "affordances": {"cereals": "pourable"}},
    ]


FRAMES = ["SIL"] * 3 + ["take_cup"] * 4 + ["pour_milk"] * 2 + ["SIL"]


def _ground_truth(folder: Path, camera: str, labels: list[str], activity: str = "milk") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"P01_{camera}_P01_{activity}.txt"
    path.write_text("".join(f"{label}\n" for label in labels))
    return path


def _coarse(root: Path, camera: str, labels: list[str]) -> Path:
    path = root / "P01" / camera / "P01_milk.txt"
    path.parent.mkdir(parents=True)
    lines, frame = [], 1
    for label, run in groupby(labels):
        n = len(list(run))
        lines.append(f"{frame}-{frame + n - 1} {label}\n")
        frame += n
    path.write_text("".join(lines))
    return path


def test_both_layouts_give_one_demonstration(tmp_path: Path) -> None:
    flat = _ground_truth(tmp_path / "groundTruth", "cam01", FRAMES)
    nested = _coarse(tmp_path / "segmentation_coarse", "cam01", FRAMES)
    assert identify(flat) == identify(nested) == ("P01", "cam01", "milk")
    assert is_breakfast_root(tmp_path / "groundTruth")
    read = [list(read_breakfast(tmp_path / f)) for f in ("groundTruth", "segmentation_coarse")]
    assert read[0][0][0] == read[1][0][0]
    assert read[0][0][0]["segments"][1] == {
        "start": 4, "end": 7, "action": "taking", "affordances": {"cup": "movable"},
    }  # fmt: skip


def test_camera_copies_are_one_demonstration(tmp_path: Path) -> None:
    # the cameras agree on the labels, not quite on the boundaries; one camera disagrees
    _ground_truth(tmp_path, "webcam01", FRAMES)
    _ground_truth(tmp_path, "cam02", ["SIL"] + FRAMES)
    _ground_truth(tmp_path, "cam01", FRAMES[:7] + ["SIL"])
    issues = Issues(strict=False)
    ((demo, path),) = read_breakfast(tmp_path, issues=issues)
    assert demo["id"] == "P01_milk.cam01.cam02.webcam01"
    assert path.name == "P01_cam02_P01_milk.txt"  # the first camera of those that agree
    assert demo["segments"][0] == {"start": 1, "end": 4, "action": "null", "affordances": {}}
    assert [i.path.name for i in issues.items] == ["P01_cam01_P01_milk.txt"]


def test_an_unknown_label_is_named_with_its_line_and_the_nearest(tmp_path: Path) -> None:
    path = _ground_truth(tmp_path, "cam01", ["SIL", "take_cup", "pour_milkk"])
    with pytest.raises(LoadError) as raised:
        list(read_breakfast(tmp_path, issues=Issues(strict=True)))
    (issue,) = raised.value.issues
    assert (issue.path, issue.line) == (path, 3)
    assert "'pour_milkk'" in issue.message and "did you mean 'pour_milk'?" in issue.message
    assert str(issue).startswith(f"{path}:3: unknown label")


def test_a_line_of_neither_layout_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "P01" / "cam01" / "P01_milk.txt"
    path.parent.mkdir(parents=True)
    path.write_text("1-3 SIL\n4 take_cup\n")
    issues = Issues(strict=False)
    assert list(read_breakfast(tmp_path, issues=issues)) == []
    assert [(i.path, i.line) for i in issues.items] == [(path, 2)]


def test_the_sample_loads_as_demonstrations_of_its_world(sample: list[dict]) -> None:
    report = detect_and_load(BREAKFAST_SAMPLE)
    assert (report.source, report.world) == ("breakfast", "breakfast")
    assert [d.model_dump(by_alias=True, exclude_none=True) for d in report.demonstrations] == [
        Demonstration.model_validate(d).model_dump(by_alias=True, exclude_none=True) for d in sample
    ]


@pytest.mark.java
def test_what_each_drink_and_ingredient_is_for_tells_them_apart(world: World, kb) -> None:
    def use(kind: str) -> str:
        return world.use_of(kb.object(kind).affordances)

    # all flow alike (pourable, stirrable); what they are for differs: a hot drink, milk (a
    # drink added to others), a cold drink, a cooking fat
    assert len({use("coffee"), use("milk"), use("juice"), use("oil")}) == 4
    assert use("coffee") == use("tea") and use("juice") == use("water")
    assert use("oil") != use("water")
    # sugar and cocoa powder are added for their taste, as salt and pepper are; flour is not
    assert "addable" in kb.object("sugar").affordances
    assert "addable" in kb.object("powder").affordances
    assert "addable" not in kb.object("flour").affordances


@pytest.mark.java
def test_a_model_of_breakfast_labels_weighs_the_scene(world: World, kb, sample: list[dict]) -> None:
    from service.advisor.in_process import InProcessAdvisor
    from service.recognizer import IntentRecognizer
    from service.scae.engine import SCAE

    reader = SCAE(InProcessAdvisor.load(ontology=kb))
    demos = [
        Demonstration.model_validate(d)
        for d in sample
        if d["intent"] in ("coffee", "milk") and d["subject"] in ("P16", "P17", "P18")
    ]
    trajectories = [reader.trajectory(d, "symbolic") for d in demos]
    model = IntentRecognizer(world="breakfast", calibrate=False).fit(
        trajectories, [d.intent for d in demos]
    )
    # its labels name every object a step acts on, so which objects it handles is evidence
    assert model.scene_ is not None
    assert world.use_of(kb.object("coffee").affordances) in model.scene_.kinds

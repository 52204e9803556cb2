"""An intent is read from what is done: a Breakfast model's answer does not change with a
camera's copy, the objects' ids or their order, the pace, an idle (SIL) segment at either end,
or an object swapped for one its world's ontology says has the same use (a cup for a glass, a
bowl for a plate). The model is learned from the bundled sample's people but one, the
demonstrations are that one person's."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from service.advisor.in_process import InProcessAdvisor
from service.data import BREAKFAST_SAMPLE
from service.data.loaders import detect_and_load
from service.demonstration import Demonstration
from service.models import IntentModel, train_model
from service.recognizer import IntentRecognizer
from service.worlds import load_world

pytestmark = pytest.mark.java  # the objects' uses are what HermiT infers of their types

WORLD = load_world("breakfast")
HELD_OUT = "P17"  # who uses a glass (juice), a plate and a bowl


@pytest.fixture(scope="module")
def demos() -> list[Demonstration]:
    return detect_and_load(BREAKFAST_SAMPLE).demonstrations


@pytest.fixture(scope="module")
def model(demos: list[Demonstration]) -> IntentModel:
    training = [d for d in demos if d.subject != HELD_OUT]
    advisor = InProcessAdvisor.load(world=WORLD)
    return train_model(
        training,
        advisor,
        model_id="invariance",
        levels=["symbolic"],
        recognizer=IntentRecognizer(world=WORLD.name, calibrate=False),
        world=WORLD,
    )


@pytest.fixture(scope="module")
def held_out(demos: list[Demonstration]) -> list[Demonstration]:
    return [d for d in demos if d.subject == HELD_OUT]


def answer(model: IntentModel, demo: Demonstration) -> tuple[str, list[tuple[str, float]]]:
    recognition = model.recognize(demo).recognition
    return recognition.intent, [(i, round(s, 9)) for i, s in recognition.ranking.ranked]


def changed(demo: Demonstration, **parts: object) -> Demonstration:
    return Demonstration.model_validate(demo.model_dump(by_alias=True) | parts)


def test_a_cameras_copy_is_the_same_demonstration(
    model: IntentModel, held_out: list[Demonstration], tmp_path: Path
) -> None:
    """Each camera's file of a demonstration, read alone, is answered as the merged one."""
    demo = next(d for d in held_out if len(d.id.split(".")) > 2)
    person, activity = demo.id.split(".")[0].split("_", 1)
    expected = answer(model, demo)
    for camera in demo.id.split(".")[1:]:
        folder = tmp_path / camera / person / camera
        folder.mkdir(parents=True)
        source = BREAKFAST_SAMPLE / person / camera
        shutil.copy(source / f"{person}_{activity}.txt", folder)
        (copy,) = detect_and_load(tmp_path / camera).demonstrations
        assert answer(model, copy) == expected, camera


def test_object_ids_and_their_order_do_not_matter(
    model: IntentModel, held_out: list[Demonstration]
) -> None:
    for demo in held_out:
        ids = {o.id: f"thing{i}" for i, o in enumerate(reversed(demo.objects))}
        renamed = changed(
            demo,
            objects=[{"id": ids[o.id], "type": o.type} for o in reversed(demo.objects)],
            segments=[
                s.model_dump() | {"affordances": {ids[o]: f for o, f in s.affordances.items()}}
                for s in demo.segments or []
            ],
        )
        assert answer(model, renamed) == answer(model, demo), demo.id


def test_the_pace_does_not_matter(model: IntentModel, held_out: list[Demonstration]) -> None:
    for demo in held_out:
        slower = changed(
            demo,
            segments=[
                s.model_dump() | {"start": 2 * s.start, "end": 2 * s.end + 1}
                for s in demo.segments or []
            ],
        )
        assert answer(model, slower) == answer(model, demo), demo.id


def test_an_idle_segment_at_either_end_does_not_matter(
    model: IntentModel, held_out: list[Demonstration]
) -> None:
    idle = WORLD.idle_action
    for demo in held_out:
        segments = [s.model_dump() for s in demo.segments or []]
        while segments and segments[0]["action"] == idle and not segments[0]["affordances"]:
            segments.pop(0)
        while segments and segments[-1]["action"] == idle and not segments[-1]["affordances"]:
            segments.pop()
        bare = changed(demo, segments=segments)
        first, last = segments[0]["start"], segments[-1]["end"]
        padded = (
            changed(
                demo,
                segments=[
                    {"start": first - 10, "end": first - 1, "action": idle, "affordances": {}},
                    *segments,
                    {"start": last + 1, "end": last + 40, "action": idle, "affordances": {}},
                ],
            )
            if first > 10
            else bare
        )
        assert answer(model, bare) == answer(model, demo) == answer(model, padded), demo.id


@pytest.mark.parametrize("pair", [("cup", "glass"), ("bowl", "plate")])
def test_an_object_swapped_for_one_of_the_same_use(
    model: IntentModel, held_out: list[Demonstration], pair: tuple[str, str]
) -> None:
    """Each demonstration with one of the pair and not the other has it swapped for the
    other (the world's ontology gives both the same use)."""
    swapped = 0
    for demo in held_out:
        types = {o.type for o in demo.objects}
        if len(types & set(pair)) != 1:
            continue
        one = (types & set(pair)).pop()
        other = pair[1] if one == pair[0] else pair[0]
        swapped += 1
        renamed = changed(
            demo,
            objects=[
                {"id": o.id, "type": other if o.type == one else o.type} for o in demo.objects
            ],
        )
        assert answer(model, renamed) == answer(model, demo), (demo.id, one, other)
    assert swapped  # the held-out person uses one of them

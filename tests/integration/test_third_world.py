"""A world made from files alone (docs/worlds.md's example, docs/examples/worlds/warehouse)
served by a real ``affirl serve`` beside CAD-120: listed by GET /worlds, a model trained in it
by POST /models, a held-out demonstration recognised, a name the world lacks refused with the
world's names, and a symbolic stream ending with /recognize's answer."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from answers import comparable
from live import REPO, Server, wait_job

from service.worlds import World, read_world

EXAMPLE = REPO / "docs" / "examples" / "worlds" / "warehouse"
KEY = "third-world-key"
HEADERS = {"X-API-Key": KEY}
MODEL = "warehouse-jobs"
TRAINED_ON = ("W1", "W2")
HELD_OUT = "W3"


def script(intent: str, variant: int) -> list[str]:
    """The labels of one demonstration of ``intent``: a few variants of each job (how many
    boxes or items, what is counted), as different people and days would do it."""
    n = 1 + variant % 3
    if intent == "receive_goods":
        return ["take_scanner"] + ["pick_box", "scan_box", "carry_box", "place_box2shelf"] * n
    if intent == "pack_order":
        items = ["reach_shelf", "pick_item", "scan_item", "place_item2box"] * n
        return ["take_scanner", "open_box", *items, "seal_box", "pick_box", "place_box2cart",
                "push_cart"]  # fmt: skip
    assert intent == "count_stock"
    counted = ["scan_item", "scan_box"] if variant % 2 else ["scan_item"]
    return ["take_scanner"] + ["reach_shelf", *counted] * (n + 1)


def demonstration(world: World, person: str, intent: str, variant: int) -> dict:
    """A labelled demonstration/v1 document of the world, from its [labels.map]: each label
    its action and its named objects' affordances (an object's id is its type: one of each),
    between idle stretches of the world's idle action; a person's own pace."""
    pace = 12 + 5 * int(person[1:])
    segments, types, frame = [], set(), 1

    def add(action: str, affordances: dict[str, str], length: int) -> None:
        nonlocal frame
        segments.append(
            {
                "start": frame,
                "end": frame + length - 1,
                "action": action,
                "affordances": affordances,
            }
        )
        frame += length

    add(world.idle_action, {}, 5)
    for i, label in enumerate(script(intent, variant)):
        rule = world.labels[label]
        types.update(rule.objects)
        add(rule.action, dict(rule.objects), pace + (i * 7 + variant) % 9)
    add(world.idle_action, {}, 5)
    return {
        "schema": "demonstration/v1",
        "id": f"{person}_{intent}_{variant}",
        "subject": person,
        "intent": intent,
        "objects": [{"id": t, "type": t} for t in sorted(types)],
        "segments": segments,
    }


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The example world's files copied as a user would: nothing but the folder."""
    copy = tmp_path_factory.mktemp("worlds") / "warehouse"
    shutil.copytree(EXAMPLE, copy)
    return copy


@pytest.fixture(scope="module")
def world(folder: Path) -> World:
    return read_world(folder)


@pytest.fixture(scope="module")
def store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("store")


def serve(store: Path, folder: Path, log: Path) -> Server:
    """A server of CAD-120 (the Advisor's world, no default model) and the folder's world."""
    return Server(store, log, key=KEY, levels="none", env={"AFFIRL_WORLDS": f"cad120,{folder}"})


@pytest.fixture(scope="module")
def server(
    store: Path, folder: Path, world: World, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[Server]:
    live = serve(store, folder, tmp_path_factory.mktemp("logs") / "third-world.log")
    try:
        live.wait_ready()
        training = [
            demonstration(world, person, intent, variant)
            for person in TRAINED_ON
            for intent in world.intents
            for variant in range(2)
        ]
        body = {
            "id": MODEL,
            "world": world.name,
            "levels": ["symbolic"],
            "demonstrations": training,
        }
        r = live.http.post("/models", json=body, headers=HEADERS)
        assert r.status_code == 202, r.text
        job = wait_job(live.http, r.json())
        assert job["state"] == "succeeded", (job, live.tail())
        yield live
    finally:
        live.stop()


def recognize(http: httpx.Client, demo: dict) -> httpx.Response:
    return http.post("/recognize", json={"demonstration": demo, "model": MODEL})


def test_the_served_worlds_list_the_folders_vocabulary(server: Server, world: World) -> None:
    listed = {w["name"]: w for w in server.http.get("/worlds").json()["worlds"]}
    assert set(listed) == {"cad120", "warehouse"}
    assert listed["cad120"]["default"] and not listed["warehouse"]["default"]
    served = {k: v for k, v in listed["warehouse"].items() if k != "default"}
    assert served == world.vocabulary()
    assert served["intents"] == ["count_stock", "pack_order", "receive_goods"]
    assert "scanning" in served["actions"] and served["action_aliases"]["taping"] == "sealing"

    # ready once the folder's own Advisor has reasoned its module too (HermiT, no MLN weights)
    advisors = server.http.get("/ready").json()["checks"]["world_advisors"]
    assert advisors["warehouse"]["ready"], advisors
    assert advisors["warehouse"]["ontology"]["reasoned"], advisors

    model = server.http.get(f"/models/{MODEL}").json()
    assert model["training"]["world"] == {"name": "warehouse", "digest": world.digest}
    assert model["intents"] == list(world.intents)


@pytest.mark.parametrize("intent", ["count_stock", "pack_order", "receive_goods"])
def test_a_held_out_person_is_recognised(server: Server, world: World, intent: str) -> None:
    r = recognize(server.http, demonstration(world, HELD_OUT, intent, variant=2))
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["model"] == MODEL and answer["level"] == "symbolic"
    assert answer["ranking"][0]["intent"] == intent, answer["ranking"]


def test_an_action_the_world_lacks_is_refused_with_its_names(server: Server, world: World) -> None:
    demo = demonstration(world, HELD_OUT, "count_stock", variant=0)
    demo["segments"][2]["action"] = "scaning"
    r = recognize(server.http, demo)
    assert r.status_code == 422, r.text
    problem = r.json()
    (error,) = problem["errors"]
    assert error["field"].endswith("segments[2].action")
    assert "did you mean 'scanning'?" in error["reason"]
    assert all(action in error["reason"] for action in world.actions)
    assert "warehouse" in problem["detail"] + error["reason"]


def test_an_alias_is_read_as_the_action_it_stands_for(server: Server, world: World) -> None:
    demo = demonstration(world, HELD_OUT, "pack_order", variant=1)
    sealing = next(s for s in demo["segments"] if s["action"] == "sealing")
    answer = recognize(server.http, demo).json()
    sealing["action"] = "taping"
    aliased = recognize(server.http, demo)
    assert aliased.status_code == 200, aliased.text
    assert aliased.json()["ranking"] == answer["ranking"]


def test_a_symbolic_stream_ends_with_the_answer_of_recognize(server: Server, world: World) -> None:
    http = server.http
    demo = demonstration(world, HELD_OUT, "pack_order", variant=0)
    r = http.post(
        "/streams", json={"objects": demo["objects"], "level": "symbolic", "model": MODEL}
    )
    assert r.status_code == 201, r.text
    stream = r.json()["id"]
    segments = demo["segments"]
    answers = []
    for i in range(0, len(segments), 3):
        r = http.post(f"/streams/{stream}/frames", json={"segments": segments[i : i + 3]})
        assert r.status_code == 200, r.text
        answers.append(r.json())
    r = http.post(f"/streams/{stream}/frames", json={"end": True})
    assert r.status_code == 200, r.text
    last = r.json()
    assert last["ended"] and not any(a["ended"] for a in answers)
    assert last["frames_seen"] == len(segments) and last["last_frame"] == segments[-1]["end"]
    whole = recognize(http, demo)
    assert whole.status_code == 200, whole.text
    assert comparable(last["recognition"]) == comparable(whole.json())
    assert last["recognition"]["ranking"][0]["intent"] == "pack_order"
    assert http.delete(f"/streams/{stream}").status_code == 204


def test_another_server_of_the_folder_reloads_the_model(
    server: Server, store: Path, folder: Path, world: World, tmp_path: Path
) -> None:
    """The stored model names its world; a process that serves the folder reads it again
    (the store is shared, as replicas share it)."""
    demo = demonstration(world, HELD_OUT, "receive_goods", variant=1)
    with serve(store, folder, tmp_path / "again.log") as again:
        again.wait_ready()
        listed = {m["id"]: m for m in again.http.get("/models").json()["models"]}
        assert listed[MODEL]["available"], listed[MODEL]
        r = recognize(again.http, demo)
        assert r.status_code == 200, r.text
    assert r.json()["ranking"] == recognize(server.http, demo).json()["ranking"]

"""``/samples``: the served worlds' bundled samples, listed and served (what the recognition
page offers to recognise)."""

from __future__ import annotations

from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app
from service.api.settings import Settings
from service.data import SAMPLE_DEMOS
from service.demonstration import Demonstration
from service.worlds import load_world

FILES = sorted(SAMPLE_DEMOS.glob("*.json"))


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    # no lifespan: the samples need neither the Advisor nor the store
    return TestClient(create_app(Settings(models=tmp_path)))


def test_every_bundled_demonstration_is_listed_with_what_it_carries(client: TestClient) -> None:
    r = client.get("/samples")
    assert r.status_code == 200
    samples = r.json()["samples"]
    listed = {s["id"]: s for s in samples if s["world"] == "cad120"}
    assert sorted(listed) == [p.stem for p in FILES]
    assert {s["model"] for s in listed.values()} == {"default"}
    # the other served world's sample, each demonstration once (its cameras merged), read by
    # the model the service learns from it
    breakfast = [s for s in samples if s["world"] == "breakfast"]
    assert len(breakfast) == 183 and {s["model"] for s in breakfast} == {"breakfast"}
    assert len({s["subject"] for s in breakfast}) == 19
    for path in FILES:
        demo = Demonstration.model_validate_json(path.read_bytes())
        summary = listed[path.stem]
        assert summary["levels"] == demo.levels
        assert summary["intent"] == demo.intent and summary["subject"] == demo.subject
        assert summary["objects"] == [o.model_dump() for o in demo.objects]
        assert summary["bytes"] == path.stat().st_size
        assert summary["first_frame"] <= summary["last_frame"]
    # a labelled-only demonstration spans its segments; one with relations its frames
    labelled = next(s for s in listed.values() if s["levels"] == ["symbolic"])
    segments = Demonstration.model_validate_json(
        (SAMPLE_DEMOS / f"{labelled['id']}.json").read_bytes()
    ).segments
    assert segments is not None
    assert (labelled["first_frame"], labelled["last_frame"]) == (
        segments[0].start,
        segments[-1].end,
    )


def test_a_sample_is_served_as_bundled(client: TestClient) -> None:
    path = FILES[0]
    r = client.get(f"/samples/{path.stem}")
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    assert r.content == path.read_bytes()


def test_a_sample_of_another_layout_is_served_as_demonstration_v1(client: TestClient) -> None:
    """A Breakfast demonstration (read from its label files) is served as the demonstration
    /recognize takes, in its world's names."""
    listed = client.get("/samples").json()["samples"]
    sample = next(s for s in listed if s["world"] == "breakfast")
    demo = Demonstration.model_validate_json(client.get(f"/samples/{sample['id']}").content)
    assert demo.id == sample["id"] and demo.intent == sample["intent"]
    assert {s.action for s in demo.segments or []} <= set(load_world("breakfast").actions)


def test_an_unknown_sample_is_a_404_naming_the_known_ones(client: TestClient) -> None:
    r = client.get("/samples/nope")
    assert r.status_code == 404
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["field"] == "sample_id" and FILES[0].stem in problem["known"]
    too_long = client.get("/samples/" + "x" * 65)
    assert too_long.status_code == 422
    assert too_long.json()["errors"][0]["field"] == "path.sample_id"


def test_samples_are_reads_keyed_like_the_others(tmp_path: Path) -> None:
    keyed = TestClient(create_app(Settings(models=tmp_path, read_key="r", api_key="w")))
    assert keyed.get("/samples").status_code == 401
    assert keyed.get(f"/samples/{FILES[0].stem}").status_code == 401
    for key in ("r", "w"):
        assert keyed.get("/samples", headers={"X-API-Key": key}).status_code == 200

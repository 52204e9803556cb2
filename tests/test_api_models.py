"""``/models`` and ``/jobs``: a model trained from uploaded demonstrations, used and deleted;
the refusals before a job; a failed job storing nothing; the intents a level left out; the
MLNs learned into the model.

The tests share the session's model store (tests/conftest.py); each trains under its own id."""

from __future__ import annotations

import copy
import time

import pytest
from api_support import DEMOS, KEY, RELATIONS_ONLY, SYMBOLIC, problem
from fastapi.testclient import TestClient

from service.demonstration import Demonstration
from service.models import data_fingerprint

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def wait_job(client: TestClient, job: dict, timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    while job["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.1)
        job = client.get(f"/jobs/{job['id']}").json()
    return job


def test_train_use_and_delete_a_model(client: TestClient) -> None:
    demos = [DEMOS[i] for i in ("0510175411", "0510175829", "0510180218", "1204144410")]
    r = client.post(
        "/models",
        json={
            "id": "small",
            "demonstrations": demos,
            "levels": ["symbolic"],
            "method": "likelihood",
            "description": "four",
        },
        headers={"X-API-Key": KEY},
    )
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"/jobs/{r.json()['id']}"
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    assert job["result"]["levels"] == ["symbolic"] and job["progress"]
    detail = client.get("/models/small").json()
    assert detail["intents"] == [
        "arranging_objects",
        "picking_objects",
        "stacking_objects",
        "taking_food",
    ]
    weights = detail["levels"]["symbolic"]["weights"]["taking_food"]
    assert set(weights) == set(detail["levels"]["symbolic"]["feature_names"])
    # the training data's fingerprint, as `affirl train` stores it too
    sent = [Demonstration.model_validate(d) for d in demos]
    assert detail["training"]["data_sha256"] == data_fingerprint(sent)
    listed = {m["id"]: m for m in client.get("/models").json()["models"]}
    assert listed["small"]["available"] and listed["default"]["available"]
    answer = client.post(
        "/recognize", json={"demonstration": DEMOS["0510180342"], "model": "small"}
    ).json()
    assert answer["model"] == "small" and answer["method"] == "likelihood"
    png = client.get("/models/small/reward.png")
    assert png.headers["content-type"] == "image/png" and png.content[:4] == b"\x89PNG"
    advice = client.get("/advice/intent", params={"model": "small"}).json()
    assert advice["levels"]["symbolic"]["intents"] == detail["intents"]
    # An existing id needs "replace"; "default" is reserved and cannot be deleted.
    again = {"id": "small", "demonstrations": demos}
    assert (
        "replace"
        in problem(client.post("/models", json=again, headers={"X-API-Key": KEY}), 409)["detail"]
    )
    problem(
        client.post("/models", json={**again, "id": "default"}, headers={"X-API-Key": KEY}), 409
    )
    problem(client.delete("/models/default", headers={"X-API-Key": KEY}), 409)
    assert client.delete("/models/small", headers={"X-API-Key": KEY}).status_code == 204
    problem(client.get("/models/small"), 404)
    problem(client.delete("/models/small", headers={"X-API-Key": KEY}), 404)


def test_training_refusals_happen_before_a_job(client: TestClient) -> None:
    key = {"X-API-Key": KEY}
    unlabelled = {k: v for k, v in DEMOS[SYMBOLIC].items() if k != "intent"}
    body = problem(
        client.post("/models", json={"id": "x", "demonstrations": [unlabelled]}, headers=key), 422
    )
    assert "nothing to train" in body["detail"]
    spoon = copy.deepcopy(DEMOS[RELATIONS_ONLY])
    spoon["objects"][0]["type"] = "spoon"
    body = problem(
        client.post("/models", json={"id": "x", "demonstrations": [spoon]}, headers=key), 422
    )
    assert body["errors"][0]["field"] == "body.demonstrations[0].objects[0].type"
    # a world the service does not serve, with the nearest that it does
    body = problem(
        client.post(
            "/models",
            json={"id": "x", "demonstrations": [DEMOS[SYMBOLIC]], "world": "breakfst"},
            headers=key,
        ),
        422,
    )
    assert "did you mean 'breakfast'?" in body["detail"]
    problem(
        client.post("/models", json={"id": "../x", "demonstrations": [unlabelled]}, headers=key),
        422,
    )


def test_a_failed_job_stores_nothing(client: TestClient, monkeypatch) -> None:
    store = client.app.state.backend.store

    def full(model):
        raise OSError("No space left on device")

    monkeypatch.setattr(store, "save", full)
    r = client.post(
        "/models",
        json={"id": "doomed", "levels": ["symbolic"], "demonstrations": [DEMOS[SYMBOLIC]]},
        headers={"X-API-Key": KEY},
    )
    job = wait_job(client, r.json())
    assert job["state"] == "failed" and "No space left" in job["error"]["detail"]
    monkeypatch.undo()
    problem(client.get("/models/doomed"), 404)
    assert "doomed" not in [m["id"] for m in client.get("/models").json()["models"]]


def test_training_says_which_intents_a_level_left_out(client: TestClient) -> None:
    labelled = [DEMOS[i] for i in ("0510175411", "0510180218")]  # arranging, taking food
    meal = {**DEMOS[RELATIONS_ONLY], "id": "meal"}  # having_meal, relations only
    r = client.post(
        "/models",
        json={"id": "partial", "demonstrations": [*labelled, meal], "levels": ["symbolic"]},
        headers={"X-API-Key": KEY},
    )
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    why = "none of its 1 demonstrations has the segments the symbolic level learns from"
    trained = job["result"]["trained"]["symbolic"]
    assert trained["left_out"] == {"having_meal": why}
    assert trained["demonstrations_per_intent"] == {"arranging_objects": 1, "taking_food": 1}
    assert any("left out of the symbolic level: having_meal" in p for p in job["progress"])
    detail = client.get("/models/partial").json()
    assert detail["training"]["levels"]["symbolic"]["left_out"] == {"having_meal": why}


def test_post_models_learns_the_mlns_into_the_model_when_asked(client: TestClient) -> None:
    """learn_mln: the MLNs learned from the demonstrations' labelled segments go into the
    model (the CLI's --learn-mln, tests/test_train_cli.py, checks recognition uses them);
    asked of demonstrations without labelled segments it is refused before any job."""
    demos = [DEMOS[i] for i in ("0510180218", "0510181236")]  # segments and relations
    body = {"id": "own-mln", "demonstrations": demos, "levels": ["qualitative"]}
    r = client.post("/models", json={**body, "learn_mln": True}, headers={"X-API-Key": KEY})
    job = wait_job(client, r.json())
    assert job["state"] == "succeeded", job
    assert any("learning the MLNs" in p for p in job["progress"])
    mln = client.get("/models/own-mln").json()["training"]["mln"]
    assert mln["learned_from"] == 2 and set(mln["sha256"]) == {"action", "affordance"}
    bare = {**body, "id": "no-mln", "demonstrations": [DEMOS[RELATIONS_ONLY]], "learn_mln": True}
    refused = problem(client.post("/models", json=bare, headers={"X-API-Key": KEY}), 422)
    assert refused["detail"].startswith("learn_mln: ")

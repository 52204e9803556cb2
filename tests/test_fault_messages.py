"""Faults as a user reads them: the field's path in one style (the service's and the loaders'),
at the path the user sent, and a near miss of a field name told the name it may have meant."""

from __future__ import annotations

from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app
from service.api.settings import Settings

DEMO = {
    "schema": "demonstration/v1",
    "id": "typo",
    "objects": [{"id": "o1", "type": "cup"}],
    "relations": [{"frame": 1, "pairs": {"right_hand|o1": "touch"}}],
}


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> TestClient:
    # no lifespan: these bodies are refused before the Advisor or a model is needed
    return TestClient(create_app(Settings(models=Path(tmp_path_factory.mktemp("store")))))


def _errors(client: TestClient, body: dict) -> list[dict]:
    r = client.post("/recognize", json=body)
    assert r.status_code == 422 and r.headers["content-type"] == "application/problem+json"
    return r.json()["errors"]


def test_a_bare_document_is_told_the_field_it_meant_at_the_path_it_sent(
    client: TestClient,
) -> None:
    body = {k: v for k, v in DEMO.items() if k != "relations"} | {"relation": DEMO["relations"]}
    (error,) = _errors(client, body)
    assert error["field"] == "body.relation" and error["pointer"] == "/relation"
    assert error["reason"] == "Extra inputs are not permitted; did you mean 'relations'?"


def test_near_misses_are_told_at_every_depth(client: TestClient) -> None:
    demo = DEMO | {"objects": [{"id": "o1", "typ": "cup"}]}
    errors = _errors(client, {"demonstration": demo, "levle": "symbolic"})
    reasons = {e["pointer"]: e["reason"] for e in errors}
    assert reasons["/levle"].endswith("did you mean 'level'?")
    assert reasons["/demonstration/objects/0/typ"].endswith("did you mean 'type'?")
    frames = [{"frame": 1, "pair": {"right_hand|o1": "touch"}}]
    reasons = {e["field"]: e["reason"] for e in _errors(client, DEMO | {"relations": frames})}
    assert reasons["body.relations[0].pairs"] == "Field required"
    assert reasons["body.relations[0].pair"].endswith("did you mean 'pairs'?")


def test_a_name_like_none_of_the_fields_gets_no_guess(client: TestClient) -> None:
    (error,) = _errors(client, DEMO | {"colour": "red"})
    assert error["reason"] == "Extra inputs are not permitted"

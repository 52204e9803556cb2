"""The demonstration/v1 JSON Schema: generated from the model, committed, served, and right."""

import json
from pathlib import Path

import jsonschema
import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app
from service.api.settings import Settings
from service.data import SAMPLE_DEMOS
from service.demonstration import json_schema

COMMITTED = Path(__file__).resolve().parents[1] / "clients" / "demonstration-v1.schema.json"


def test_the_committed_schema_is_the_models() -> None:
    assert json.loads(COMMITTED.read_text()) == json_schema()  # `make clients` rewrites it


def test_the_service_serves_it(tmp_path: Path) -> None:
    client = TestClient(create_app(Settings(models=tmp_path)))  # no lifespan: no Advisor
    r = client.get("/schemas/demonstration-v1.json")
    assert r.status_code == 200 and r.json() == json_schema()


def test_every_bundled_demonstration_is_valid_under_it() -> None:
    validator = jsonschema.Draft202012Validator(json_schema())
    for path in sorted(SAMPLE_DEMOS.glob("*.json")):
        assert not list(validator.iter_errors(json.loads(path.read_text()))), path.name


@pytest.mark.parametrize(
    ("change", "where"),
    [
        ({"relations": [{"frame": 1, "pairs": {"head-o1": "near"}}]}, "relations"),
        ({"relations": [{"frame": 1, "pairs": {"head|o1": "close"}}]}, "relations"),
        ({"frames": [{"frame": 1, "joints": {"nose": [0, 0, 1]}}]}, "frames"),
        ({"objects": []}, "objects"),
        ({"segments": [{"start": -1, "end": 3, "action": "moving"}]}, "segments"),
    ],
)
def test_common_mistakes_are_invalid_under_it(change: dict, where: str) -> None:
    demo = {"schema": "demonstration/v1", "id": "d", "objects": [{"id": "o1", "type": "cup"}]}
    demo |= {"segments": [{"start": 0, "end": 3, "action": "moving"}]} | change
    errors = list(jsonschema.Draft202012Validator(json_schema()).iter_errors(demo))
    assert errors and all(e.absolute_path and e.absolute_path[0] == where for e in errors)

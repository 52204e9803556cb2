"""The API keys: writes need ``AFFIRL_API_KEY``'s key (and are refused without one set),
``AFFIRL_READ_KEY`` keys the reads, and the OpenAPI document says which key each operation
takes."""

from __future__ import annotations

from pathlib import Path

import pytest
from api_support import DEMOS, KEY, SYMBOLIC, problem, settings
from fastapi.testclient import TestClient

from service.api.app import create_app

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def test_writes_need_the_key(client: TestClient) -> None:
    body = {"id": "m1", "demonstrations": [DEMOS[SYMBOLIC]]}
    assert "X-API-Key" in problem(client.post("/models", json=body), 401)["detail"]
    problem(client.post("/models", json=body, headers={"X-API-Key": "wrong"}), 401)
    problem(client.delete("/models/m1"), 401)


def test_writes_disabled_without_a_key_and_keyed_reads(tmp_path: Path) -> None:
    # Without the lifespan (no `with`), nothing loads: enough for the key checks.
    closed = TestClient(create_app(settings(tmp_path / "a", api_key=None)))
    body = problem(closed.post("/models", json={"id": "m"}, headers={"X-API-Key": "x"}), 403)
    assert "AFFIRL_API_KEY" in body["detail"]
    keyed = TestClient(create_app(settings(tmp_path / "b", read_key="reader")))
    assert keyed.get("/health").status_code == 200
    problem(keyed.get("/models"), 401)
    problem(keyed.post("/recognize", json=DEMOS[SYMBOLIC]), 401)
    for key in ("reader", KEY):  # the write key also reads; the store is not open: 503
        assert keyed.get("/models", headers={"X-API-Key": key}).status_code == 503


def test_the_document_says_which_key_is_required(tmp_path: Path) -> None:
    """Writes require the key; reads accept one and need it only with AFFIRL_READ_KEY (``{}``
    among the requirements: no key will do), the health checks and the schema take none."""
    document = TestClient(create_app(settings(tmp_path))).get("/openapi.json").json()
    security = {
        (method.upper(), path): operation.get("security")
        for path, operations in document["paths"].items()
        for method, operation in operations.items()
    }
    writes = {("POST", "/models"), ("DELETE", "/models/{model_id}")}
    open_ = {("GET", "/health"), ("GET", "/ready"), ("GET", "/schemas/demonstration-v1.json")}
    assert {op: security[op] for op in writes} == dict.fromkeys(writes, [{"WriteKey": []}])
    assert {op: security[op] for op in open_} == dict.fromkeys(open_, None)
    reads = set(security) - writes - open_
    assert ("POST", "/recognize") in reads and ("GET", "/jobs/{job_id}") in reads
    assert {op: security[op] for op in reads} == dict.fromkeys(reads, [{}, {"ReadKey": []}])
    schemes = document["components"]["securitySchemes"]
    assert {s["name"] for s in schemes.values()} == {"X-API-Key"}
    assert "AFFIRL_READ_KEY" in schemes["ReadKey"]["description"]

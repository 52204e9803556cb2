"""What the in-process tests of the HTTP API share: the app's settings (a temporary model
store, a symbolic-only default model, small limits), the write key, the bundled sample's
demonstrations by id, and the checks of an answer.

The app itself, a FastAPI TestClient over the real backend (HermiT, pracmln), is the
session-scoped ``client`` fixture of ``tests/conftest.py``: built once for every test file
that asks for it. The HTTP-level behaviour of a real uvicorn server is in
``tests/integration/test_http.py``.
"""

from __future__ import annotations

import copy
import json
import time
from pathlib import Path

import httpx
from fastapi.testclient import TestClient

from service.api.problems import PROBLEM_JSON
from service.api.settings import Settings
from service.data import SAMPLE_DEMOS
from service.worlds import load_world

KEY = "test-write-key"
DEMOS = {p.stem: json.loads(p.read_text()) for p in sorted(SAMPLE_DEMOS.glob("*.json"))}
SYMBOLIC = "0510180218"  # taking_food: segments + relations, microwave and cup
LABELS_ONLY = "0510175431"  # arranging_objects: segments only
RELATIONS_ONLY = "0510182019"  # having_meal: relations only


def wait_ready(client: TestClient, timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        r = client.get("/ready")
        if r.status_code == 200:
            return r.json()
        time.sleep(0.2)
    raise AssertionError(f"not ready: {r.json()}")


def settings(tmp: Path, **kw) -> Settings:
    base = {
        "models": tmp,
        "default_levels": ("symbolic",),
        "sample_models": False,
        "api_key": KEY,
        "rules_dir": load_world().rules_dir,
        "max_body": 2 * 1024 * 1024,
        "max_frames": 1000,
        "max_objects": 4,
    }
    return Settings(**{**base, **kw})


def problem(r: httpx.Response, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith(PROBLEM_JSON)
    body = r.json()
    assert body["status"] == status and body["title"] and body["detail"]
    return body


def stable(answer: dict) -> dict:
    """An answer without its timings (which differ from run to run)."""
    answer = copy.deepcopy(answer)
    answer.pop("timing", None)
    for step in answer.get("trajectory", {}).get("steps", []):
        step.pop("seconds", None)
    return answer

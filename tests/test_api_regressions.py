"""Regression tests for faults found by ``make fuzz`` (schemathesis against the live service).

Each test replays what schemathesis sent, in process (FastAPI TestClient), and checks the
answer against the operation's entry in the app's own OpenAPI document, as schemathesis does.
The requests here are refused during request validation, before the backend is used, so the
app is not started (no Advisor, no default model): the tests take milliseconds.
"""

from __future__ import annotations

import logging
from pathlib import Path

import httpx
import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app, redact_access_log
from service.api.problems import PROBLEM_JSON
from service.api.schemas import ProblemDetails
from service.api.settings import Settings

pytestmark = pytest.mark.java  # HermiT reasons the ontology

KEY = "test-write-key"
PROBLEM_REF = "#/components/schemas/ProblemDetails"


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    settings = Settings(
        models=Path(tmp_path_factory.mktemp("store")), default_levels=("symbolic",), api_key=KEY
    )
    return create_app(settings)


@pytest.fixture(scope="module")
def client(app) -> TestClient:
    # No ``with``: the lifespan (Advisor, default model) is not needed for these requests.
    return TestClient(app, headers={"X-API-Key": KEY})


def documented(app, method: str, path: str, status: int) -> dict:
    """The ``content`` the OpenAPI document declares for ``method path`` answering ``status``."""
    operation = app.openapi()["paths"][path][method.lower()]
    assert str(status) in operation["responses"], (
        f"{method} {path}: {status} not documented (only {sorted(operation['responses'])})"
    )
    return operation["responses"][str(status)].get("content", {})


def assert_matches_document(app, method: str, path: str, r: httpx.Response) -> None:
    """The answer's status, media type and body are the ones the document declares."""
    content = documented(app, method, path, r.status_code)
    media_type = r.headers["content-type"].split(";")[0].strip()
    assert media_type in content, (
        f"{method} {path} {r.status_code}: answered {media_type}, documented {sorted(content)}"
    )
    if media_type == PROBLEM_JSON:
        assert content[media_type]["schema"] == {"$ref": PROBLEM_REF}
        ProblemDetails.model_validate(r.json())


LONG = "0" * 65  # over the 64 characters path parameters allow

# Fault 1 (ST105 Undocumented Content-Type): operations whose parameters can fail validation
# but which did not declare 422, so FastAPI documented its default 422 (HTTPValidationError,
# application/json) while the service answers a problem+json document.
UNDOCUMENTED_422 = [
    ("GET", "/jobs/{job_id}", f"/jobs/{LONG}"),
    ("GET", "/models/{model_id}", f"/models/{LONG}"),
    ("DELETE", "/models/{model_id}", f"/models/{LONG}"),
    ("GET", "/models/{model_id}/reward.png", "/models/default/reward.png?level=true"),
    ("GET", "/ontology/objects/{object_type}", f"/ontology/objects/{LONG}"),
]


@pytest.mark.parametrize(
    ("method", "template", "url"),
    UNDOCUMENTED_422,
    ids=[f"{m} {t}" for m, t, _ in UNDOCUMENTED_422],
)
def test_parameter_validation_422_is_documented_as_problem_json(
    app, client: TestClient, method: str, template: str, url: str
) -> None:
    r = client.request(method, url)
    assert r.status_code == 422, r.text
    assert_matches_document(app, method, template, r)


def test_no_error_response_is_documented_as_plain_json(app) -> None:
    """Every error the service sends is problem+json: the document must not promise another
    shape for any 4xx/5xx (in particular FastAPI's default HTTPValidationError)."""
    wrong = []
    for path, operations in app.openapi()["paths"].items():
        for method, operation in operations.items():
            for status, response in operation["responses"].items():
                if status.startswith(("4", "5")) and set(response.get("content", {})) != {
                    PROBLEM_JSON
                }:
                    wrong.append(
                        f"{method.upper()} {path} {status}: {sorted(response.get('content', {}))}"
                    )
    assert not wrong, wrong
    assert "HTTPValidationError" not in app.openapi()["components"]["schemas"]


# Fault 2 (ST205 Allow header mismatch, found with FUZZ_CHECKS=all): a 405 named only the
# methods of the first route on the path (Starlette's router), e.g. "Allow: POST" for
# /models, which also answers GET.
ALLOW = [
    ("/models", "GET, POST"),
    ("/models/some-model", "DELETE, GET"),
    ("/advice/intent", "GET, POST"),
    ("/advice/state", "GET, POST"),
    ("/health", "GET"),
]


@pytest.mark.parametrize(("url", "allow"), ALLOW, ids=[u for u, _ in ALLOW])
def test_405_allow_lists_every_method_of_the_resource(
    client: TestClient, url: str, allow: str
) -> None:
    r = client.request("PATCH", url)
    assert r.status_code == 405, r.text
    assert r.headers["content-type"].startswith(PROBLEM_JSON)
    assert r.headers["allow"] == allow
    ProblemDetails.model_validate(r.json())


def test_the_access_log_writes_no_api_key() -> None:
    """A browser's WebSocket sends its key as ?key=, which uvicorn's access log would
    write in clear."""
    redact_access_log()
    redact_access_log()  # once is enough: a second call adds no second filter
    access = logging.getLogger("uvicorn.access")
    record = logging.LogRecord(
        "uvicorn.access", logging.INFO, __file__, 1, '%s - "%s %s HTTP/%s" %d', None, None
    )
    record.args = ("127.0.0.1:5000", "GET", "/streams/ab/ws?key=s3cret&x=1", "1.1", 101)
    assert all(f.filter(record) for f in access.filters)
    assert "s3cret" not in record.getMessage() and "key=***&x=1" in record.getMessage()
    assert len(access.filters) == 1

"""The API docs work on a network without internet access: every asset is the service's."""

import re
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.api.app import create_app
from service.api.settings import Settings


@pytest.fixture
def client(tmp_path: Path) -> TestClient:
    # no lifespan (no `with`): the pages need neither the Advisor nor the store
    return TestClient(create_app(Settings(models=tmp_path)))


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_the_docs_pages_reference_no_other_host(client: TestClient, page: str) -> None:
    r = client.get(page)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert not re.findall(r"https?://", r.text)  # no CDN, no fonts, no validator
    assets = re.findall(r'(?:src|href)="([^"]+)"', r.text)
    assert assets and all(a.startswith("/static/") for a in assets)
    for asset in assets:
        served = client.get(asset)
        assert served.status_code == 200 and served.content, asset
    assert "/openapi.json" in r.text
    assert client.get("/openapi.json").status_code == 200


def test_the_docs_are_not_operations_of_the_api(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    assert not any(p.startswith(("/docs", "/redoc", "/static")) for p in paths)


# The SVG namespace is a name the script gives createElementNS, never fetched.
_NOT_FETCHED = {"http://www.w3.org/2000/svg"}


def test_the_recognition_page_references_no_other_host(client: TestClient) -> None:
    r = client.get("/ui")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    # the browser itself refuses any other origin, whatever a dropped file contains
    policy = r.headers["content-security-policy"]
    assert "default-src 'none'" in policy and "connect-src 'self'" in policy
    links = re.findall(r'(?:src|href)="([^"]+)"', r.text)
    assets = [a for a in links if a.startswith("/static/")]
    assert {"/static/ui/app.js", "/static/ui/style.css"} <= set(assets)
    assert all(a.startswith("/") or a == "data:," for a in links), links
    texts = [r.text]
    for asset in assets:
        served = client.get(asset)
        assert served.status_code == 200 and served.content, asset
        texts.append(served.text)
    for text in texts:
        assert set(re.findall(r"https?://[^\s\"'`)]+", text)) <= _NOT_FETCHED
        assert "@import" not in text and "url(" not in text  # no stylesheet fetches either


def test_the_root_leads_to_the_page(client: TestClient) -> None:
    r = client.get("/", follow_redirects=False)
    assert r.status_code in (302, 307) and r.headers["location"] == "/ui"
    paths = client.get("/openapi.json").json()["paths"]
    assert not any(p in ("/", "/ui") or p.startswith("/static") for p in paths)


def _patterns_without_example(node: object, path: str, example: bool) -> list[str]:
    """Where a string pattern has no example of its own or on the property holding it (an
    ``anyOf`` of the pattern and null): those a documentation tool renders as the pattern."""
    if isinstance(node, list):
        return [
            found
            for i, item in enumerate(node)
            for found in _patterns_without_example(item, f"{path}/{i}", example)
        ]
    if not isinstance(node, dict):
        return []
    example = example or "examples" in node or "example" in node
    found = [path] if "pattern" in node and not example else []
    for key, value in node.items():
        if key == "propertyNames":  # a map's keys: shown as made-up names, not from the pattern
            continue
        # an example is of the schema it is on, so it covers only that schema's alternatives
        inherited = example and key in ("anyOf", "oneOf")
        found += _patterns_without_example(value, f"{path}/{key}", inherited)
    return found


def test_no_pattern_is_shown_as_an_example(client: TestClient) -> None:
    document = client.get("/openapi.json").json()
    assert _patterns_without_example(document, "", False) == []

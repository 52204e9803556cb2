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

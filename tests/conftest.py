"""Shared fixtures: the bundled CAD-120 sample and (slow to build) real engines and the app
over them, once."""

from __future__ import annotations

import json
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from service.data import SAMPLE_DEMOS
from service.demonstration import Demonstration
from service.runtime import single_threaded_blas
from service.worlds import load_world

single_threaded_blas()  # as every entry point of the product does


@pytest.fixture(scope="session")
def sample() -> list[Demonstration]:
    """The bundled CAD-120 sample, read in its world (aliases such as ``cleaning`` replaced)."""
    world = load_world("cad120")
    return [
        world.admit(Demonstration.model_validate(json.loads(p.read_text())))
        for p in sorted(SAMPLE_DEMOS.glob("*.json"))
    ]


@pytest.fixture(scope="session")
def ontology():
    from service.advisor.ontology import OntologyKB

    return OntologyKB.load()


@pytest.fixture(scope="session")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    """The app over the real backend (HermiT, pracmln) with a temporary model store and a
    symbolic-only default model (trained in about a second), ready, for every test file that
    asks for it (tests/api_support.py has its settings and helpers). Its store is shared: a
    test that trains a model gives it an id of its own."""
    # imported here: a run of tests that need no app does not load the API or the sample
    from api_support import settings, wait_ready

    from service.api.app import create_app

    app = create_app(settings(tmp_path_factory.mktemp("store")))
    with TestClient(app) as c:
        wait_ready(c)
        yield c


# The fast tier (`make test-fast`) leaves out what needs a Java runtime (HermiT reasoning, so
# the ontology, the Advisor, the service) or starts server processes: tests asking for these
# fixtures, the modules marked `java`, and everything under tests/integration.
_JAVA_FIXTURES = frozenset({"ontology", "advisor", "client", "backend"})


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if "integration" in item.path.parts:
            item.add_marker(pytest.mark.server)
            item.add_marker(pytest.mark.java)
        elif _JAVA_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.java)

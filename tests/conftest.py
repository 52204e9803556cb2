"""Shared fixtures: the bundled CAD-120 sample and (slow to build) real engines, once."""

from __future__ import annotations

import json

import pytest

from service.data import SAMPLE_DEMOS
from service.demonstration import Demonstration
from service.runtime import single_threaded_blas

single_threaded_blas()  # as every entry point of the product does


@pytest.fixture(scope="session")
def sample() -> list[Demonstration]:
    return [Demonstration.model_validate(json.loads(p.read_text()))
            for p in sorted(SAMPLE_DEMOS.glob("*.json"))]


@pytest.fixture(scope="session")
def ontology():
    from service.advisor.ontology import OntologyKB

    return OntologyKB.load()

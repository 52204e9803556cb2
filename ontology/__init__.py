"""The bundled O-PrO (Object Property Ontology) used by the Advisor.

Only the path is exposed here; loading and reasoning live in :mod:`service.advisor.ontology`,
the one module allowed to depend on owlready2 / rdflib.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["OPRO_IRI", "OPRO_NAMESPACE", "OPRO_PATH"]

#: The hand-authored RDF/XML ontology shipped as package data (see pyproject.toml).
OPRO_PATH: Path = Path(__file__).resolve().parent / "opro.owl"

#: Ontology IRI, and the namespace of its entities (``opro:`` in SPARQL).
OPRO_IRI: str = "http://affordance-irl.org/opro"
OPRO_NAMESPACE: str = OPRO_IRI + "#"

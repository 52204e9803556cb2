"""Tests of the bundled O-PrO ontology and its adapter, service.advisor.ontology."""

from __future__ import annotations

from pathlib import Path

import pytest
import rdflib
from rdflib.namespace import OWL, RDF

from ontology import OPRO_NAMESPACE, OPRO_PATH
from service.advisor.ontology import ObjectKnowledge, OntologyKB, UnknownObjectType
from service.worlds import bundled_worlds, load_world

pytestmark = pytest.mark.java  # HermiT reasons the ontology

OPRO = rdflib.Namespace(OPRO_NAMESPACE)

CAD120_TYPES = {
    "bowl": "Bowl",
    "box": "CerealBox",
    "book": "Book",
    "cloth": "HandTowel",
    "cup": "Cup",
    "medcinebox": "MedicineBox",
    "microwave": "MicrowaveOven",
    "milk": "FoodJar",
    "plate": "Plate",
    "remote": "RemoteControl",
}

CONTAINERS = {"bowl", "box", "cup", "medcinebox", "microwave", "milk"}

MUG_OWL = """<?xml version="1.0"?>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
         xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#"
         xmlns:owl="http://www.w3.org/2002/07/owl#"
         xmlns:opro="http://affordance-irl.org/opro#">
  <owl:Ontology rdf:about="http://example.org/mug">
    <owl:imports rdf:resource="http://affordance-irl.org/opro"/>
  </owl:Ontology>
  <owl:Class rdf:about="http://example.org/mug#Mug">
    <rdfs:subClassOf rdf:resource="http://affordance-irl.org/opro#Tableware"/>
  </owl:Class>
  <owl:NamedIndividual rdf:about="http://example.org/mug#mug_instance">
    <rdf:type rdf:resource="http://example.org/mug#Mug"/>
    <opro:objectType>mug</opro:objectType>
    <opro:hasVolume rdf:resource="http://affordance-irl.org/opro#volume_low"/>
    <opro:hasWeight rdf:resource="http://affordance-irl.org/opro#weight_light"/>
    <opro:hasShape rdf:resource="http://affordance-irl.org/opro#shape_cylinder"/>
    <opro:hasConcavity rdf:resource="http://affordance-irl.org/opro#concavity_high"/>
    <opro:hasBaseConcavity rdf:resource="http://affordance-irl.org/opro#concavity_none"/>
    <opro:hasImmovablePart rdf:resource="http://example.org/mug#mug_handle"/>
  </owl:NamedIndividual>
  <owl:NamedIndividual rdf:about="http://example.org/mug#mug_handle">
    <rdf:type rdf:resource="http://affordance-irl.org/opro#Handle"/>
  </owl:NamedIndividual>
</rdf:RDF>
"""


@pytest.fixture(scope="module")
def kb(ontology: OntologyKB) -> OntologyKB:
    return ontology  # the session's one reasoned load (conftest.py)


@pytest.fixture(scope="module")
def told_kb() -> OntologyKB:
    return OntologyKB.load(reason=False)


@pytest.fixture(scope="module")
def raw_graph() -> rdflib.Graph:
    graph = rdflib.Graph()
    graph.parse(OPRO_PATH, format="xml")
    return graph


def test_bundled_file_is_valid_rdfxml(raw_graph: rdflib.Graph) -> None:
    assert OPRO_PATH.is_file()
    assert (rdflib.URIRef(OPRO_NAMESPACE.rstrip("#")), RDF.type, OWL.Ontology) in raw_graph


def test_every_cad120_type_is_known(kb: OntologyKB) -> None:
    assert kb.known_types == sorted(CAD120_TYPES)
    # the world's object types (the OpenAPI document's enum, without reasoning) are HermiT's
    assert list(load_world().object_types) == kb.known_types
    for name, owl_class in CAD120_TYPES.items():
        knowledge = kb.object(name)
        assert isinstance(knowledge, ObjectKnowledge)
        assert knowledge.type == name
        assert knowledge.owl_class == owl_class
        assert owl_class in knowledge.asserted_classes
        assert "HouseholdObject" in knowledge.classes
        assert name in kb


def test_unknown_type_lists_known_types(kb: OntologyKB) -> None:
    with pytest.raises(UnknownObjectType) as info:
        kb.object("spoon")
    message = str(info.value)
    assert "spoon" in message
    assert ", ".join(sorted(CAD120_TYPES)) in message
    assert isinstance(info.value, KeyError)
    assert info.value.known == sorted(CAD120_TYPES)


def test_physical_properties_are_sensible(kb: OntologyKB) -> None:
    microwave = kb.object("microwave")
    assert (microwave.weight, microwave.volume, microwave.shape) == ("heavy", "high", "cuboid")
    assert microwave.parts == {"door": "non_detachable", "tray": "detachable"}
    assert kb.object("medcinebox").parts == {"lid": "detachable"}
    cup = kb.object("cup")
    assert cup.parts == {"handle": "immovable"}
    assert cup.concavity == "high"
    plate = kb.object("plate")
    assert plate.concavity == "low"
    assert "FlatThing" in plate.classes
    cloth = kb.object("cloth")
    assert (cloth.weight, cloth.shape) == ("light", "flat")


def test_reasoner_infers_unasserted_membership(kb: OntologyKB, raw_graph: rdflib.Graph) -> None:
    assert kb.reasoned
    assert kb.reasoning_seconds > 0.0
    assert (OPRO.bowl_instance, RDF.type, OPRO.Container) not in raw_graph
    bowl = kb.object("bowl")
    assert "Container" in bowl.inferred_classes
    assert "Container" not in bowl.asserted_classes
    assert "Container" in bowl.classes
    assert bowl.classes == bowl.asserted_classes | bowl.inferred_classes


def test_defined_classes_are_never_asserted(raw_graph: rdflib.Graph) -> None:
    defined = {
        cls
        for cls in raw_graph.subjects(OWL.equivalentClass, None)
        if isinstance(cls, rdflib.URIRef)
    }
    assert OPRO.Container in defined and OPRO.OpenableThing in defined
    value_classes = {OPRO.VolumeLevel, OPRO.WeightLevel, OPRO.GeometricShape, OPRO.ConcavityLevel}
    for cls in defined - value_classes:
        assert list(raw_graph.subjects(RDF.type, cls)) == [], cls


@pytest.mark.parametrize(
    ("object_type", "expected"),
    [
        ("bowl", {"Container", "PourToThing", "PourableFromThing", "StackableThing"}),
        ("box", {"OpenableThing", "ClosableThing", "HingedThing", "ClosableContainer"}),
        ("cloth", {"Scrubber", "FlatThing", "GraspableThing"}),
        ("cup", {"Drinkware", "HandledThing", "PourableFromThing"}),
        ("medcinebox", {"OpenableThing", "ClosableContainer", "GraspableThing"}),
        ("microwave", {"OpenableThing", "HingedThing", "StationaryThing", "ScrubbableSurface"}),
        ("milk", {"OpenableThing", "PourableFromThing", "LiftableThing"}),
        ("plate", {"SupportSurface", "StackableThing", "PlaceableThing"}),
        ("book", {"GraspableThing", "StackableThing"}),
        ("remote", {"GraspableThing", "PlaceableThing"}),
    ],
)
def test_inferred_affordance_classes(kb: OntologyKB, object_type: str, expected: set) -> None:
    assert expected <= kb.object(object_type).inferred_classes


def test_exclusive_classes(kb: OntologyKB) -> None:
    def members(cls: str) -> set[str]:
        return {t for t in kb.known_types if cls in kb.object(t).classes}

    assert members("Container") == CONTAINERS
    assert members("Scrubber") == {"cloth"}
    assert members("SupportSurface") == {"plate"}
    assert members("Drinkware") == {"cup"}
    assert members("StationaryThing") == {"microwave"}
    assert members("OpenableThing") == {"box", "medcinebox", "microwave", "milk"}
    assert "microwave" not in members("GraspableThing")


def test_without_reasoning_only_told_classes(told_kb: OntologyKB, kb: OntologyKB) -> None:
    assert not told_kb.reasoned
    assert told_kb.reasoning_seconds == 0.0
    bowl = told_kb.object("bowl")
    assert "Container" not in bowl.classes
    assert bowl.inferred_classes == frozenset()
    assert bowl.classes == kb.object("bowl").asserted_classes
    assert (bowl.volume, bowl.concavity) == ("medium", "high")
    assert told_kb.sparql("SELECT ?x WHERE { ?x rdf:type opro:Container }") == []


def test_affordances_follow_the_inferred_classes(kb: OntologyKB, told_kb: OntologyKB) -> None:
    cloth, microwave = kb.object("cloth"), kb.object("microwave")
    assert "scrubber" in cloth.affordances
    assert {"openable", "closeable"}.isdisjoint(cloth.affordances)
    assert {"openable", "containable", "scrubbable"} <= microwave.affordances
    assert "movable" not in microwave.affordances
    assert "drinkable" in kb.object("cup").affordances
    # Every household object can be reached or left alone; the rest needs reasoning.
    assert told_kb.object("cup").affordances == {"reachable", "stationary"}


def test_unknown_affordance_in_an_extra_file_is_refused(tmp_path: Path) -> None:
    extra = tmp_path / "spoon.owl"
    extra.write_text(
        MUG_OWL.replace(
            '<rdfs:subClassOf rdf:resource="http://affordance-irl.org/opro#Tableware"/>',
            '<rdfs:subClassOf rdf:resource="http://affordance-irl.org/opro#Tableware"/>'
            "<opro:affords>stirrable</opro:affords>",
        ),
        encoding="utf-8",
    )
    with pytest.raises(
        ValueError,
        match=r"Mug> has opro:affords: unknown affordance 'stirrable' in world 'cad120'.*known: "
        r"reachable",
    ):
        OntologyKB.load([extra], reason=False)


def test_extra_owl_file_is_merged(tmp_path: Path, kb: OntologyKB) -> None:
    extra = tmp_path / "mug.owl"
    extra.write_text(MUG_OWL, encoding="utf-8")
    merged = OntologyKB.load([extra])
    assert merged.known_types == sorted([*CAD120_TYPES, "mug"])
    mug = merged.object("mug")
    assert mug.owl_class == "Mug"
    assert {"Mug", "Tableware", "HouseholdObject"} <= mug.asserted_classes
    assert {"Container", "Drinkware", "HandledThing"} <= mug.inferred_classes
    assert {"drinkable", "containable", "movable"} <= mug.affordances
    assert mug.parts == {"handle": "immovable"}
    rows = merged.sparql("SELECT ?x WHERE { ?x rdf:type opro:Drinkware }")
    assert {r["x"] for r in rows} == {"http://example.org/mug#mug_instance", str(OPRO.cup_instance)}
    # Each load has its own World: the earlier knowledge base does not see the mug.
    assert "mug" not in kb.known_types
    assert "mug" not in OntologyKB.load(reason=False).known_types


def test_invalid_extra_file_raises_value_error(tmp_path: Path) -> None:
    bad = tmp_path / "broken.owl"
    bad.write_text("this is <not an ontology", encoding="utf-8")
    with pytest.raises(ValueError, match="broken.owl"):
        OntologyKB.load([bad], reason=False)
    with pytest.raises(ValueError, match="missing.owl.*no such file"):
        OntologyKB.load([tmp_path / "missing.owl"], reason=False)


def test_duplicate_type_raises_value_error(tmp_path: Path) -> None:
    dup = tmp_path / "dup.ttl"
    dup.write_text(
        "@prefix opro: <http://affordance-irl.org/opro#> .\n"
        '<http://example.org/x> a opro:Bowl ; opro:objectType "bowl" .\n',
        encoding="utf-8",
    )
    with pytest.raises(ValueError, match="'bowl' is described twice"):
        OntologyKB.load([dup], reason=False)


def test_missing_java_is_explained(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("service.advisor.ontology.shutil.which", lambda *_args: None)
    with pytest.raises(RuntimeError, match="apt-get install default-jre-headless"):
        OntologyKB.load()
    assert OntologyKB.load(reason=False).known_types == sorted(CAD120_TYPES)


def test_sparql_returns_inferred_containers(kb: OntologyKB) -> None:
    rows = kb.sparql(
        "SELECT ?x ?t WHERE { ?x rdf:type opro:Container ; opro:objectType ?t } ORDER BY ?t"
    )
    assert [r["t"] for r in rows] == sorted(CONTAINERS)
    assert all(r["x"].startswith(OPRO_NAMESPACE) for r in rows)
    assert kb.sparql("ASK { opro:cup_instance rdf:type opro:Drinkware }") == [{"ask": "true"}]
    with pytest.raises(ValueError, match="invalid SPARQL"):
        kb.sparql("SELEKT ?x")


def test_facts_are_deterministic(kb: OntologyKB) -> None:
    cup = kb.object("cup")
    facts = cup.facts()
    assert facts == cup.facts()
    assert facts == OntologyKB.load().object("cup").facts()
    assert facts[:5] == [
        ("volume", "low"),
        ("weight", "light"),
        ("shape", "cylinder"),
        ("concavity", "high"),
        ("base_concavity", "low"),
    ]
    assert ("part", "handle:immovable") in facts
    classes = [value for name, value in facts if name == "class"]
    assert classes == sorted(cup.classes)
    assert "Drinkware" in classes
    assert [name for name, _ in facts] == sorted(
        (name for name, _ in facts),
        key=["volume", "weight", "shape", "concavity", "base_concavity", "part", "class"].index,
    )
    hash(cup)  # frozen and hashable despite the parts dict


@pytest.mark.parametrize("name", bundled_worlds())
def test_every_bundled_world_lists_the_types_its_ontology_describes(name: str) -> None:
    """A world's object_types (stated without reasoning) are those HermiT's reasoned
    ontology of the world knows, and every affordance its classes afford is the world's."""
    world = load_world(name)
    kb = OntologyKB.load(world=world)
    assert list(world.object_types) == kb.known_types
    for object_type in kb.known_types:
        assert kb.object(object_type).affordances <= set(world.affordances)

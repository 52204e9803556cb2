"""O-PrO adapter: object properties and reasoned object categories for the Advisor.

The paper's SCAE asks the Object Property Ontology (O-PrO, Bhattacharyya et al. 2017), reasoned
by HermiT, for the properties of every object in a scene. This module does the same with the
core :data:`ontology.OPRO_PATH`, a world's O-PrO modules (its object types, see
:mod:`service.worlds`) and optional extra OWL files that add object types:

* :meth:`OntologyKB.load` loads the files into a private owlready2 ``World``, runs HermiT once,
  and copies everything needed into plain Python values, so that later look-ups never start
  Java or touch the owlready2 quadstore;
* :meth:`OntologyKB.object` gives an :class:`ObjectKnowledge` per object type, whose
  :meth:`~ObjectKnowledge.facts` are the symbolic evidence handed to the MLN;
* :meth:`OntologyKB.sparql` queries the inferred graph with rdflib.

This is the only module of the project that imports owlready2 or rdflib for the ontology.

Ontology conventions relied on (documented in ``opro.owl`` itself): a representative object
individual carries ``opro:objectType "<name>"``; value individuals are named
``<dimension>_<value>`` (``volume_low``); a part is typed with a subclass of ``opro:ObjectPart``
and linked by ``hasDetachablePart``, ``hasNonDetachablePart`` or ``hasImmovablePart``.
"""

from __future__ import annotations

import io
import re
import shutil
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import owlready2
import rdflib
from rdflib.namespace import OWL, RDF, RDFS, XSD

from ontology import OPRO_NAMESPACE, OPRO_PATH
from service.errors import UnknownObjectType
from service.worlds import World, load_world

__all__ = ["ObjectKnowledge", "OntologyKB", "UnknownObjectType", "PART_ATTACHMENTS"]

#: Part properties of O-PrO and the attachment kind each one stands for.
PART_ATTACHMENTS: dict[str, str] = {
    "hasDetachablePart": "detachable",
    "hasNonDetachablePart": "non_detachable",
    "hasImmovablePart": "immovable",
}

# (fact name, O-PrO functional property) in the order facts() reports them.
_VALUE_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("volume", "hasVolume"),
    ("weight", "hasWeight"),
    ("shape", "hasShape"),
    ("concavity", "hasConcavity"),
    ("base_concavity", "hasBaseConcavity"),
)

_PREFIXES: dict[str, rdflib.Namespace] = {
    "opro": rdflib.Namespace(OPRO_NAMESPACE),
    "rdf": rdflib.Namespace(str(RDF)),
    "rdfs": rdflib.Namespace(str(RDFS)),
    "owl": rdflib.Namespace(str(OWL)),
    "xsd": rdflib.Namespace(str(XSD)),
}

# Non-XML files are parsed by rdflib, which is strict (owlready2's own N-Triples reader accepts
# almost any text) and also reads Turtle, N3 and JSON-LD, which owlready2 cannot.
_RDFLIB_FORMATS: dict[str, str] = {".n3": "n3", ".jsonld": "json-ld", ".json": "json-ld"}

# An XML declaration, doctype/comment, or an element tag such as <rdf:RDF or <Ontology; an
# N-Triples/Turtle IRI like <http://...> does not match (":" is followed by "/").
_XML_START = re.compile(rb"<(\?xml|!|[A-Za-z_][\w.-]*(:[A-Za-z_][\w.-]*)?[\s/>])")

# owlready2 keeps process-wide state (namespace context, entity caches) even across separate
# Worlds, so concurrent loads from several threads are serialised.
_OWLREADY_LOCK = threading.Lock()


@dataclass(frozen=True)
class ObjectKnowledge:
    """What O-PrO says about one object type, after reasoning.

    Attributes:
        type: the object type's name (``"bowl"``, ``"medcinebox"`` ...).
        owl_class: local name of the most specific asserted class (``"Bowl"``).
        volume, weight, shape, concavity, base_concavity: symbolic values, lowercase
            (``"low"``, ``"light"``, ``"cylinder"``, ``"high"``, ``"none"``).
        parts: part name -> ``"detachable"`` | ``"non_detachable"`` | ``"immovable"``.
        asserted_classes: named classes told by the ontology files (asserted types and their
            told ancestors), without ``owl:Thing``.
        inferred_classes: named classes entailed by the reasoner that were not asserted; empty
            when the knowledge base was loaded with ``reason=False``.
        classes: ``asserted_classes | inferred_classes``.
        affordances: what the type offers: the ``opro:affords`` values of all its
            :attr:`classes` (so a reasoned type offers more than its told classes say).
    """

    type: str
    owl_class: str
    volume: str
    weight: str
    shape: str
    concavity: str
    base_concavity: str
    # A dict is not hashable: keep it out of the generated __hash__.
    parts: dict[str, str] = field(hash=False)
    asserted_classes: frozenset[str]
    inferred_classes: frozenset[str]
    classes: frozenset[str]
    affordances: frozenset[str]

    def facts(self) -> list[tuple[str, str]]:
        """The knowledge as ``(property, value)`` pairs, in a fixed order.

        Values are lowercase except class names. Order: volume, weight, shape, concavity,
        base_concavity, then ``("part", "<name>:<attachment>")`` sorted by part name, then
        ``("class", "<ClassName>")`` for every class in :attr:`classes`, sorted.
        """
        out = [
            ("volume", self.volume),
            ("weight", self.weight),
            ("shape", self.shape),
            ("concavity", self.concavity),
            ("base_concavity", self.base_concavity),
        ]
        out.extend(("part", f"{name}:{kind}") for name, kind in sorted(self.parts.items()))
        out.extend(("class", name) for name in sorted(self.classes))
        return out


class OntologyKB:
    """O-PrO, reasoned once and held as plain Python data.

    Build it with :meth:`load`; instances are read-only and safe to share between threads.
    """

    def __init__(
        self,
        objects: dict[str, ObjectKnowledge],
        graph: rdflib.Graph,
        *,
        reasoned: bool,
        reasoning_seconds: float,
        sources: Sequence[Path],
        world: World,
    ) -> None:
        """Wrap already extracted knowledge; use :meth:`load` rather than calling this."""
        self.world = world
        self._objects = dict(objects)
        self._graph = graph
        self._reasoned = reasoned
        self._reasoning_seconds = reasoning_seconds
        self._sources = tuple(sources)

    @classmethod
    def load(
        cls,
        extra_owl: Sequence[str | Path] = (),
        *,
        world: World | str | Path | None = None,
        reason: bool = True,
    ) -> OntologyKB:
        """Load the core O-PrO, the ``world``'s modules (default: CAD-120's) and ``extra_owl``
        files, run HermiT once and extract the knowledge.

        Args:
            extra_owl: further ontology files that add object types with
                ``opro:objectType``: RDF/XML or OWL/XML (recognised by their XML content),
                Turtle or N-Triples, and N3 / JSON-LD by the ``.n3`` / ``.jsonld`` extension.
                They may ``owl:imports`` ``http://affordance-irl.org/opro``, which resolves to
                the bundled file.
            reason: run HermiT. With ``False`` only asserted (told) knowledge is available,
                which is fast and needs no Java.

        Raises:
            ValueError: an extra file is missing, unreadable or not a valid ontology; the
                ontologies together are inconsistent; an object type is described twice or
                lacks one of the value properties.
            RuntimeError: ``reason=True`` and no Java runtime is on PATH, or HermiT failed.
        """
        of = load_world(world) if world is not None else load_world()
        extra = [Path(p) for p in extra_owl]
        for path in extra:
            if not path.is_file():
                raise ValueError(f"cannot load extra OWL file {path}: no such file")
        if reason:
            _require_java()

        with _OWLREADY_LOCK:
            # A fresh World per load: the default world would accumulate every load's axioms.
            quads = owlready2.World()
            try:
                _load_file(quads, OPRO_PATH, bundled=True)
                for path in of.ontology:
                    _load_file(quads, path, bundled=True)
                for path in extra:
                    _load_file(quads, path, bundled=False)

                typed = _typed_individuals(quads)
                # Captured before reasoning, because HermiT's results are merged into the
                # same World and would be indistinguishable from told axioms afterwards.
                told = {ind.iri: _named_classes(ind) for _, ind in typed}
                direct = {ind.iri: _direct_named_types(ind) for _, ind in typed}

                seconds = 0.0
                if reason:
                    seconds = _run_hermit(quads, extra)

                objects = _extract_objects(quads, of, typed, told, direct, reasoned=reason)
                try:
                    graph = _to_rdflib(quads, [ind for _, ind in typed])
                except Exception as exc:  # e.g. an IRI that rdflib rejects
                    files = ", ".join(str(p) for p in extra) or "none"
                    raise ValueError(
                        f"cannot build the SPARQL graph (extra files: {files}): {exc}"
                    ) from exc
            finally:
                quads.close()

        return cls(
            objects,
            graph,
            reasoned=reason,
            reasoning_seconds=seconds,
            sources=[OPRO_PATH, *of.ontology, *extra],
            world=of,
        )

    @property
    def known_types(self) -> list[str]:
        """The object types described by the loaded files, sorted."""
        return sorted(self._objects)

    @property
    def reasoned(self) -> bool:
        """Whether HermiT was run (``load(reason=True)``)."""
        return self._reasoned

    @property
    def reasoning_seconds(self) -> float:
        """Wall-clock time of the HermiT run, ``0.0`` when not reasoned."""
        return self._reasoning_seconds

    @property
    def sources(self) -> tuple[Path, ...]:
        """The ontology files loaded: the core O-PrO, the world's modules, the extra files."""
        return self._sources

    def object(self, object_type: str) -> ObjectKnowledge:
        """Knowledge about one object type (e.g. ``"bowl"``).

        Raises:
            UnknownObjectType: no loaded file describes ``object_type``.
        """
        try:
            return self._objects[object_type]
        except KeyError:
            raise UnknownObjectType(object_type, self._objects) from None

    def __contains__(self, object_type: Any) -> bool:
        return object_type in self._objects

    def sparql(self, query: str) -> list[dict[str, str]]:
        """Run a SPARQL query over the inferred graph.

        The graph holds every asserted triple, HermiT's conclusions, and the materialised
        ``rdf:type`` closure (all named classes of every individual) and super-property values,
        so ``?x rdf:type opro:Container`` finds every inferred container. Prefixes ``opro:``,
        ``rdf:``, ``rdfs:``, ``owl:`` and ``xsd:`` are predeclared.

        Returns:
            For SELECT, one dict per solution mapping variable name to the value (an IRI, a
            literal's lexical form or a blank node id), unbound variables left out. For ASK,
            ``[{"ask": "true"}]`` or ``[{"ask": "false"}]``.

        Raises:
            ValueError: the query does not parse, fails, or is not a SELECT or ASK query.
        """
        try:
            result = self._graph.query(query, initNs=_PREFIXES)
            if result.type == "ASK":
                return [{"ask": "true" if result.askAnswer else "false"}]
            if result.type != "SELECT":
                raise ValueError(f"only SELECT and ASK queries are supported, got {result.type}")
            names = [str(var) for var in result.vars or ()]
            return [
                # a SELECT result's rows are ResultRows (rdflib's type covers ASK, CONSTRUCT too)
                {
                    name: str(value)
                    for name, value in zip(names, cast(Iterable[Any], row), strict=True)
                    if value is not None
                }
                for row in result
            ]
        except ValueError:
            raise
        except Exception as exc:  # rdflib raises pyparsing and assorted evaluation errors
            raise ValueError(f"invalid SPARQL query: {exc}") from exc

    def __repr__(self) -> str:
        return (
            f"OntologyKB(types={self.known_types}, reasoned={self._reasoned}, "
            f"reasoning_seconds={self._reasoning_seconds:.2f})"
        )


# --------------------------------------------------------------------------------------------
# loading and reasoning


def _require_java() -> None:
    if shutil.which(owlready2.JAVA_EXE) is None:
        raise RuntimeError(
            "HermiT (the OWL reasoner) needs a Java runtime, but "
            f"{owlready2.JAVA_EXE!r} is not on PATH. Install one with "
            "`sudo apt-get install default-jre-headless`, or load with reason=False."
        )


def _load_file(world: owlready2.World, path: Path, *, bundled: bool) -> None:
    try:
        with path.open("rb") as handle:
            head = handle.read(512).lstrip(b"\xef\xbb\xbf \t\r\n")
        fmt = _RDFLIB_FORMATS.get(path.suffix.lower())
        if fmt is None and _XML_START.match(head):
            # RDF/XML or OWL/XML: owlready2's expat-based parsers handle both, strictly.
            world.get_ontology(path.resolve().as_uri()).load()
        else:
            graph = rdflib.Graph()
            graph.parse(path, format=fmt or "turtle")  # Turtle also covers N-Triples
            data = graph.serialize(format="nt", encoding="utf-8")
            world.get_ontology(path.resolve().as_uri()).load(
                fileobj=io.BytesIO(data), format="ntriples"
            )
    except Exception as exc:  # owlready2/rdflib parse errors have no common base class
        what = "bundled O-PrO file" if bundled else "extra OWL file"
        raise ValueError(f"cannot load {what} {path}: {exc}") from exc


def _run_hermit(world: owlready2.World, extra: Sequence[Path]) -> float:
    start = time.perf_counter()
    try:
        owlready2.sync_reasoner_hermit(world, infer_property_values=True, debug=0)
    except owlready2.OwlReadyInconsistentOntologyError as exc:
        files = ", ".join(str(p) for p in extra) or "none"
        raise ValueError(
            f"the ontology is inconsistent according to HermiT (extra files: {files})"
        ) from exc
    except owlready2.OwlReadyJavaError as exc:
        raise RuntimeError(f"HermiT failed: {exc}") from exc
    return time.perf_counter() - start


# --------------------------------------------------------------------------------------------
# extraction into plain Python data


def _named_classes(entity: owlready2.Thing) -> frozenset[str]:
    """Local names of all named classes of an individual, ancestors included, minus Thing."""
    return frozenset(
        c.name
        for c in entity.INDIRECT_is_a
        if isinstance(c, owlready2.ThingClass) and c is not owlready2.Thing
    )


def _direct_named_types(entity: owlready2.Thing) -> list[owlready2.ThingClass]:
    return [
        c for c in entity.is_a if isinstance(c, owlready2.ThingClass) and c is not owlready2.Thing
    ]


def _most_specific(classes: Sequence[owlready2.ThingClass]) -> str:
    # Drop every class that is an ancestor of another one; ties are broken by name.
    leaves = [c for c in classes if not any(o is not c and c in o.ancestors() for o in classes)]
    return sorted(c.name for c in (leaves or classes))[0]


def _symbol(value: owlready2.Thing) -> str:
    """``volume_low`` -> ``low``, ``concavity_none`` -> ``none`` (see module docstring)."""
    name = value.name
    return (name.split("_", 1)[1] if "_" in name else name).lower()


def _part_name(part: owlready2.Thing, object_part: owlready2.ThingClass | None) -> str:
    kinds = [
        c
        for c in part.INDIRECT_is_a
        if isinstance(c, owlready2.ThingClass)
        and object_part is not None
        and c is not object_part
        and object_part in c.ancestors()
    ]
    return (_most_specific(kinds) if kinds else part.name).lower()


def _typed_individuals(world: owlready2.World) -> list[tuple[str, owlready2.Thing]]:
    """(object type, individual) for every ``opro:objectType`` annotation, duplicates refused.

    Read from the annotation's triples rather than ``world.individuals()``, which leaves out
    individuals that are typed but not declared ``owl:NamedIndividual``.
    """
    annotation = world[OPRO_NAMESPACE + "objectType"]
    typed: list[tuple[str, owlready2.Thing]] = []
    owners: dict[str, str] = {}
    for subject, value in sorted(annotation.get_relations(), key=lambda r: (str(r[1]), str(r[0]))):
        object_type = str(value)
        if not isinstance(subject, owlready2.Thing):
            raise ValueError(
                f"opro:objectType {object_type!r} annotates {subject!r}, which is not an "
                "individual; annotate the type's representative individual instead"
            )
        if object_type in owners:
            raise ValueError(
                f"object type {object_type!r} is described twice: by <{owners[object_type]}> "
                f"and by <{subject.iri}>"
            )
        owners[object_type] = subject.iri
        typed.append((object_type, subject))
    return typed


def _extract_objects(
    world: owlready2.World,
    of: World,
    typed: Sequence[tuple[str, owlready2.Thing]],
    told: dict[str, frozenset[str]],
    direct: dict[str, list[owlready2.ThingClass]],
    *,
    reasoned: bool,
) -> dict[str, ObjectKnowledge]:
    object_part = world[OPRO_NAMESPACE + "ObjectPart"]
    value_props = [(fact, world[OPRO_NAMESPACE + prop]) for fact, prop in _VALUE_PROPERTIES]
    affords = world[OPRO_NAMESPACE + "affords"]
    part_props = [(world[OPRO_NAMESPACE + p], kind) for p, kind in PART_ATTACHMENTS.items()]

    objects: dict[str, ObjectKnowledge] = {}
    for object_type, ind in typed:
        values: dict[str, str] = {}
        for fact, prop in value_props:
            found = prop[ind]
            if len(found) != 1:
                problem = "no value" if not found else f"{len(found)} values"
                raise ValueError(
                    f"object type {object_type!r} (<{ind.iri}>) has {problem} for "
                    f"opro:{prop.name}; exactly one is required"
                )
            values[fact] = _symbol(found[0])

        parts: dict[str, str] = {}
        for prop, kind in part_props:
            for part in prop[ind]:
                # Order of PART_ATTACHMENTS decides if one part name is attached two ways.
                parts.setdefault(_part_name(part, object_part), kind)

        asserted = told.get(ind.iri, frozenset())
        everything = _named_classes(ind) if reasoned else asserted
        owl_types = direct.get(ind.iri) or _direct_named_types(ind)
        objects[object_type] = ObjectKnowledge(
            type=object_type,
            owl_class=_most_specific(owl_types) if owl_types else "Thing",
            parts=dict(sorted(parts.items())),
            asserted_classes=asserted,
            inferred_classes=everything - asserted,
            classes=everything | asserted,
            affordances=_affordances(ind, affords, of),
            **values,
        )
    return objects


def _affordances(
    ind: owlready2.Thing, affords: owlready2.AnnotationPropertyClass | None, of: World
) -> frozenset[str]:
    """The ``opro:affords`` values of every class of ``ind``, checked against the world's
    affordances."""
    if affords is None:
        return frozenset()
    found: set[str] = set()
    for cls in ind.INDIRECT_is_a:
        if not isinstance(cls, owlready2.ThingClass):
            continue
        for value in affords[cls]:
            name = of.normalise_affordance(str(value))
            if fault := of.affordance_fault(name):
                raise ValueError(f"class <{cls.iri}> has opro:affords: {fault}")
            found.add(name)
    return frozenset(found)


def _to_rdflib(world: owlready2.World, also: Sequence[owlready2.Thing] = ()) -> rdflib.Graph:
    """Copy the (reasoned) World into an rdflib Graph, with type and super-property closure.

    ``also`` adds individuals that ``world.individuals()`` misses (typed but undeclared).
    """
    buffer = io.BytesIO()
    world.save(buffer, format="ntriples")
    graph = rdflib.Graph()
    graph.parse(data=buffer.getvalue().decode("utf-8"), format="nt")

    # owlready2 stores only the direct types HermiT reports; materialising the closure lets
    # plain SPARQL (no entailment regime in rdflib) find members of super-classes.
    properties = list(world.object_properties())
    individuals = {ind.iri: ind for ind in [*world.individuals(), *also]}
    for ind in individuals.values():
        subject = rdflib.URIRef(ind.iri)
        for c in ind.INDIRECT_is_a:
            if isinstance(c, owlready2.ThingClass) and c is not owlready2.Thing:
                graph.add((subject, RDF.type, rdflib.URIRef(c.iri)))
        for prop in properties:
            found = getattr(ind, "INDIRECT_" + prop.python_name, None)
            if found is None:
                continue
            for value in found if isinstance(found, list) else [found]:
                if isinstance(value, owlready2.Thing):
                    graph.add((subject, rdflib.URIRef(prop.iri), rdflib.URIRef(value.iri)))

    for prefix, namespace in _PREFIXES.items():
        graph.bind(prefix, namespace, override=True)
    return graph

"""Ground MLN evidence from SCAE summaries and O-PrO facts (the vocabulary of ``mln_rules/``).

pracmln constants start with a capital letter and identifiers are bare words, so every
symbol is mapped to a CamelCase constant here: objects by position (``Obj1``...), QDC labels
(``Touch``), actions (``Reaching``), affordances (``Movable``), inferred O-PrO classes
(``ClassContainer``). Two networks share the evidence
predicates: ``action.mln`` relates all objects of a segment to its base action;
``affordance.mln`` relates one object (always the constant ``Obj``) and the segment's action
to that object's affordance.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence

from service.advisor.ontology import OntologyKB
from service.domain import ObjectSummary
from service.vocabulary import QDC
from service.worlds import World

START = "Start"  # the "previous action" of a trajectory's first segment
FOCUS_OBJECT = "Obj"


def constant(name: str) -> str:
    """``right_hand`` -> ``RightHand``, ``lid:detachable`` -> ``LidDetachable``."""
    words = [w for w in re.split(r"[^A-Za-z0-9]+", name) if w]
    text = "".join(w[:1].upper() + w[1:] for w in words)
    if not text or not text[0].isalpha():
        text = "C" + text
    return text


def property_constants(inferred_classes: Iterable[str]) -> list[str]:
    """O-PrO classes HermiT inferred for a type, as constants: Container -> ClassContainer.

    Only inferred (defined) classes are evidence: they are what the ontology concludes from
    an object's volume, weight, shape, concavity and parts, so the rules learned over them
    carry over to object types never seen in training, unlike the asserted type itself.
    """
    return sorted({"Class" + constant(c) for c in inferred_classes})


def object_properties(ontology: OntologyKB, object_type: str) -> list[str]:
    """The property constants of an object type (see :func:`property_constants`)."""
    return property_constants(ontology.object(object_type).inferred_classes)


def object_literals(obj: str, summary: ObjectSummary, properties: Sequence[str]) -> list[str]:
    """Evidence literals describing one object's relations in a segment and its properties."""
    literals = [
        f"handNearest({obj},{constant(summary.hand_nearest)})",
        f"handEnd({obj},{constant(summary.hand_end)})",
        f"headNearest({obj},{constant(summary.head_nearest)})",
    ]
    flags = {
        "contactMade": summary.hand_contact_made,
        "contactBroken": summary.hand_contact_broken,
        "approached": summary.approached,
        "retreated": summary.retreated,
        "touchesObject": summary.touches_object,
        "objContactMade": summary.object_contact_made,
        "objContactBroken": summary.object_contact_broken,
    }
    literals += [f"{pred}({obj})" if value else f"!{pred}({obj})" for pred, value in flags.items()]
    literals += [f"prop({obj},{p})" for p in properties]
    return literals


def base_domains(network: str, world: World) -> dict[str, list[str]]:
    """The fixed domains of the ``action`` or the ``affordance`` network in ``world``."""
    actions = [constant(a) for a in world.actions]
    domains = {"qdc": [constant(q) for q in QDC], "act": actions}
    if network == "action":
        domains["pact"] = [START, *actions]
    else:
        domains["aff"] = [constant(f) for f in world.affordances]
    return domains


def action_evidence(
    objects: Mapping[str, ObjectSummary],
    properties: Mapping[str, Sequence[str]],
    previous_action: str | None,
    world: World,
) -> tuple[list[str], dict[str, list[str]]]:
    """Evidence and domains of the segment-level action query (all objects at once)."""
    names = {obj: f"Obj{i + 1}" for i, obj in enumerate(objects)}
    literals = [f"previous({constant(previous_action) if previous_action else START})"]
    for obj, summary in objects.items():
        literals += object_literals(names[obj], summary, properties[obj])
    domains = base_domains("action", world)
    domains["obj"] = list(names.values())
    domains["property"] = sorted({p for props in properties.values() for p in props})
    return literals, domains


def affordance_evidence(
    summary: ObjectSummary, properties: Sequence[str], action: str, world: World
) -> tuple[list[str], dict[str, list[str]]]:
    """Evidence and domains of one object's affordance query, given the segment's action."""
    literals = object_literals(FOCUS_OBJECT, summary, properties)
    literals.append(f"action({constant(action)})")
    domains = base_domains("affordance", world)
    domains["obj"] = [FOCUS_OBJECT]
    domains["property"] = sorted(properties)
    return literals, domains


def action_marginals(marginals: Mapping[str, float], world: World) -> dict[str, float]:
    """``{"action(Reaching)": p}`` -> ``{"reaching": p}`` over all the world's base actions."""
    names = {constant(a): a for a in world.actions}
    out = dict.fromkeys(world.actions, 0.0)
    for atom, p in marginals.items():
        match = re.fullmatch(r"action\((\w+)\)", atom.replace(" ", ""))
        if match and match.group(1) in names:
            out[names[match.group(1)]] = float(p)
    return out


def affordance_marginals(marginals: Mapping[str, float], world: World) -> dict[str, float]:
    """``{"affordance(Obj,Movable)": p}`` -> ``{"movable": p}`` over the world's affordances."""
    names = {constant(f): f for f in world.affordances}
    out = dict.fromkeys(world.affordances, 0.0)
    for atom, p in marginals.items():
        match = re.fullmatch(r"affordance\(\w+,(\w+)\)", atom.replace(" ", ""))
        if match and match.group(1) in names:
            out[names[match.group(1)]] = float(p)
    return out

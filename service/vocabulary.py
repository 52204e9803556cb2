"""The closed vocabularies of the system: joints, QDC relations, base actions, affordances, intents.

They come from CAD-120 (Koppula et al. 2013) and the paper's section 6.1. Annotations in the wild
use a few aliases (``cleaning`` for ``scrubbing``, ``cleanable`` for ``scrubbable``); they are
normalised on input so the rest of the system sees one name per concept.
"""

from __future__ import annotations

from collections.abc import Iterable

JOINTS: tuple[str, ...] = (
    "head",
    "neck",
    "torso",
    "left_shoulder",
    "left_elbow",
    "right_shoulder",
    "right_elbow",
    "left_hip",
    "left_knee",
    "right_hip",
    "right_knee",
    "left_hand",
    "right_hand",
    "left_foot",
    "right_foot",
)
HANDS: tuple[str, ...] = ("left_hand", "right_hand")

# Qualitative Distance Calculus relations, nearest first (Clementini et al. 1997).
QDC: tuple[str, ...] = ("touch", "near", "medium", "far")

ACTIONS: tuple[str, ...] = (
    "reaching",
    "moving",
    "pouring",
    "eating",
    "drinking",
    "opening",
    "placing",
    "closing",
    "scrubbing",
    "null",
)
ACTION_ALIASES: dict[str, str] = {"cleaning": "scrubbing"}
# every name read as an action: the vocabulary and its aliases (the OpenAPI document's enum)
ACTION_NAMES: tuple[str, ...] = (*ACTIONS, *ACTION_ALIASES)

AFFORDANCES: tuple[str, ...] = (
    "reachable",
    "movable",
    "pourable",
    "pourto",
    "containable",
    "drinkable",
    "openable",
    "placeable",
    "closeable",
    "scrubbable",
    "scrubber",
    "stationary",
)
AFFORDANCE_ALIASES: dict[str, str] = {"cleanable": "scrubbable", "closable": "closeable"}
AFFORDANCE_NAMES: tuple[str, ...] = (*AFFORDANCES, *AFFORDANCE_ALIASES)

# The paper's reward features: its 11 affordance labels minus pourable and scrubbable, which
# pourto and scrubber make redundant (its assumption 1); stationary is "no affordance active".
REWARD_AFFORDANCES: tuple[str, ...] = (
    "reachable",
    "movable",
    "pourto",
    "containable",
    "drinkable",
    "openable",
    "placeable",
    "closeable",
    "scrubber",
)

# What every household object offers (O-PrO's HouseholdObject): it says nothing of what an
# object is for.
UNIVERSAL_AFFORDANCES = frozenset({"reachable", "stationary"})


def use_of(affordances: Iterable[str]) -> str:
    """What an object is for, as the reward features name it: the affordances O-PrO says its
    type offers beyond what every household object does (``Offers(movable,placeable)`` for a
    book, a plate and a remote alike)."""
    return f"Offers({','.join(sorted(set(affordances) - UNIVERSAL_AFFORDANCES))})"


INTENTS: tuple[str, ...] = (
    "arranging_objects",
    "cleaning_objects",
    "having_meal",
    "making_cereal",
    "microwaving_food",
    "picking_objects",
    "stacking_objects",
    "taking_food",
    "taking_medicine",
    "unstacking_objects",
)

# The object types the bundled O-PrO describes (ontology/opro.owl, the CAD-120 objects), sorted
# as OntologyKB.known_types lists them. The OpenAPI document states them as the enum of an
# object's type without loading the ontology (create_app does no I/O); tests/test_ontology.py
# checks that they are the ones HermiT's reasoned ontology knows, so the two cannot drift.
OBJECT_TYPES: tuple[str, ...] = (
    "book",
    "bowl",
    "box",
    "cloth",
    "cup",
    "medcinebox",
    "microwave",
    "milk",
    "plate",
    "remote",
)


def normalise_action(name: str) -> str:
    return ACTION_ALIASES.get(name, name)


def normalise_affordance(name: str) -> str:
    return AFFORDANCE_ALIASES.get(name, name)

"""The intents' scripts for the SYNTHETIC generator (:mod:`service.data.synth`): per intent,
its objects and where they start, and its sequence of sub-activities with each object's
affordance label, modelled on the Subject 1 labelling; the table places the scripts name and
the frames each sub-activity lasts."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DURATIONS", "PLACES", "SCRIPTS", "Script", "Step"]


@dataclass(frozen=True)
class Step:
    """One segment of a script.

    ``obj`` is the object acted on (1-based as in CAD-120's ``aff_obj<k>``; 0 = the hand alone).
    ``goal`` says where the hand or the held object goes (see
    :meth:`service.data.synth_scene.Scene.goal_centre`): ``carry:P`` above table place P,
    ``at:P`` down on place P, ``over:k`` above object k, ``on:k`` onto object k, ``front:k`` in
    front of (microwave) k, ``in:k`` into k, ``head`` to the mouth, ``lift`` up off the table,
    ``wipe:k`` rubbing against k; ``-`` for none.
    ``affordances`` is every object's label in this segment (o1, o2, ... in order).
    """

    action: str
    obj: int
    goal: str
    affordances: tuple[str, ...]


def _s(action: str, obj: int, goal: str, labels: str) -> Step:
    return Step(action, obj, goal, tuple(labels.split()))


@dataclass(frozen=True)
class Script:
    """An intent: its objects (type alternatives, starting place) and its segments."""

    objects: tuple[tuple[tuple[str, ...], str], ...]
    steps: tuple[Step, ...]
    posture: str = "standing"
    same_type: bool = False  # all objects share one type, drawn once (stacks of like things)


# Table places: (lateral offset toward the acting hand's side, forward distance from the body)
# in mm. They mirror for a left-handed subject so the acting hand always has the objects at hand.
PLACES: dict[str, tuple[float, float]] = {
    "R": (300.0, 460.0),
    "C": (50.0, 500.0),
    "L": (-190.0, 470.0),
    "RF": (400.0, 680.0),
    "CF": (140.0, 700.0),
    "LF": (-130.0, 690.0),
    "MW": (380.0, 760.0),
}

SCRIPTS: dict[str, Script] = {
    # Move three objects to new places, one after another.
    "arranging_objects": Script(
        objects=((("box",), "R"), (("book",), "C"), (("cup", "bowl"), "L")),
        steps=(
            _s("null", 0, "-", "stationary stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary stationary"),
            _s("moving", 1, "carry:RF", "movable stationary stationary"),
            _s("placing", 1, "at:RF", "placeable stationary stationary"),
            _s("reaching", 2, "-", "stationary reachable stationary"),
            _s("moving", 2, "carry:CF", "stationary movable stationary"),
            _s("placing", 2, "at:CF", "stationary placeable stationary"),
            _s("reaching", 3, "-", "stationary stationary reachable"),
            _s("moving", 3, "carry:R", "stationary stationary movable"),
            _s("placing", 3, "at:R", "stationary stationary placeable"),
            _s("null", 0, "-", "stationary stationary stationary"),
        ),
    ),
    # Open the microwave, wipe inside it with the cloth, put the cloth back, close it.
    "cleaning_objects": Script(
        objects=((("microwave",), "MW"), (("cloth",), "C")),
        steps=(
            _s("null", 0, "-", "stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("opening", 1, "-", "openable stationary"),
            _s("reaching", 2, "-", "stationary reachable"),
            _s("moving", 2, "front:1", "stationary movable"),
            _s("scrubbing", 2, "wipe:1", "scrubbable scrubber"),
            _s("moving", 2, "carry:C", "stationary movable"),
            _s("placing", 2, "at:C", "stationary placeable"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("closing", 1, "-", "closeable stationary"),
            _s("null", 0, "-", "stationary stationary"),
        ),
    ),
    # Seated: eat from the bowl (hand between bowl and mouth), then drink from the cup.
    "having_meal": Script(
        objects=((("cup",), "R"), (("bowl",), "C")),
        posture="sitting",
        steps=(
            _s("null", 0, "-", "stationary stationary"),
            _s("reaching", 2, "-", "stationary reachable"),
            _s("eating", 2, "head", "stationary containable"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("moving", 1, "head", "movable stationary"),
            _s("drinking", 1, "head", "drinkable stationary"),
            _s("moving", 1, "carry:R", "movable stationary"),
            _s("placing", 1, "at:R", "placeable stationary"),
            _s("null", 0, "-", "stationary stationary"),
        ),
    ),
    # Bring the bowl to the centre, pour cereal then milk into it, put each back.
    "making_cereal": Script(
        objects=((("bowl",), "R"), (("box",), "CF"), (("milk",), "LF")),
        steps=(
            _s("null", 0, "-", "stationary stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary stationary"),
            _s("moving", 1, "carry:C", "movable stationary stationary"),
            _s("placing", 1, "at:C", "placeable stationary stationary"),
            _s("reaching", 2, "-", "stationary reachable stationary"),
            _s("moving", 2, "over:1", "stationary movable stationary"),
            _s("pouring", 2, "over:1", "pourto pourable stationary"),
            _s("moving", 2, "carry:RF", "stationary movable stationary"),
            _s("placing", 2, "at:RF", "stationary placeable stationary"),
            _s("reaching", 3, "-", "stationary stationary reachable"),
            _s("moving", 3, "over:1", "stationary stationary movable"),
            _s("pouring", 3, "over:1", "pourto stationary pourable"),
            _s("moving", 3, "carry:LF", "stationary stationary movable"),
            _s("placing", 3, "at:LF", "stationary stationary placeable"),
            _s("null", 0, "-", "stationary stationary stationary"),
        ),
    ),
    # Open the microwave, put the food in, close it.
    "microwaving_food": Script(
        objects=((("microwave",), "MW"), (("bowl", "box"), "C")),
        steps=(
            _s("null", 0, "-", "stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("opening", 1, "-", "openable stationary"),
            _s("reaching", 2, "-", "stationary reachable"),
            _s("moving", 2, "front:1", "stationary movable"),
            _s("placing", 2, "in:1", "containable placeable"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("closing", 1, "-", "closeable stationary"),
            _s("null", 0, "-", "stationary stationary"),
        ),
    ),
    # Pick one object up and hold it.
    "picking_objects": Script(
        objects=((("bowl", "remote", "cup"), "R"),),
        steps=(
            _s("null", 0, "-", "stationary"),
            _s("reaching", 1, "-", "reachable"),
            _s("moving", 1, "lift", "movable"),
            _s("null", 0, "-", "stationary"),
        ),
    ),
    # Stack o2 onto o1, then o3 onto o2.
    "stacking_objects": Script(
        objects=((("box", "bowl", "plate"), "C"), ((), "R"), ((), "L")),
        same_type=True,
        steps=(
            _s("null", 0, "-", "stationary stationary stationary"),
            _s("reaching", 2, "-", "stationary reachable stationary"),
            _s("moving", 2, "over:1", "stationary movable stationary"),
            _s("placing", 2, "on:1", "stationary placeable stationary"),
            _s("reaching", 3, "-", "stationary stationary reachable"),
            _s("moving", 3, "over:2", "stationary stationary movable"),
            _s("placing", 3, "on:2", "stationary stationary placeable"),
            _s("null", 0, "-", "stationary stationary stationary"),
        ),
    ),
    # Open the microwave, take the food out of it onto the table, close it.
    "taking_food": Script(
        objects=((("microwave",), "MW"), (("cup", "bowl"), "in:1")),
        steps=(
            _s("null", 0, "-", "stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("opening", 1, "-", "openable stationary"),
            _s("reaching", 2, "-", "containable reachable"),
            _s("moving", 2, "carry:C", "stationary movable"),
            _s("placing", 2, "at:C", "stationary placeable"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("closing", 1, "-", "closeable stationary"),
            _s("null", 0, "-", "stationary stationary"),
        ),
    ),
    # Open the medicine box, take a pill to the mouth, drink from the cup, put it down.
    "taking_medicine": Script(
        objects=((("medcinebox",), "R"), (("cup",), "C")),
        steps=(
            _s("null", 0, "-", "stationary stationary"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("opening", 1, "-", "openable stationary"),
            _s("reaching", 1, "-", "reachable stationary"),
            _s("moving", 0, "head", "stationary stationary"),
            _s("eating", 0, "head", "stationary stationary"),
            _s("reaching", 2, "-", "stationary reachable"),
            _s("moving", 2, "head", "stationary movable"),
            _s("drinking", 2, "head", "stationary drinkable"),
            _s("moving", 2, "carry:C", "stationary movable"),
            _s("placing", 2, "at:C", "stationary placeable"),
            _s("null", 0, "-", "stationary stationary"),
        ),
    ),
    # Take the stack o3-on-o2-on-o1 apart: o3 to one side, o2 to the other.
    "unstacking_objects": Script(
        objects=((("plate", "bowl", "box"), "C"), ((), "on:1"), ((), "on:2")),
        same_type=True,
        steps=(
            _s("null", 0, "-", "stationary stationary stationary"),
            _s("reaching", 3, "-", "stationary stationary reachable"),
            _s("moving", 3, "carry:R", "stationary stationary movable"),
            _s("placing", 3, "at:R", "stationary stationary placeable"),
            _s("reaching", 2, "-", "stationary reachable stationary"),
            _s("moving", 2, "carry:L", "stationary movable stationary"),
            _s("placing", 2, "at:L", "stationary placeable stationary"),
            _s("null", 0, "-", "stationary stationary stationary"),
        ),
    ),
}

# Frames per sub-activity (at 30 fps), before the subject's speed factor.
DURATIONS: dict[str, tuple[int, int]] = {
    "null": (25, 45),
    "reaching": (25, 45),
    "moving": (30, 60),
    "placing": (25, 45),
    "opening": (40, 70),
    "closing": (35, 60),
    "pouring": (45, 80),
    "eating": (45, 80),
    "drinking": (40, 80),
    "scrubbing": (60, 80),
}

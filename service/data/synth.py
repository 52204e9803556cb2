"""SYNTHETIC demonstrations in the CAD-120 file layout.

Real CAD-120 skeletons and object tracks are not on this machine, yet the metric path of the
system (positions -> QDC relations -> segmentation -> MLN) must run end to end. This module
writes plausible, fully labelled videos in the dataset's own layout so that path is exercised by
exactly the code that will read the real data (:func:`service.data.loaders.load_cad120`).

Everything written is marked synthetic: video ids are 10-digit strings starting with ``9`` (real
CAD-120 ids are timestamps starting with ``0`` or ``1``), subjects are ``SynthN``, and the output
folder holds a ``SYNTHETIC.md``. Results computed on this data must never be mixed with, or
reported as, results on real data.

The generator is one table (:data:`SCRIPTS`: per intent, its objects and its sub-activity
script, modelled on the Subject 1 labelling) and one small kinematics core (:class:`_Scene`):
a table scene in camera coordinates (mm, y up, z away from the camera), a 15-joint body that
stands or sits with a little sway, and an acting hand that moves with minimum-jerk profiles
toward or with the objects. Output is deterministic for a seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from service.data.loaders import KINECT_FX, KINECT_FY, project
from service.vocabulary import INTENTS, JOINTS

__all__ = [
    "DURATIONS",
    "OBJECT_SIZES",
    "PLACES",
    "SCRIPTS",
    "TRANSFORM_PLACEHOLDER",
    "Script",
    "Step",
    "generate",
]


# --------------------------------------------------------------------------------------------
# The scripts table
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """One segment of a script.

    ``obj`` is the object acted on (1-based as in CAD-120's ``aff_obj<k>``; 0 = the hand alone).
    ``goal`` says where the hand or the held object goes (see :meth:`_Scene.goal_centre`):
    ``carry:P`` above table place P, ``at:P`` down on place P, ``over:k`` above object k,
    ``on:k`` onto object k, ``front:k`` in front of (microwave) k, ``in:k`` into k, ``head`` to
    the mouth, ``lift`` up off the table, ``wipe:k`` rubbing against k; ``-`` for none.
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

# Object extents (width across the image, height, depth) in mm.
OBJECT_SIZES: dict[str, tuple[float, float, float]] = {
    "bowl": (160, 70, 160),
    "box": (180, 160, 70),
    "book": (230, 35, 160),
    "cloth": (220, 15, 180),
    "cup": (80, 100, 80),
    "medcinebox": (90, 60, 50),
    "microwave": (480, 290, 360),
    "milk": (90, 230, 90),
    "plate": (240, 25, 240),
    "remote": (190, 25, 55),
}
_TOP_GRIP = {"book", "cloth", "medcinebox", "plate", "remote"}  # flat things: taken from above
_DOOR_ANGLE = {"microwave": np.radians(55.0), "medcinebox": np.radians(100.0)}

# Body templates (person-left lateral, height above the floor, forward toward the camera), mm,
# for a 1700 mm person. Elbows are placed from shoulders and hands, so they are absent here.
_STANDING = {
    "head": (0, 1620, 0),
    "neck": (0, 1480, 0),
    "torso": (0, 1200, 0),
    "left_shoulder": (180, 1440, 0),
    "right_shoulder": (-180, 1440, 0),
    "left_hip": (100, 960, 0),
    "right_hip": (-100, 960, 0),
    "left_knee": (110, 520, 20),
    "right_knee": (-110, 520, 20),
    "left_hand": (270, 1060, 100),
    "right_hand": (-270, 1060, 100),
    "left_foot": (120, 80, 60),
    "right_foot": (-120, 80, 60),
}
_SITTING = {
    "head": (0, 1260, 0),
    "neck": (0, 1120, 0),
    "torso": (0, 850, 0),
    "left_shoulder": (180, 1080, 0),
    "right_shoulder": (-180, 1080, 0),
    "left_hip": (110, 480, 0),
    "right_hip": (-110, 480, 0),
    "left_knee": (120, 500, 420),
    "right_knee": (-120, 500, 420),
    "left_hand": (160, 470, 240),
    "right_hand": (-160, 470, 240),
    "left_foot": (120, 80, 460),
    "right_foot": (-120, 80, 460),
}
_TABLE_EDGE = 300.0  # forward distance of the table's near edge from the body

# Placeholder written for each object box's 2D transform (t1..t6): an identity-like 2x3 affine
# ``[[1,0,0],[0,1,0]]`` row by row; the loaders do not use it.
TRANSFORM_PLACEHOLDER = "1,0,0,0,1,0"


# --------------------------------------------------------------------------------------------
# Kinematics core
# --------------------------------------------------------------------------------------------


def _min_jerk(n: int) -> np.ndarray:
    """Minimum-jerk progress 0 -> 1 over n frames (the last frame reaches 1)."""
    tau = np.arange(1, n + 1) / n
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


@dataclass
class _Subject:
    """Per-subject variation: body, camera/table placement, speed, handedness."""

    name: str
    side: float  # camera-x direction of the acting hand: -1 right hand, +1 left hand
    scale: float  # body height / 1700 mm
    root: np.ndarray  # floor point under the pelvis, camera frame (mm)
    table_height: float
    speed: float  # > 1 is slower (longer segments)
    sway: float  # body sway amplitude (mm)

    @property
    def hand(self) -> str:
        return "left_hand" if self.side > 0 else "right_hand"


def _draw_subject(name: str, left_handed: bool, rng: np.random.Generator) -> _Subject:
    camera_height = rng.uniform(1150, 1300)
    root = np.array([rng.uniform(-150, 150), -camera_height, rng.uniform(2750, 3100)])
    return _Subject(
        name=name,
        side=1.0 if left_handed else -1.0,
        scale=rng.uniform(1600, 1850) / 1700,
        root=root,
        table_height=rng.uniform(720, 780),
        speed=rng.uniform(0.85, 1.2),
        sway=rng.uniform(6, 18),
    )


def _acted_on(k: int | None, action: str) -> int:
    """The index of the object a step's action needs (every script names one for these)."""
    if k is None:
        raise ValueError(f"a {action} step needs an object")
    return k


class _Scene:
    """One video: the table, the objects' centres, the acting hand, and what it holds."""

    def __init__(
        self, subject: _Subject, script: Script, types: list[str], rng: np.random.Generator
    ) -> None:
        self.subject, self.script, self.rng = subject, script, rng
        self.template = _STANDING if script.posture == "standing" else _SITTING
        self.sizes = np.array([OBJECT_SIZES[t] for t in types])
        self.types = types
        # Each video moves the places a little, so no two videos have the same layout.
        self.jitter = {p: rng.normal(0, 25, size=2) for p in PLACES}
        self.centres = np.zeros((len(types), 3))
        for k, (_, start) in enumerate(script.objects):
            self.centres[k] = self.goal_centre(k, start if ":" in start else f"at:{start}")
        self.door = np.zeros(len(types))  # door / lid angle of each object (radians)
        self.rest = self.body_point(self.template[subject.hand])
        self.hand = self.rest.copy()
        self.held: int | None = None
        self.grip = np.zeros(3)  # hand - held object's centre, fixed while it is held

    # -- geometry ------------------------------------------------------------------------

    def body_point(self, p: tuple[float, float, float]) -> np.ndarray:
        """A body template point (person-left, up, forward) in the camera frame. The person
        faces the camera, so their left is camera +x and forward is camera -z."""
        s = self.subject.scale
        return self.subject.root + np.array([p[0] * s, p[1] * s, -p[2] * s])

    def place(self, name: str) -> np.ndarray:
        """Table-top point of a place, mirrored to the acting hand's side."""
        lateral, forward = np.array(PLACES[name]) + self.jitter[name]
        sub = self.subject
        return sub.root + np.array([sub.side * lateral, sub.table_height, -forward])

    def mouth(self) -> np.ndarray:
        """Just below and in front of the head joint."""
        return self.body_point(self.template["head"]) + np.array([0.0, -90.0, -80.0])

    def hand_at_mouth(self) -> np.ndarray:
        """Where an empty hand goes to feed: at the mouth, a little below and in front."""
        return self.mouth() + np.array([0.0, -20.0, -40.0])

    def top(self, k: int) -> np.ndarray:
        return self.centres[k] + np.array([0.0, self.sizes[k, 1] / 2, 0.0])

    def grasp(self, k: int) -> np.ndarray:
        """Where the hand touches object k (its handle or lid when it has a door)."""
        w, h, d = self.sizes[k]
        if self.types[k] == "microwave":
            offset = np.array([self.subject.side * 0.35 * w, 0.0, d / 2 + 30])
        elif self.types[k] in _TOP_GRIP:
            offset = np.array([0.0, h / 2 + 30, 0.0])
        else:  # the side facing the person (camera +z)
            offset = np.array([0.0, 0.1 * h, d / 2 + 30])
        return self.centres[k] + offset + self.door_offset(k, self.door[k])

    def door_offset(self, k: int, angle: np.ndarray | float) -> np.ndarray:
        """Displacement of the handle of object k's door (or lid) opened by ``angle``."""
        angle = np.asarray(angle, dtype=float)[..., None]
        w, _, d = self.sizes[k]
        if self.types[k] == "microwave":
            # A side-hinged door: the handle swings inward and toward the person (camera +z).
            radius, across, along = 0.6 * w, [-self.subject.side, 0, 0], [0, 0, 1]
        else:
            # A lid hinged at its back edge: the front lifts and swings back (camera -z).
            radius, across, along = d, [0, 0, -1], [0, 1, 0]
        return radius * (
            (1 - np.cos(angle)) * np.array(across, float) + np.sin(angle) * np.array(along, float)
        )

    def goal_centre(self, k: int, goal: str) -> np.ndarray:
        """Where object k's centre goes for a goal (see :class:`Step`)."""
        kind, _, arg = goal.partition(":")
        h_k = self.sizes[k, 1]
        if kind == "at":
            return self.place(arg) + np.array([0.0, h_k / 2, 0.0])
        if kind == "carry":
            return self.place(arg) + np.array([0.0, h_k / 2 + 120, 0.0])
        if kind == "lift":
            return self.centres[k] + np.array([0.0, 220.0, 120.0])
        if kind == "head":
            return self.mouth() + np.array([0.0, -0.3 * h_k, -30.0])
        j = int(arg) - 1
        w_j, h_j, d_j = self.sizes[j]
        if kind == "on":
            return self.top(j) + np.array([0.0, h_k / 2, 0.0])
        if kind == "over":
            return self.top(j) + np.array([self.subject.side * 40, h_k / 2 + 30, 0.0])
        if kind == "front":
            return self.centres[j] + np.array([0.0, -h_j / 2 + h_k / 2 + 40, d_j / 2 + 140])
        if kind == "in":
            return self.centres[j] + np.array([0.0, -h_j / 2 + 25 + h_k / 2, 0.0])
        if kind == "wipe":
            return self.centres[j] + np.array([0.0, -h_j / 2 + 40 + h_k / 2, d_j / 2 - 90])
        raise ValueError(f"unknown goal {goal!r}")

    # -- one segment -----------------------------------------------------------------------

    def segment(self, step: Step, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The acting hand (n, 3) and every object's centre (K, n, 3) over one segment."""
        s = _min_jerk(n)[:, None]
        tau = (np.arange(1, n + 1) / n)[:, None]
        bump = np.sin(np.pi * tau)  # 0 -> 1 -> 0: a gesture that returns where it started
        objects = np.repeat(self.centres[:, None, :], n, axis=1)
        k = step.obj - 1 if step.obj else None
        start = self.hand
        action = step.action
        if action == "reaching":
            k = _acted_on(k, action)
            self.held = None
            hand = start + (self.grasp(k) - start) * s
        elif action in ("opening", "closing"):
            k = _acted_on(k, action)
            a0, a1 = (0.0, _DOOR_ANGLE[self.types[k]])
            if action == "closing":
                a0, a1 = a1, a0
            angle = a0 + (a1 - a0) * s[:, 0]
            closed = self.grasp(k) - self.door_offset(k, self.door[k])
            hand = closed + self.door_offset(k, angle)
            hand += (start - hand[0]) * (1 - s)  # absorb any gap left by the reaching
            self.door[k] = a1
        elif action in ("moving", "placing") and k is None:  # the empty hand (a pill) to the mouth
            if step.goal != "head":
                raise ValueError(f"an empty hand can only move to the head, not {step.goal!r}")
            hand = start + (self.hand_at_mouth() - start) * s
        elif action in ("moving", "placing"):
            k = _acted_on(k, action)
            self.take(k)
            target = self.goal_centre(k, step.goal)
            centre = self.centres[k] + (target - self.centres[k]) * s
            hand = centre + self.grip
        elif action == "pouring":  # tilt: the hand dips and swings a little over the target
            k = _acted_on(k, action)
            self.take(k)
            hand = start + bump * np.array([self.subject.side * 35.0, -30.0, 0.0])
        elif action == "drinking":  # the cup tips up against the mouth and back
            k = _acted_on(k, action)
            self.take(k)
            hand = start + bump * np.array([0.0, 30.0, -15.0])
        elif action == "eating" and k is not None:  # bites: bowl -> mouth -> bowl, twice
            trips = 0.5 - 0.5 * np.cos(2 * np.pi * 2 * tau)
            hand = start + (self.hand_at_mouth() - start) * trips
        elif action == "eating":  # the hand stays at the mouth
            hand = start + bump * np.array([0.0, 15.0, -10.0])
        elif action == "scrubbing":  # press the cloth against the object and rub
            k = _acted_on(k, action)
            self.take(k)
            j = int(step.goal.partition(":")[2]) - 1
            approach = _min_jerk(max(1, n // 4))
            progress = np.concatenate([approach, np.ones(n - len(approach))])[:, None]
            contact = self.goal_centre(k, step.goal)
            centre = self.centres[k] + (contact - self.centres[k]) * progress
            cycles = self.rng.uniform(3, 5)
            rub = np.hstack(
                [
                    0.25 * self.sizes[j, 0] * np.sin(2 * np.pi * cycles * tau),
                    20 * np.sin(4 * np.pi * cycles * tau),
                    np.zeros_like(tau),
                ]
            )
            hand = centre + self.grip + rub * progress * bump
        elif action == "null" and self.held is None:
            hand = start + (self.rest - start) * s
        elif action == "null":
            hand = start + bump * self.rng.normal(0, 10, size=3)
        else:
            raise ValueError(f"no kinematics for {action!r}")
        if self.held is not None:
            objects[self.held] = hand - self.grip
        self.hand = hand[-1]
        self.centres = objects[:, -1].copy()
        if action == "placing":
            self.held = None  # put down: the object rests where it is, the hand lets go
        return hand, objects

    def take(self, k: int) -> None:
        """Grasp object k (keeping the hand-object offset the reaching left) if not held."""
        if self.held != k:
            self.held = k
            self.grip = self.hand - self.centres[k]

    # -- the whole video ---------------------------------------------------------------------

    def run(self, lengths: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Joints (T, 15, 3) and object centres (K, T, 3) in the camera frame (mm)."""
        hands, objects = zip(
            *(self.segment(step, n) for step, n in zip(self.script.steps, lengths, strict=True)),
            strict=True,
        )
        hand = np.concatenate(hands)
        centres = np.concatenate(objects, axis=1)
        return self.body(hand), centres

    def body(self, hand: np.ndarray) -> np.ndarray:
        """The 15 joints around an acting-hand trajectory: the template with sway, a forward
        lean when the hand reaches far, and elbows between shoulders and hands."""
        sub, rng = self.subject, self.rng
        t = np.arange(len(hand))[:, None]
        freq, phase = rng.uniform(0.004, 0.012, size=2), rng.uniform(0, 2 * np.pi, size=2)
        sway = sub.sway * np.hstack(
            [
                np.sin(2 * np.pi * freq[0] * t + phase[0]),
                0.2 * np.sin(2 * np.pi * freq[1] * t + phase[1]),
                np.sin(2 * np.pi * freq[1] * t + phase[0]),
            ]
        )
        forward = sub.root[2] - hand[:, 2]  # how far in front of the body the hand is
        lean = np.clip(0.45 * (forward - _TABLE_EDGE), 0, 220)[:, None] * np.array([0, 0, -1.0])
        lean_weight = {
            "head": 1.0,
            "neck": 1.0,
            "left_shoulder": 1.0,
            "right_shoulder": 1.0,
            "torso": 0.5,
        }
        joints = np.empty((len(hand), len(JOINTS), 3))
        for j, name in enumerate(JOINTS):
            if name in self.template:
                joints[:, j] = self.body_point(self.template[name]) + sway
                joints[:, j] += lean_weight.get(name, 0.0) * lean
        joints[:, JOINTS.index(sub.hand)] = hand
        for side in ("left", "right"):
            shoulder = joints[:, JOINTS.index(f"{side}_shoulder")]
            wrist = joints[:, JOINTS.index(f"{side}_hand")]
            outward = 60.0 if side == "left" else -60.0
            joints[:, JOINTS.index(f"{side}_elbow")] = (shoulder + wrist) / 2 + np.array(
                [outward, -110.0 * sub.scale, 0.0]
            )
        return joints + rng.normal(0, 3.0, size=joints.shape)  # sensor noise


# --------------------------------------------------------------------------------------------
# Writing the CAD-120 layout
# --------------------------------------------------------------------------------------------

# Orientation written for every joint: the person faces the camera (a half turn about y).
_FACING = "-1,0,0,0,1,0,0,0,-1"
_Z_UP = "1,0,0,0\n0,0,-1,0\n0,1,0,0\n0,0,0,1\n"  # camera (y up) -> z vertical, no translation


def _skeleton_text(joints: np.ndarray, confidence: np.ndarray) -> str:
    lines = []
    for i in range(len(joints)):
        values = [str(i + 1)]
        for j in range(len(JOINTS)):
            x, y, z = joints[i, j]
            c = int(confidence[i, j])
            head = f"{_FACING},1," if j < 11 else ""  # only the first 11 have orientations
            values.append(f"{head}{x:.2f},{y:.2f},{z:.2f},{c}")
        lines.append(",".join(values) + ",")
    return "\n".join(lines) + "\nEND\n"


def _boxes(
    centres: np.ndarray, size: tuple[float, float, float], rng: np.random.Generator
) -> np.ndarray:
    """Integer boxes (T, 4: x1, y1, x2, y2) in the 640x480 image for one object's centres."""
    w, h, d = size
    z = centres[:, 2]
    uv = project(centres) + rng.normal(0, 1.5, size=(len(centres), 2))
    half = np.stack([0.5 * KINECT_FX * w / z, 0.5 * KINECT_FY * (h + 0.35 * d) / z], axis=1)
    box = np.hstack([uv - half, uv + half]) + rng.normal(0, 1.0, size=(len(centres), 4))
    box = np.clip(np.rint(box), 0, [639, 479, 639, 479])
    return box.astype(int)


def _video_id(subject_index: int, intent_index: int, video: int) -> str:
    # 9 + subject (3) + intent (2) + video (4): ten digits, never a real CAD-120 timestamp id.
    return f"9{subject_index:03d}{intent_index:02d}{video:04d}"


def _synthetic_note(
    seed: int, subjects: Sequence[str], videos_per_intent: int, left_handed: Sequence[str]
) -> str:
    return f"""# SYNTHETIC DATA - not CAD-120

Every file under this folder is SYNTHETIC: generated by affordance-irl
(`service.data.synth.generate`) with seed {seed}, subjects {", ".join(subjects)}
(left-handed: {", ".join(left_handed) or "none"}), {videos_per_intent} video(s) per intent.
It imitates the CAD-120 file layout so the metric pipeline can be exercised end to end.

**Never mix these files, or results computed from them, with real data or real results.**

- Video ids are 10-digit strings starting with `9`; real CAD-120 ids never do.
- Subjects are `SynthN`; activityLabel.txt writes them `synthN`.
- Skeletons (`<id>.txt`): mm in the camera frame (y up); every orientation is a fixed
  placeholder (the person faces the camera) with confidence 1; foot confidences are
  occasionally 0 (dropouts).
- Object tracks (`<id>_obj<k>.txt`): boxes are projected object centres with the Kinect
  intrinsics (fx=fy=525, cx=319.5, cy=239.5) and a size per object type; the transform
  fields t1..t6 are an identity-like placeholder `{TRANSFORM_PLACEHOLDER}`.
- `<id>_globalTransform.txt`: a fixed 4x4 rotation making the camera's y axis the vertical z.
"""


def generate(
    out_dir: Path,
    *,
    subjects: Sequence[str] = ("Synth1", "Synth2"),
    videos_per_intent: int = 3,
    seed: int = 0,
    left_handed: Sequence[str] = ("Synth2",),
) -> list[Path]:
    """Write synthetic videos in the CAD-120 layout under ``out_dir``; return the files written.

    Layout: ``out_dir/<Subject>_annotations/<activity>/{activityLabel.txt, labeling.txt,
    <id>.txt, <id>_obj<k>.txt, <id>_globalTransform.txt}`` and ``out_dir/SYNTHETIC.md``.
    Every video of every intent in :data:`SCRIPTS` is generated for every subject; subjects in
    ``left_handed`` act with their left hand. The bytes written depend only on the arguments.

    Refuses (``FileExistsError``) to write into a non-empty folder that is not already marked
    synthetic, so synthetic files can never end up beside real data.
    """
    out_dir = Path(out_dir)
    note = out_dir / "SYNTHETIC.md"
    if out_dir.exists() and any(out_dir.iterdir()) and not note.is_file():
        raise FileExistsError(f"{out_dir} is not empty and not a synthetic data folder")
    if not 1 <= len(subjects) <= 999 or not 1 <= videos_per_intent <= 9999:
        raise ValueError("1-999 subjects and 1-9999 videos per intent")
    if len(set(subjects)) != len(subjects):
        raise ValueError(f"subject names repeat: {list(subjects)}")
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [note]
    lefties = [name for name in subjects if name in left_handed]
    note.write_text(_synthetic_note(seed, subjects, videos_per_intent, lefties))
    for s_index, name in enumerate(subjects, start=1):
        subject = _draw_subject(name, name in left_handed, np.random.default_rng([seed, s_index]))
        for i_index, intent in enumerate(INTENTS, start=1):
            folder = out_dir / f"{name}_annotations" / intent
            folder.mkdir(parents=True, exist_ok=True)
            labels, segments = [], []
            for video in range(1, videos_per_intent + 1):
                rng = np.random.default_rng([seed, s_index, i_index, video])
                vid = _video_id(s_index, i_index, video)
                label, rows, files = _write_video(folder, vid, intent, subject, rng)
                labels.append(label)
                segments.extend(rows)
                written.extend(files)
            for filename, lines in (("activityLabel.txt", labels), ("labeling.txt", segments)):
                (folder / filename).write_text("\n".join(lines) + "\n")
                written.append(folder / filename)
    return sorted(written)


def _write_video(
    folder: Path, vid: str, intent: str, subject: _Subject, rng: np.random.Generator
) -> tuple[str, list[str], list[Path]]:
    """Simulate and write one video; return its activityLabel line, labeling lines, files."""
    script = SCRIPTS[intent]
    types: list[str] = []
    for choices, _ in script.objects:
        types.append(types[0] if script.same_type and types else str(rng.choice(choices)))
    lengths = [
        max(10, round(rng.integers(lo, hi + 1) * subject.speed))
        for lo, hi in (DURATIONS[step.action] for step in script.steps)
    ]
    joints, centres = _Scene(subject, script, types, rng).run(lengths)
    confidence = np.ones(joints.shape[:2], dtype=int)
    feet = [JOINTS.index("left_foot"), JOINTS.index("right_foot")]
    confidence[:, feet] = rng.random((len(joints), 2)) >= 0.01  # the table sometimes hides them
    u, v = np.moveaxis(project(joints), -1, 0)
    confidence[(u < 0) | (u >= 640) | (v < 0) | (v >= 480)] = 0  # out of view: not tracked

    files = [folder / f"{vid}.txt"]
    files[0].write_text(_skeleton_text(joints, confidence))
    for k, kind in enumerate(types, start=1):
        box = _boxes(centres[k - 1], OBJECT_SIZES[kind], rng)
        text = "".join(
            f"{i},{k},{x1},{y1},{x2},{y2},{TRANSFORM_PLACEHOLDER}\n"
            for i, (x1, y1, x2, y2) in enumerate(box.tolist(), start=1)
        )
        files.append(folder / f"{vid}_obj{k}.txt")
        files[-1].write_text(text)
    files.append(folder / f"{vid}_globalTransform.txt")
    files[-1].write_text(_Z_UP)

    label = (
        ",".join(
            [vid, intent, subject.name.lower(), *(f"{k}:{t}" for k, t in enumerate(types, start=1))]
        )
        + ","
    )
    ends = np.cumsum(lengths)
    rows = [
        ",".join([vid, str(end - n + 1), str(end), step.action, *step.affordances])
        for step, n, end in zip(script.steps, lengths, ends.tolist(), strict=True)
    ]
    return label, rows, files

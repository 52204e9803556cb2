"""The kinematics of one SYNTHETIC video (for :mod:`service.data.synth`): a table scene in
camera coordinates (mm, y up, z away from the camera), a 15-joint body that stands or sits with
a little sway, and an acting hand that moves with minimum-jerk profiles toward or with the
objects, following a script of :mod:`service.data.synth_scripts`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from service.data.synth_scripts import PLACES, Script, Step
from service.vocabulary import JOINTS

__all__ = ["OBJECT_SIZES", "Scene", "Subject", "draw_subject"]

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


def _min_jerk(n: int) -> np.ndarray:
    """Minimum-jerk progress 0 -> 1 over n frames (the last frame reaches 1)."""
    tau = np.arange(1, n + 1) / n
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


@dataclass
class Subject:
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


def draw_subject(name: str, left_handed: bool, rng: np.random.Generator) -> Subject:
    camera_height = rng.uniform(1150, 1300)
    root = np.array([rng.uniform(-150, 150), -camera_height, rng.uniform(2750, 3100)])
    return Subject(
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


class Scene:
    """One video: the table, the objects' centres, the acting hand, and what it holds."""

    def __init__(
        self, subject: Subject, script: Script, types: list[str], rng: np.random.Generator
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

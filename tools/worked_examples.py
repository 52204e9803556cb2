"""Writes docs/examples/bowl-into-microwave.{symbolic,qualitative,metric}.json: one activity
(put a bowl in the microwave: reach the door, open it, take the bowl, carry it in, close the
door; a cup stands by on the table) written at each level of demonstration/v1, from the one
phase table docs/demonstration-v1.md walks through. Run from the repository's root:

    .venv/bin/python tools/worked_examples.py

The metric file's positions are made so that SCAE's QDC boundaries in metres (touch < 0.1 m,
near < 0.4 m, medium < 0.8 m) give back the qualitative file's relations frame by frame
(tests/test_worked_examples.py checks it).
"""

from __future__ import annotations

import json
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "docs" / "examples"
OBJECTS = [
    {"id": "o1", "type": "microwave"},
    {"id": "o2", "type": "bowl"},
    {"id": "o3", "type": "cup"},
]

# (first frame, last frame, what the person does, the symbolic label, where the right hand
# and the bowl are, in metres: x to the right, y up, z away from the camera). The microwave
# (its centre, as a tracker's box gives it) stands on a counter at chest height, the cup on
# the table; the head and the left hand stay where they are. Each phase's positions hold
# through the phase.
MICROWAVE = (0.55, 1.35, 2.00)
CUP = (-0.60, 0.85, 1.90)
HEAD = (0.38, 1.58, 2.18)
LEFT_HAND = (-0.30, 0.80, 2.25)
TABLE = (0.00, 0.85, 1.80)  # the bowl on the table
INSIDE = (0.55, 1.30, 2.06)  # the bowl in the microwave: 8 cm from its centre, touching it
DOOR = (0.57, 1.35, 1.95)  # the hand on the door: 5 cm from the microwave's centre
PHASES = [
    (1, 30, "stands at the table", ("null", {"o1": "stationary"}), (0.10, 0.95, 2.45), TABLE),
    (
        31,
        60,
        "reaches for the microwave's door",
        ("reaching", {"o1": "reachable"}),
        (0.42, 1.30, 2.20),
        TABLE,
    ),
    (61, 150, "opens the door", ("opening", {"o1": "openable"}), DOOR, TABLE),
    (
        151,
        180,
        "reaches for the bowl",
        ("reaching", {"o1": "stationary"}),
        (0.15, 0.95, 1.90),
        TABLE,
    ),
    (
        181,
        270,
        "carries the bowl to the microwave",
        ("moving", {"o1": "stationary"}),
        (0.40, 1.33, 1.95),
        (0.40, 1.30, 1.95),
    ),
    (271, 330, "puts the bowl in", ("placing", {"o1": "containable"}), (0.55, 1.33, 2.04), INSIDE),
    (
        331,
        360,
        "lets go and reaches for the door",
        ("reaching", {"o1": "reachable"}),
        (0.42, 1.30, 1.80),
        INSIDE,
    ),
    (361, 420, "closes the door", ("closing", {"o1": "closeable"}), DOOR, INSIDE),
    (421, 450, "steps back", ("null", {"o1": "stationary"}), (0.10, 0.95, 2.45), INSIDE),
]
# the pairs a tracker's output is turned into: each hand and the head with each object, the
# objects with each other (bowl and microwave: the bowl inside touches it)
PAIRS = [
    ("right_hand", "o1"),
    ("right_hand", "o2"),
    ("right_hand", "o3"),
    ("left_hand", "o1"),
    ("left_hand", "o2"),
    ("left_hand", "o3"),
    ("head", "o1"),
    ("head", "o2"),
    ("head", "o3"),
    ("o1", "o2"),
    ("o2", "o3"),
    ("o1", "o3"),
]
BOUNDS = ((0.1, "touch"), (0.4, "near"), (0.8, "medium"))


def metric_frames() -> list[dict]:
    return [
        {
            "frame": frame,
            "joints": {"right_hand": list(hand), "left_hand": list(LEFT_HAND), "head": list(HEAD)},
            "objects": {"o1": list(MICROWAVE), "o2": list(bowl), "o3": list(CUP)},
        }
        for first, last, _, _, hand, bowl in PHASES
        for frame in range(first, last + 1)
    ]


def qdc(a: list[float], b: list[float]) -> str:
    distance = sum((x - y) ** 2 for x, y in zip(a, b, strict=True)) ** 0.5
    return next((name for bound, name in BOUNDS if distance < bound), "far")


def relation_frames(frames: list[dict]) -> list[dict]:
    out = []
    for f in frames:
        where = f["joints"] | f["objects"]
        pairs = {f"{a}|{b}": qdc(where[a], where[b]) for a, b in PAIRS}
        out.append({"frame": f["frame"], "pairs": {k: v for k, v in pairs.items() if v != "far"}})
    return out


def _dump(document: dict, frames_key: str) -> str:
    """The document as JSON with one frame a line, so a reader can follow it frame by frame."""
    head = {k: v for k, v in document.items() if k != frames_key}
    lines = ",\n  ".join(json.dumps(f, separators=(",", ":")) for f in document[frames_key])
    return f'{json.dumps(head)[:-1]},\n "{frames_key}": [\n  {lines}\n ]}}\n'


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    common = {"schema": "demonstration/v1"}
    frames = metric_frames()
    documents = {
        # at the symbolic level every object listed is in the scene (no relations tell the
        # ones standing by), so only the two the activity handles are listed
        "symbolic": {
            "id": "bowl-into-microwave-symbolic",
            "objects": OBJECTS[:2],
            "segments": [
                {"start": first, "end": last, "action": action, "affordances": affordances}
                for first, last, _, (action, affordances), *_ in PHASES
            ],
        },
        "qualitative": {
            "id": "bowl-into-microwave-qualitative",
            "objects": OBJECTS,
            "relations": relation_frames(frames),
        },
        "metric": {
            "id": "bowl-into-microwave-metric",
            "objects": OBJECTS,
            "units": "m",
            "frames": frames,
        },
    }
    for (level, document), key in zip(
        documents.items(), ("segments", "relations", "frames"), strict=True
    ):
        path = OUT / f"bowl-into-microwave.{level}.json"
        path.write_text(_dump({**common, **document}, key))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()

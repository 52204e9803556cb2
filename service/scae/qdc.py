"""Qualitative Distance Calculus: metric positions -> touch / near / medium / far.

The region boundaries are the State advice (paper section 5.2.1): the Advisor owns them, SCAE
applies them. A relation is the first region whose upper bound the Euclidean distance does
not exceed; beyond the last bound it is ``far``.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

import numpy as np

from service.demonstration import MetricFrame, RelationFrame
from service.domain import QDCBoundaries
from service.vocabulary import QDC

# Joints whose relations to objects carry meaning for manipulation (the hands act, the head
# marks eating and drinking, the torso marks carrying close to the body).
RELATION_JOINTS: tuple[str, ...] = ("head", "torso", "left_hand", "right_hand")


def relation_pairs(objects: Sequence[str], joints: Sequence[str]) -> list[tuple[str, str]]:
    """The entity pairs SCAE relates: joint-object, head-hand, hand-hand, object-object."""
    pairs = [(j, o) for j in joints for o in objects]
    hands = [j for j in ("left_hand", "right_hand") if j in joints]
    if "head" in joints:
        pairs += [("head", h) for h in hands]
    if len(hands) == 2:
        pairs.append((hands[1], hands[0]))
    pairs += list(combinations(objects, 2))
    return pairs


def classify(distances: np.ndarray, boundaries: QDCBoundaries) -> np.ndarray:
    """Index into ``QDC`` for each distance (vectorised)."""
    return np.searchsorted(boundaries.bounds, distances, side="left")


def abstract_frames(
    frames: Sequence[MetricFrame], objects: Sequence[str], boundaries: QDCBoundaries
) -> list[RelationFrame]:
    """Per-frame QDC relations from metric frames.

    A pair is related in a frame only when both entities are tracked in that frame; nothing is
    invented for missing joints or objects.
    """
    joints = [j for j in RELATION_JOINTS if any(j in f.joints for f in frames)]
    pairs = relation_pairs(objects, joints)
    if not pairs:
        return [RelationFrame(frame=f.frame, pairs={}) for f in frames]
    entities = list(dict.fromkeys([e for p in pairs for e in p]))
    index = {e: i for i, e in enumerate(entities)}
    dim = max(
        (len(p) for f in frames for p in (*f.joints.values(), *f.objects.values())), default=3
    )
    positions = np.full((len(frames), len(entities), dim), np.nan)
    for t, frame in enumerate(frames):
        for name, point in (*frame.joints.items(), *frame.objects.items()):
            if name in index:
                positions[t, index[name], : len(point)] = point
    a = np.array([index[p[0]] for p in pairs])
    b = np.array([index[p[1]] for p in pairs])
    distances = np.linalg.norm(positions[:, a] - positions[:, b], axis=-1)
    labels = classify(np.nan_to_num(distances, nan=np.inf), boundaries)
    known = ~np.isnan(distances)
    keys = [f"{x}|{y}" for x, y in pairs]
    return [
        RelationFrame(
            frame=frame.frame,
            pairs={keys[k]: QDC[labels[t, k]] for k in np.flatnonzero(known[t])},
        )
        for t, frame in enumerate(frames)
    ]

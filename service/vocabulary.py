"""What SCAE sees in every world: the skeleton's joints and the QDC relations.

A world's own names (its base actions, affordances, intents and object types) are data in its
folder (:mod:`service.worlds`), not here.
"""

from __future__ import annotations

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

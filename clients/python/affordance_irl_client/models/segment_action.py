from enum import StrEnum


class SegmentAction(StrEnum):
    CLEANING = "cleaning"
    CLOSING = "closing"
    DRINKING = "drinking"
    EATING = "eating"
    MOVING = "moving"
    NULL = "null"
    OPENING = "opening"
    PLACING = "placing"
    POURING = "pouring"
    REACHING = "reaching"
    SCRUBBING = "scrubbing"

    def __str__(self) -> str:
        return str(self.value)

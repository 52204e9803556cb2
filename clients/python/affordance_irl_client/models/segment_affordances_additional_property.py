from enum import StrEnum


class SegmentAffordancesAdditionalProperty(StrEnum):
    CLEANABLE = "cleanable"
    CLOSABLE = "closable"
    CLOSEABLE = "closeable"
    CONTAINABLE = "containable"
    DRINKABLE = "drinkable"
    MOVABLE = "movable"
    OPENABLE = "openable"
    PLACEABLE = "placeable"
    POURABLE = "pourable"
    POURTO = "pourto"
    REACHABLE = "reachable"
    SCRUBBABLE = "scrubbable"
    SCRUBBER = "scrubber"
    STATIONARY = "stationary"

    def __str__(self) -> str:
        return str(self.value)

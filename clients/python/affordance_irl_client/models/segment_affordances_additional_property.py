from enum import StrEnum


class SegmentAffordancesAdditionalProperty(StrEnum):
    ADDABLE = "addable"
    CLEANABLE = "cleanable"
    CLOSABLE = "closable"
    CLOSEABLE = "closeable"
    CONTAINABLE = "containable"
    CRACKABLE = "crackable"
    CUTTABLE = "cuttable"
    CUTTER = "cutter"
    DRINKABLE = "drinkable"
    FRYABLE = "fryable"
    HEATABLE = "heatable"
    MOVABLE = "movable"
    OPENABLE = "openable"
    PEELABLE = "peelable"
    PLACEABLE = "placeable"
    POURABLE = "pourable"
    POURTO = "pourto"
    REACHABLE = "reachable"
    SCRUBBABLE = "scrubbable"
    SCRUBBER = "scrubber"
    SPOONABLE = "spoonable"
    SPREADABLE = "spreadable"
    SQUEEZABLE = "squeezable"
    SQUEEZER = "squeezer"
    STATIONARY = "stationary"
    STIRRABLE = "stirrable"

    def __str__(self) -> str:
        return str(self.value)

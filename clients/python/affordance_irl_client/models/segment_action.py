from enum import StrEnum


class SegmentAction(StrEnum):
    ADDING = "adding"
    BUTTERING = "buttering"
    CLEANING = "cleaning"
    CLOSING = "closing"
    CRACKING = "cracking"
    CUTTING = "cutting"
    DRINKING = "drinking"
    EATING = "eating"
    FRYING = "frying"
    MOVING = "moving"
    NULL = "null"
    OPENING = "opening"
    PEELING = "peeling"
    PLACING = "placing"
    POURING = "pouring"
    PUTTING = "putting"
    REACHING = "reaching"
    SCRUBBING = "scrubbing"
    SMEARING = "smearing"
    SPOONING = "spooning"
    SQUEEZING = "squeezing"
    STIRFRYING = "stirfrying"
    STIRRING = "stirring"
    TAKING = "taking"

    def __str__(self) -> str:
        return str(self.value)

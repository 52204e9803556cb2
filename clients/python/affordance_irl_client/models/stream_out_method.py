from enum import StrEnum


class StreamOutMethod(StrEnum):
    AHP = "ahp"
    LIKELIHOOD = "likelihood"

    def __str__(self) -> str:
        return str(self.value)

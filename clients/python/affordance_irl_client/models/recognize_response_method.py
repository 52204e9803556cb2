from enum import StrEnum


class RecognizeResponseMethod(StrEnum):
    AHP = "ahp"
    LIKELIHOOD = "likelihood"

    def __str__(self) -> str:
        return str(self.value)

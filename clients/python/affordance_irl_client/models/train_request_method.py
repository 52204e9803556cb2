from enum import StrEnum


class TrainRequestMethod(StrEnum):
    AHP = "ahp"
    LIKELIHOOD = "likelihood"

    def __str__(self) -> str:
        return str(self.value)

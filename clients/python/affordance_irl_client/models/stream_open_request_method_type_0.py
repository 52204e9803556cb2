from enum import StrEnum


class StreamOpenRequestMethodType0(StrEnum):
    AHP = "ahp"
    LIKELIHOOD = "likelihood"

    def __str__(self) -> str:
        return str(self.value)

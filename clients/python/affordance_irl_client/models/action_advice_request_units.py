from enum import StrEnum


class ActionAdviceRequestUnits(StrEnum):
    M = "m"
    MM = "mm"
    PX = "px"

    def __str__(self) -> str:
        return str(self.value)

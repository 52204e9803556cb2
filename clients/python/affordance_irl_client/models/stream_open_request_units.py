from enum import StrEnum


class StreamOpenRequestUnits(StrEnum):
    M = "m"
    MM = "mm"
    PX = "px"

    def __str__(self) -> str:
        return str(self.value)

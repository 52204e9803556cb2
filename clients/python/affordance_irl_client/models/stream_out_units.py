from enum import StrEnum


class StreamOutUnits(StrEnum):
    M = "m"
    MM = "mm"
    PX = "px"

    def __str__(self) -> str:
        return str(self.value)

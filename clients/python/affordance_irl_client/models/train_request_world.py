from enum import StrEnum


class TrainRequestWorld(StrEnum):
    BREAKFAST = "breakfast"
    CAD120 = "cad120"

    def __str__(self) -> str:
        return str(self.value)

from enum import StrEnum


class TrainRequestLevelsType0Item(StrEnum):
    METRIC = "metric"
    QUALITATIVE = "qualitative"
    SYMBOLIC = "symbolic"

    def __str__(self) -> str:
        return str(self.value)

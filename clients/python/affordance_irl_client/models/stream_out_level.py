from enum import StrEnum


class StreamOutLevel(StrEnum):
    METRIC = "metric"
    QUALITATIVE = "qualitative"
    SYMBOLIC = "symbolic"

    def __str__(self) -> str:
        return str(self.value)

from enum import StrEnum


class SampleSummaryLevelsItem(StrEnum):
    METRIC = "metric"
    QUALITATIVE = "qualitative"
    SYMBOLIC = "symbolic"

    def __str__(self) -> str:
        return str(self.value)

from enum import StrEnum


class StepOutSource(StrEnum):
    INFERENCE = "inference"
    LABEL = "label"

    def __str__(self) -> str:
        return str(self.value)

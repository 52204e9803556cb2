from enum import StrEnum


class RelationFramePairsAdditionalProperty(StrEnum):
    FAR = "far"
    MEDIUM = "medium"
    NEAR = "near"
    TOUCH = "touch"

    def __str__(self) -> str:
        return str(self.value)

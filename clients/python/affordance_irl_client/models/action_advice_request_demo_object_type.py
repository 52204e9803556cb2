from enum import StrEnum


class ActionAdviceRequestDemoObjectType(StrEnum):
    BOOK = "book"
    BOWL = "bowl"
    BOX = "box"
    CLOTH = "cloth"
    CUP = "cup"
    MEDCINEBOX = "medcinebox"
    MICROWAVE = "microwave"
    MILK = "milk"
    PLATE = "plate"
    REMOTE = "remote"

    def __str__(self) -> str:
        return str(self.value)

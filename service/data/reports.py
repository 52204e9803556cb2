"""What loading produced and what went wrong: the demonstrations read, each fault found (file,
1-based line, reason), and the collector the loaders report faults to (forgiving by default, the
first fault raises in strict mode)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from service.demonstration import Demonstration

__all__ = ["Issues", "LoadError", "LoadIssue", "LoadReport"]


@dataclass
class LoadIssue:
    """One fault found while loading: where (file, 1-based line if known) and why."""

    path: Path
    line: int | None
    message: str

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line is not None else f"{self.path}"
        return f"{where}: {self.message}"


@dataclass
class LoadReport:
    """What a loader produced: the valid demonstrations, every fault, and the source format."""

    demonstrations: list[Demonstration]
    issues: list[LoadIssue]
    source: str  # "demonstration/v1" | "cad120" | "cad120+demonstration/v1"
    origins: dict[str, tuple[Path, int | None]] = field(default_factory=dict)  # id -> where
    world: str | None = None  # the world the demonstrations were read in


class LoadError(Exception):
    """Raised in strict mode on the first fault; ``issues`` holds the faults found so far."""

    def __init__(self, issues: list[LoadIssue]) -> None:
        self.issues = list(issues)
        super().__init__("; ".join(str(i) for i in self.issues) or "load failed")


class Issues:
    """Collects issues; in strict mode the first one raises."""

    def __init__(self, strict: bool) -> None:
        self.strict = strict
        self.items: list[LoadIssue] = []

    def add(self, path: Path, line: int | None, message: str) -> None:
        self.items.append(LoadIssue(Path(path), line, message))
        if self.strict:
            raise LoadError(self.items)

    def warn(self, path: Path, line: int | None, message: str) -> None:
        """Record a change made to the data that skipped nothing (a resolved glitch): reported
        like a fault, but strict mode does not stop on it."""
        self.items.append(LoadIssue(Path(path), line, message))

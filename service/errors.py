"""Errors of the domain code that the HTTP layer answers for, in a module that imports
nothing heavy: ``service.api.problems`` maps them to responses without loading pracmln or
owlready2. They are re-exported where they are raised (``service.advisor.mln.inference``,
``service.advisor.ontology``)."""

from __future__ import annotations

import math
from collections.abc import Iterable

__all__ = ["InferenceTimeout", "UnknownObjectType"]


class InferenceTimeout(TimeoutError):
    """A query did not finish within the engine's ``time_limit_s``."""

    def __init__(self, limit_s: float, method: str, n_worlds: int, waited_for_lock: bool):
        self.limit_s = limit_s
        self.method = method
        self.n_worlds = n_worlds
        what = (
            "was still waiting for another pracmln query to finish"
            if waited_for_lock
            else f"did not finish ({method} over {_fmt_worlds(n_worlds)} possible worlds)"
        )
        super().__init__(
            f"MLN query exceeded the time limit of {limit_s:g} s: it {what}. "
            "Raise time_limit_s, or reduce the query (fewer query atoms, more evidence, smaller "
            "domains; for MC-SAT also a lower mcsat_max_steps)."
        )


def _fmt_worlds(n: int) -> str:
    return str(n) if n < 10**7 else f"~10^{math.log10(n):.0f}"


class UnknownObjectType(KeyError):
    """Raised for an object type that no loaded ontology file describes."""

    def __init__(self, object_type: str, known: Iterable[str]) -> None:
        self.object_type = object_type
        self.known = sorted(known)
        super().__init__(
            f"unknown object type {object_type!r}; known types: {', '.join(self.known)}"
        )

    def __str__(self) -> str:
        # KeyError.__str__ would repr() the message and wrap it in quotes.
        return str(self.args[0])

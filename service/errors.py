"""Errors of the domain code that the HTTP layer answers for, in a module that imports
nothing heavy: ``service.api.problems`` maps them to responses without loading pracmln or
owlready2. The Advisor's are re-exported where they are raised (``service.advisor.mln_engine``,
``service.advisor.ontology``); the store's (:class:`StoreError` and its kinds) are raised by
``service.store``, which knows nothing of HTTP: they carry what happened, and the HTTP layer
words what a client does about it."""

from __future__ import annotations

import math
from collections.abc import Iterable

__all__ = [
    "InferenceTimeout",
    "StoreError",
    "StreamCorrupt",
    "StreamExpired",
    "StreamRefused",
    "TooManyStreams",
    "UnknownObjectType",
    "UnknownStream",
    "WriteFailed",
]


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


# --------------------------------------------------------------------------------------------
# the store's (service.store)


class StoreError(Exception):
    """An error of the service's store (its models, jobs' records or streams' journal)."""


class WriteFailed(StoreError):
    """``what`` could not be written (``error``, the disk's answer); nothing of it was kept."""

    def __init__(self, what: str, error: OSError) -> None:
        self.what = what
        self.error = error
        super().__init__(f"{what} could not be written ({error.strerror}); nothing of it was kept")


class TooManyStreams(StoreError):
    """``open`` streams are open, ``limit`` the most the store takes (of one client's, when
    ``per_client``); streams expire after ``idle`` seconds without a chunk."""

    def __init__(self, open: int, limit: int, idle: float, *, per_client: bool = False) -> None:
        self.open = open
        self.limit = limit
        self.idle = idle
        self.per_client = per_client
        whose = "one client" if per_client else "the store"
        super().__init__(f"{open} streams are open, the most {whose} takes ({limit})")


class UnknownStream(StoreError):
    """No stream ``stream_id``: never opened, closed, or expired (after ``idle`` seconds
    without a chunk) and removed."""

    def __init__(self, stream_id: str, idle: float) -> None:
        self.stream_id = stream_id
        self.idle = idle
        super().__init__(f"unknown stream {stream_id!r}")


class StreamRefused(StoreError):
    """Stream ``stream_id``'s files are not the store's (``reason``: e.g. a symbolic link):
    nothing outside the store is read or written."""

    def __init__(self, stream_id: str, reason: str) -> None:
        self.stream_id = stream_id
        self.reason = reason
        super().__init__(f"stream {stream_id!r} is refused: {reason}")


class StreamExpired(StoreError):
    """Stream ``stream_id`` took no chunk for ``idle`` seconds, so it was removed."""

    def __init__(self, stream_id: str, idle: float) -> None:
        self.stream_id = stream_id
        self.idle = idle
        super().__init__(f"stream {stream_id!r} expired: no chunk came for {idle:g} s")


class StreamCorrupt(StoreError):
    """Stream ``stream_id``'s journal (the file ``journal``) cannot be trusted: ``reason``;
    frames may be missing, so it is not recognised."""

    def __init__(self, stream_id: str, reason: str, journal: str = "chunks.jsonl") -> None:
        self.stream_id = stream_id
        self.reason = reason
        self.journal = journal
        super().__init__(f"stream {stream_id!r} cannot be trusted: its journal {journal} {reason}")

"""Errors of the domain code that the HTTP layer answers for, in a module that imports
nothing heavy: ``service.api.problems`` renders them without loading pracmln or owlready2.

:class:`Problem` and its kinds carry the status they are answered with, so that the code
below the HTTP layer (the Advisor's clients) can say how a failure is to be answered without
knowing HTTP. The store's (:class:`StoreError` and its kinds) are raised by ``service.store``:
they carry what happened, and the HTTP layer words what a client does about it. The others
are re-exported where they are raised (``service.advisor.mln.inference``,
``service.advisor.ontology``, ``service.models``)."""

from __future__ import annotations

import errno
import math
from collections.abc import Iterable
from typing import Any

__all__ = [
    "DISK_FULL",
    "Conflict",
    "Forbidden",
    "InferenceTimeout",
    "InsufficientStorage",
    "InvalidInput",
    "ModelLevelUnavailable",
    "NotFound",
    "PayloadTooLarge",
    "Problem",
    "StoreError",
    "StoreUnavailable",
    "StreamCorrupt",
    "StreamExpired",
    "StreamRefused",
    "TooManyStreams",
    "Unauthorized",
    "Unavailable",
    "UnknownObjectType",
    "UnknownStream",
    "WriteFailed",
    "unknown",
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


class ModelLevelUnavailable(ValueError):
    """An intent model has no recognizer for the level asked for (or, when none was asked
    for, the level the demonstration carries); ``known`` lists the levels it has. The HTTP
    API answers it 404 naming them, as it does any other name of a model's that does not
    exist (``/advice/intent?level=``, ``/models/{id}/reward.png?level=``): the request is
    valid, the model it names lacks the part."""

    def __init__(self, model_id: str, level: str, known: Iterable[str]) -> None:
        self.model_id = model_id
        self.level = level
        self.known = sorted(known)
        super().__init__(
            f"model {model_id!r} has no recognizer for the {level} level (it has "
            f"{', '.join(self.known) or 'none'})"
        )


class OutsideWorld(ValueError):
    """A demonstration names what its world does not have (an action, an affordance, an
    object type). ``faults`` are pydantic-style error dicts (``loc`` within the
    demonstration, ``msg`` naming the world's names and the nearest one, ``input``), so the
    HTTP API answers them as any other field's fault: 422, each by its path."""

    def __init__(self, world: str, faults: list[dict[str, Any]]) -> None:
        self.world = world
        self.faults = faults
        shown = "; ".join(f"{'.'.join(map(str, f['loc']))}: {f['msg']}" for f in faults[:3])
        more = f" (and {len(faults) - 3} more)" if len(faults) > 3 else ""
        super().__init__(f"not of world {world!r}: {shown}{more}")


# --------------------------------------------------------------------------------------------
# problem types: what the service's own code raises, with the status that answers it


class Problem(Exception):
    """An error with an HTTP status; ``extensions`` become extra members of the problem."""

    status = 500
    title = "Internal server error"
    slug = "internal"

    def __init__(
        self,
        detail: str,
        *,
        status: int | None = None,
        title: str | None = None,
        slug: str | None = None,
        headers: dict[str, str] | None = None,
        **extensions: Any,
    ) -> None:
        super().__init__(detail)
        self.detail = detail
        self.status = status or self.status
        self.title = title or self.title
        self.slug = slug or self.slug
        self.headers = headers or {}
        self.extensions = extensions


class InvalidInput(Problem):
    status, title, slug = 422, "Invalid request", "validation"


class NotFound(Problem):
    """A model, job or object type that does not exist; ``known`` lists the ones that do."""

    status, title, slug = 404, "Not found", "not-found"


class Conflict(Problem):
    status, title, slug = 409, "Conflict", "conflict"


class PayloadTooLarge(Problem):
    status, title, slug = 413, "Content too large", "too-large"


class InsufficientStorage(Problem):
    status, title, slug = 507, "Insufficient storage", "insufficient-storage"


DISK_FULL = (errno.ENOSPC, errno.EDQUOT)


class Unauthorized(Problem):
    status, title, slug = 401, "API key required", "unauthorized"


class Forbidden(Problem):
    status, title, slug = 403, "Forbidden", "forbidden"


class Unavailable(Problem):
    """Temporarily unable to answer (loading, training, a time limit); ``retry_after`` s."""

    status, title, slug = 503, "Service unavailable", "unavailable"

    def __init__(self, detail: str, *, retry_after: int | None = 5, **kw: Any) -> None:
        headers = {"Retry-After": str(retry_after)} if retry_after is not None else {}
        super().__init__(detail, headers=headers, retry_after=retry_after, **kw)


def unknown(kind: str, name: str, known: Iterable[str], field: str | None = None) -> NotFound:
    """404 for an unknown ``kind`` (model, job, object type), naming the known ones."""
    known = sorted(known)
    listed = ", ".join(known) if known else "none"
    where = f"{field}: " if field else ""
    extensions: dict[str, Any] = {"field": field} if field else {}
    return NotFound(f"{where}unknown {kind} {name!r}; known: {listed}", known=known, **extensions)


# --------------------------------------------------------------------------------------------
# the store's (service.store)


class StoreError(Exception):
    """An error of the service's store (its models, jobs' records or streams' journal)."""


class StoreUnavailable(StoreError):
    """The store's database could not be reached (or answer) for ``what``: ``reason``, the
    driver's words; nothing was changed by the request that met it."""

    def __init__(self, what: str, reason: str) -> None:
        self.what = what
        self.reason = reason
        super().__init__(f"the store is unreachable for {what}: {reason}")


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

"""Admission control: a bound on the heavy requests one worker process has in hand at once.

Each request is bounded (``AFFIRL_MAX_BODY``, frames, objects), but nothing else bounds how
many arrive together, and a worker's memory follows the size of the bodies it holds (the
measurements are in docs/reliability.md), so :class:`Admission` bounds the bodies in hand:
their number, and their sizes once they begin to arrive (a body declared but not sent holds
nothing).
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable

from starlette.types import ASGIApp, Receive, Scope, Send

from service.api.problems import Problem, problem_response

_SCOPE_KEY = "affirl.admission"
RETRY_AFTER = 1  # seconds: a heavy request takes a second or two at the largest bodies


class Ticket:
    """One admitted request's share of the budget: its declared size once its body has begun
    to arrive (before that, nothing), or the bytes that have arrived of a body sent without
    a size; released when its last holder is done."""

    def __init__(self, owner: Admission, number: int, declared: int = 0) -> None:
        # number: its place in the set of requests in hand
        self.owner, self.number, self.declared = owner, number, declared
        self.weight, self.received, self._holders = 0, 0, 1

    def grow(self, size: int) -> bool:
        """Count ``size`` more bytes of the body (the first of a declared body reserves all
        of it); False when that does not fit the budget. A body fits whatever its size while
        no other holds any bytes, so the bound never refuses what the body limit allows."""
        owner = self.owner
        with owner.lock:
            need = max(self.received + size, self.declared) - self.weight
            others = owner.bytes - self.weight
            if need > 0 and others and owner.bytes + need > owner.max_bytes:
                return False
            self.received += size
            if need > 0:
                self.weight += need
                owner.bytes += need
        return True

    def keep(self) -> Callable[[], None]:
        """One more holder; the returned function releases its hold (once)."""
        with self.owner.lock:
            self._holders += 1
        released = threading.Event()

        def release() -> None:
            if not released.is_set():
                released.set()
                self.release()

        return release

    def release(self) -> None:
        with self.owner.lock:
            self._holders -= 1
            if self._holders == 0:
                self.owner.tickets.discard(self.number)
                self.owner.bytes -= self.weight


class Admission:
    """Pure ASGI middleware; place it outside the request guard, which reads the body.

    - a request with a body (every ``POST`` of the API: recognition, advice, training
      uploads) is admitted while the worker has fewer than ``max_concurrent`` such requests
      in hand and the bytes of their bodies that have arrived, with its declared size, add
      up to at most ``max_bytes``; a request is always admitted when none is in hand, so the
      bound never refuses what the body limit allows;
    - otherwise it is answered at once, before its body is read, with 503 and
      ``Retry-After``;
    - its body counts from its first byte (the request guard calls :meth:`Ticket.grow`), not
      from its headers: a client that declares a large body and sends nothing holds nothing
      (and is cut off after the request guard's stall timeout). A body whose first byte
      finds its declared size no longer fits, or one sent without a size whose bytes do not
      fit as they arrive, is refused with the same 503, the connection then closed;
    - requests without a body (``GET``, ``DELETE``: health checks, reads) are never refused;
    - a training upload stays admitted until its job has ended, because the queued job holds
      its demonstrations (:func:`keep`).
    """

    def __init__(self, app: ASGIApp, *, max_concurrent: int, max_bytes: int, max_body: int) -> None:
        self.app = app
        self.max_concurrent, self.max_bytes, self.max_body = max_concurrent, max_bytes, max_body
        # A threading lock, not asyncio's: a training job releases from its own thread.
        self.lock = threading.Lock()
        self.tickets: set[int] = set()  # the numbers of the requests in hand
        self.bytes = 0
        self._numbers = itertools.count()

    @property
    def count(self) -> int:
        return len(self.tickets)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "websocket":
            scope[_SCOPE_KEY] = self  # each message is admitted (:func:`message`)
        declared = self._declared(scope) if scope["type"] == "http" else None
        if declared is None:
            await self.app(scope, receive, send)
            return
        ticket = self._admit(declared)
        if ticket is None:
            await busy(self, scope.get("path"))(scope, receive, send)
            return
        scope[_SCOPE_KEY] = ticket
        try:
            await self.app(scope, receive, send)
        finally:
            ticket.release()

    def _declared(self, scope: Scope) -> int | None:
        """The body's declared size (0 when sent without one); None: it is not counted."""
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        if declared is None:
            chunked = b"chunked" in headers.get(b"transfer-encoding", b"").lower()
            return 0 if chunked else None
        try:
            size = int(declared)
        except ValueError:
            return None  # the request guard answers 400
        return size if 0 < size <= self.max_body else None

    def _admit(self, declared: int, arrived: int = 0) -> Ticket | None:
        with self.lock:
            idle = not self.tickets
            if not idle and (
                self.count >= self.max_concurrent or self.bytes + declared > self.max_bytes
            ):
                return None
            ticket = Ticket(self, next(self._numbers), declared)
            self.tickets.add(ticket.number)
            ticket.weight = ticket.received = arrived
            self.bytes += arrived
        return ticket


class Busy(Problem):
    status, title, slug = 503, "Server busy", "busy"


def _busy(admission: Admission) -> Busy:
    with admission.lock:
        count, held = admission.count, admission.bytes
    return Busy(
        f"this worker is at its limit of requests with bodies in hand ({count} "
        f"requests, {held} bytes of bodies; the limits are AFFIRL_MAX_CONCURRENT="
        f"{admission.max_concurrent} and AFFIRL_MAX_CONCURRENT_BYTES={admission.max_bytes}); "
        f"retry after {RETRY_AFTER} s",
        headers={"Retry-After": str(RETRY_AFTER)},
        retry_after=RETRY_AFTER,
    )


def busy(admission: Admission, instance: str | None, **headers: str) -> Callable:
    """The 503 of a request the worker cannot take now."""
    problem = _busy(admission)
    return problem_response(
        problem.status,
        problem.detail,
        title=problem.title,
        slug=problem.slug,
        instance=instance,
        headers={**problem.headers, **headers},
        **problem.extensions,
    )


# What a labelled segment costs a recognition in memory (about 55 KB, measured), as the
# bytes of metric frames that cost as much (a metric body costs about 37 times its size:
# 1,500), rounded up for the memory a worker has before it.
SEGMENT_WEIGHT = 2500


def charge(scope: Scope, segments: int) -> None:
    """Count what a validated body's ``segments`` will cost, beyond its bytes, against the
    request's admission; raises :class:`Busy` when it does not fit (unless the request is
    the oldest in hand)."""
    held = ticket(scope)
    if held is not None and segments and not held.grow(segments * SEGMENT_WEIGHT):
        raise _busy(held.owner)


def message(scope: Scope, size: int) -> Callable[[], None]:
    """Admit a WebSocket message of ``size`` bytes, which has arrived whole, as a request's
    body would be admitted; the result releases it, once the message is answered. Raises
    :class:`Busy` when the worker cannot take it now."""
    owner: Admission | None = scope.get(_SCOPE_KEY)
    if owner is None:  # an app without admission
        return lambda: None
    admitted = owner._admit(size, arrived=size)
    if admitted is None:
        raise _busy(owner)
    return admitted.release


def ticket(scope: Scope) -> Ticket | None:
    """The admission of the request, if it was counted."""
    return scope.get(_SCOPE_KEY)


def keep(scope: Scope) -> Callable[[], None]:
    """Hold the request's admission beyond its response; call the result to let it go."""
    held = ticket(scope)
    return held.keep() if held is not None else (lambda: None)

"""Admission control: a bound on the heavy requests one worker process has in hand at once.

Each request is bounded (``AFFIRL_MAX_BODY``, frames, objects), but nothing else bounds how
many arrive together, and a worker's memory follows the size of the bodies it holds (the
measurements are in the README), so :class:`Admission` bounds the bodies in hand: their
number, and their bytes as they arrive (a body declared but not sent holds nothing).
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable

from starlette.types import ASGIApp, Receive, Scope, Send

from service.api.problems import Problem, problem_response

_SCOPE_KEY = "affirl.admission"
RETRY_AFTER = 1  # seconds: a heavy request takes a second or two at the largest bodies


class _Ticket:
    """One admitted request's share of the budget: the bytes of its body that have arrived,
    released when its last holder is done."""

    def __init__(self, owner: Admission, number: int) -> None:
        self.owner, self.number, self.weight, self._holders = owner, number, 0, 1

    def grow(self, size: int) -> bool:
        """Count ``size`` more bytes of the body; False when they do not fit the budget (the
        request is then refused). The oldest request in hand always grows, so one always
        completes, whatever the others hold."""
        owner = self.owner
        with owner.lock:
            if owner.bytes + size > owner.max_bytes and self.number != min(owner.tickets):
                return False
            self.weight += size
            owner.bytes += size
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
    - its body counts as it arrives (the request guard calls :meth:`_Ticket.grow`), not as
      declared: a client that declares a large body and sends nothing holds no bytes. A body
      whose bytes would pass ``max_bytes`` is refused with the same 503 (the connection then
      closed), unless its request is the oldest in hand, which always completes;
    - requests without a body (``GET``, ``DELETE``: health checks, reads) are never refused;
    - a training upload stays admitted until its job has ended, because the queued job holds
      its demonstrations (:func:`keep`).
    """

    def __init__(self, app: ASGIApp, *, max_concurrent: int, max_bytes: int, max_body: int) -> None:
        self.app = app
        self.max_concurrent, self.max_bytes, self.max_body = max_concurrent, max_bytes, max_body
        # A threading lock, not asyncio's: a training job releases from its own thread.
        self.lock = threading.Lock()
        self.tickets: set[int] = set()  # the numbers of the requests in hand, in order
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

    def _admit(self, declared: int, arrived: int = 0) -> _Ticket | None:
        with self.lock:
            idle = not self.tickets
            if not idle and (
                self.count >= self.max_concurrent or self.bytes + declared > self.max_bytes
            ):
                return None
            ticket = _Ticket(self, next(self._numbers))
            self.tickets.add(ticket.number)
            ticket.weight = arrived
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


def ticket(scope: Scope) -> _Ticket | None:
    """The admission of the request, if it was counted."""
    return scope.get(_SCOPE_KEY)


def keep(scope: Scope) -> Callable[[], None]:
    """Hold the request's admission beyond its response; call the result to let it go."""
    held = ticket(scope)
    return held.keep() if held is not None else (lambda: None)

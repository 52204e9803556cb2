"""Admission control: a bound on the heavy requests one worker process has in hand at once.

Each request is bounded (``AFFIRL_MAX_BODY``, frames, objects), but nothing else bounds how
many arrive together, and a worker's memory follows the size of the bodies it holds (the
measurements are in the README), so :class:`Admission` bounds the bodies in hand.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from starlette.types import ASGIApp, Receive, Scope, Send

from service.api.problems import problem_response

_SCOPE_KEY = "affirl.admission"
RETRY_AFTER = 1  # seconds: a heavy request takes a second or two at the largest bodies


class _Ticket:
    """One admitted request's share of the budget, released when its last holder is done."""

    def __init__(self, owner: Admission, weight: int) -> None:
        self._owner, self.weight, self._holders = owner, weight, 1

    def keep(self) -> Callable[[], None]:
        """One more holder; the returned function releases its hold (once)."""
        with self._owner.lock:
            self._holders += 1
        released = threading.Event()

        def release() -> None:
            if not released.is_set():
                released.set()
                self.release()

        return release

    def release(self) -> None:
        with self._owner.lock:
            self._holders -= 1
            if self._holders == 0:
                self._owner.count -= 1
                self._owner.bytes -= self.weight


class Admission:
    """Pure ASGI middleware; place it outside the request guard, which reads the body.

    - a request with a body (every ``POST`` of the API: recognition, advice, training
      uploads) is admitted while the worker has fewer than ``max_concurrent`` such requests
      in hand and their declared sizes, with its own, add up to at most ``max_bytes``; a
      request is always admitted when none is in hand, so the bound never refuses what the
      body limit allows;
    - otherwise it is answered at once, before its body is read, with 503 and
      ``Retry-After``;
    - a body sent without ``Content-Length`` counts as ``max_body`` (it may grow to that); one
      declared over ``max_body`` is not counted, since the request guard refuses it unread;
    - requests without a body (``GET``, ``DELETE``: health checks, reads) are never refused;
    - a training upload stays admitted until its job has ended, because the queued job holds
      its demonstrations (:func:`keep`).
    """

    def __init__(self, app: ASGIApp, *, max_concurrent: int, max_bytes: int, max_body: int) -> None:
        self.app = app
        self.max_concurrent, self.max_bytes, self.max_body = max_concurrent, max_bytes, max_body
        # A threading lock, not asyncio's: a training job releases from its own thread.
        self.lock = threading.Lock()
        self.count = 0
        self.bytes = 0

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        weight = self._weight(scope) if scope["type"] == "http" else None
        if weight is None:
            await self.app(scope, receive, send)
            return
        ticket = self._admit(weight)
        if ticket is None:
            await self._busy(scope.get("path"))(scope, receive, send)
            return
        scope[_SCOPE_KEY] = ticket
        try:
            await self.app(scope, receive, send)
        finally:
            ticket.release()

    def _weight(self, scope: Scope) -> int | None:
        """What the request counts against ``max_bytes``; None: it is not counted."""
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        if declared is None:
            chunked = b"chunked" in headers.get(b"transfer-encoding", b"").lower()
            return self.max_body if chunked else None
        try:
            size = int(declared)
        except ValueError:
            return None  # the request guard answers 400
        return size if 0 < size <= self.max_body else None

    def _admit(self, weight: int) -> _Ticket | None:
        with self.lock:
            idle = self.count == 0
            if not idle and (
                self.count >= self.max_concurrent or self.bytes + weight > self.max_bytes
            ):
                return None
            self.count += 1
            self.bytes += weight
        return _Ticket(self, weight)

    def _busy(self, instance: str | None) -> Callable:
        with self.lock:
            count, held = self.count, self.bytes
        return problem_response(
            503,
            f"this worker is at its limit of requests with bodies in hand ({count} "
            f"requests, {held} bytes of bodies; the limits are AFFIRL_MAX_CONCURRENT="
            f"{self.max_concurrent} and AFFIRL_MAX_CONCURRENT_BYTES={self.max_bytes}); "
            f"retry after {RETRY_AFTER} s",
            title="Server busy",
            slug="busy",
            instance=instance,
            headers={"Retry-After": str(RETRY_AFTER)},
            retry_after=RETRY_AFTER,
        )


def keep(scope: Scope) -> Callable[[], None]:
    """Hold the request's admission beyond its response; call the result to let it go."""
    ticket: _Ticket | None = scope.get(_SCOPE_KEY)
    return ticket.keep() if ticket is not None else (lambda: None)

"""The HTTP protocol uvicorn serves with: its own (httptools), plus a deadline for headers
(:class:`HeaderDeadlineProtocol`)."""

from __future__ import annotations

import asyncio
import functools
import json
from collections.abc import Callable
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from service.api.problems import PROBLEM_BASE, PROBLEM_JSON


class HeaderDeadlineProtocol(HttpToolsProtocol):
    """uvicorn's httptools protocol with a deadline for a request's headers.

    uvicorn closes a connection that stays idle ``timeout_keep_alive`` seconds after a
    response, but it has no limit on how long a request's headers may take: a client that
    opens a connection and sends nothing, or sends its headers a byte a second, holds the
    connection (and a file descriptor) for as long as it likes, and a few hundred such
    clients hold them all. This protocol gives every request ``header_timeout`` seconds from
    its connection opening, or from its first byte on a kept-alive connection, until its
    headers are complete; past that it answers 408 and closes the connection. The body has
    its own limit in the request guard (:class:`service.api.bodies.RequestGuard`,
    ``AFFIRL_BODY_TIMEOUT``).
    """

    def __init__(self, *args: Any, header_timeout: float, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.header_timeout = header_timeout
        self._header_deadline: asyncio.TimerHandle | None = None

    # asyncio declares BaseTransport; uvicorn's own override narrows it the same way
    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm()

    def on_message_begin(self) -> None:
        super().on_message_begin()
        if self._header_deadline is None:
            self._arm()

    def on_headers_complete(self) -> None:
        self._disarm()
        super().on_headers_complete()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def _arm(self) -> None:
        self._header_deadline = self.loop.call_later(self.header_timeout, self._too_slow)

    def _disarm(self) -> None:
        if self._header_deadline is not None:
            self._header_deadline.cancel()
            self._header_deadline = None

    def _too_slow(self) -> None:
        self._header_deadline = None
        if self.transport.is_closing():
            return
        if self.cycle is not None and not self.cycle.response_complete:
            # Headers pipelined behind a response still being written: a 408 now would cut
            # into that response.
            self.transport.close()
            return
        body = json.dumps(
            {
                "type": PROBLEM_BASE + "header-timeout",
                "title": "Request timeout",
                "status": 408,
                "detail": f"the request headers did not arrive within {self.header_timeout:g} s "
                "(AFFIRL_HEADER_TIMEOUT)",
            }
        ).encode()
        self.transport.write(
            b"HTTP/1.1 408 Request Timeout\r\ncontent-type: "
            + PROBLEM_JSON.encode()
            + b"\r\ncontent-length: "
            + str(len(body)).encode()
            + b"\r\nconnection: close\r\n\r\n"
            + body
        )
        self.transport.close()


def protocol(header_timeout: float) -> Callable[..., HeaderDeadlineProtocol]:
    """The ``http`` argument of uvicorn's config (a partial, so it pickles for workers)."""
    return functools.partial(HeaderDeadlineProtocol, header_timeout=header_timeout)

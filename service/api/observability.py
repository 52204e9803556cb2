"""What an operator watches: ``GET /metrics`` in Prometheus' text format, a request id on
every request (``X-Request-ID``, echoed, or made when the client sends none) and logs as one
JSON object a line carrying it.

The metrics are prometheus-client's, in its multiprocess mode when
``PROMETHEUS_MULTIPROC_DIR`` is set (``affirl serve`` sets it, so the uvicorn workers of one
replica add up): requests by route, method and status, their latency, recognitions by intent
and level, store errors by kind; the open streams and the jobs by state are read from the
store at each scrape (every replica sees the same store, so those are the store's)."""

from __future__ import annotations

import contextvars
import json
import logging
import os
import re
import time
import uuid
from typing import Any

from fastapi import APIRouter, Request
from prometheus_client import (
    CONTENT_TYPE_LATEST,
    REGISTRY,
    CollectorRegistry,
    Counter,
    Gauge,
    Histogram,
    generate_latest,
)
from prometheus_client.multiprocess import MultiProcessCollector
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import StoreError

__all__ = ["JsonLogs", "Observe", "count_recognition", "count_store_error", "router"]

MULTIPROC_ENV = "PROMETHEUS_MULTIPROC_DIR"
REQUEST_ID = "x-request-id"
_CLIENT_ID = re.compile(r"^[A-Za-z0-9._:-]{1,128}$")  # an id a client may choose
request_id: contextvars.ContextVar[str | None] = contextvars.ContextVar("request_id", default=None)

REQUESTS = Counter(
    "affirl_http_requests_total", "HTTP requests answered", ["route", "method", "status"]
)
LATENCY = Histogram(
    "affirl_http_request_duration_seconds",
    "Time from a request's start to its answer's last byte",
    ["route", "method"],
    buckets=(0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30),
)
RECOGNITIONS = Counter(
    "affirl_recognitions_total",
    "Recognitions answered, by top intent and level",
    ["intent", "level"],
)
STORE_ERRORS = Counter(
    "affirl_store_errors_total", "Requests refused by an error of the store", ["kind"]
)
STREAMS_OPEN = Gauge(
    "affirl_streams_open", "Streams open in the store", multiprocess_mode="mostrecent"
)
JOBS = Gauge(
    "affirl_jobs", "Training jobs in the store, by state", ["state"], multiprocess_mode="mostrecent"
)
JOB_STATES = ("queued", "running", "succeeded", "failed")


def count_recognition(intent: str, level: str) -> None:
    RECOGNITIONS.labels(intent=intent, level=level).inc()


def count_store_error(exc: StoreError) -> None:
    STORE_ERRORS.labels(kind=type(exc).__name__).inc()


class Observe:
    """ASGI middleware: the request's id (the client's ``X-Request-ID`` when it is a sane
    one, else a new one) in :data:`request_id` and on the answer, and the request's count and
    latency by its route's template (``/streams/{stream_id}``: a bounded set of labels)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        sent = dict(scope["headers"]).get(REQUEST_ID.encode(), b"").decode("latin-1")
        rid = sent if _CLIENT_ID.match(sent) else uuid.uuid4().hex
        token = request_id.set(rid)
        began = time.perf_counter()
        status = 500  # an answer never started is the server's failure

        async def send_with_id(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
                message["headers"] = [*message.get("headers", []), (b"x-request-id", rid.encode())]
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        finally:
            request_id.reset(token)
            if scope["type"] == "http":
                route = scope.get("route")
                path = getattr(route, "path", None) or "unrouted"
                method = scope["method"]
                REQUESTS.labels(route=path, method=method, status=str(status)).inc()
                LATENCY.labels(route=path, method=method).observe(time.perf_counter() - began)


class JsonLogs(logging.Formatter):
    """One JSON object a line: time, level, logger, message, the request id when there is
    one, and the exception's traceback when there is one."""

    def format(self, record: logging.LogRecord) -> str:
        line: dict[str, Any] = {
            "time": self.formatTime(record, "%Y-%m-%dT%H:%M:%S") + f".{int(record.msecs):03d}Z",
            "level": record.levelname.lower(),
            "logger": record.name,
            "message": record.getMessage(),
        }
        rid = request_id.get()
        if rid is not None:
            line["request_id"] = rid
        if record.exc_info:
            line["exception"] = self.formatException(record.exc_info)
        return json.dumps(line, ensure_ascii=False)


JsonLogs.converter = time.gmtime  # UTC, as the Z says

router = APIRouter()


@router.get("/metrics", include_in_schema=False)
def metrics(request: Request) -> Response:
    """The metrics in Prometheus' text format (of every worker of this replica)."""
    context = request.app.state.backend.context
    try:
        STREAMS_OPEN.set(context.streams.count())
        states = context.jobs.records.states()
        for state in JOB_STATES:
            JOBS.labels(state=state).set(states.get(state, 0))
    except StoreError as exc:  # the store's gauges keep their last values
        count_store_error(exc)
    if os.environ.get(MULTIPROC_ENV):
        registry = CollectorRegistry()
        MultiProcessCollector(registry)
        return Response(generate_latest(registry), media_type=CONTENT_TYPE_LATEST)
    return Response(generate_latest(REGISTRY), media_type=CONTENT_TYPE_LATEST)

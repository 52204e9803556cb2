"""What an operator watches, without a server: the request id a response echoes (the
client's when it is a sane one, a new one otherwise) and the JSON log line that carries it
(service.api.observability)."""

from __future__ import annotations

import io
import json
import logging
import sys

from fastapi import FastAPI
from fastapi.testclient import TestClient

from service.api.observability import JsonLogs, Observe

log = logging.getLogger("affirl.test-observability")


def _client(stream: io.StringIO) -> TestClient:
    handler = logging.StreamHandler(stream)
    handler.setFormatter(JsonLogs())
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    app = FastAPI()

    @app.get("/hello/{name}")
    def hello(name: str) -> dict:
        log.info("said hello to %s", name)
        return {"hello": name}

    app.add_middleware(Observe)
    return TestClient(app)


def test_a_sane_request_id_is_echoed_and_logged_an_unsafe_one_replaced() -> None:
    stream = io.StringIO()
    client = _client(stream)
    r = client.get("/hello/ann", headers={"X-Request-ID": "robot-7.req-42"})
    assert r.status_code == 200 and r.headers["x-request-id"] == "robot-7.req-42"
    line = json.loads(stream.getvalue().splitlines()[-1])
    assert line["message"] == "said hello to ann" and line["level"] == "info"
    assert line["request_id"] == "robot-7.req-42" and line["logger"] == log.name
    assert line["time"].endswith("Z")

    for unsafe in ("has spaces", "x" * 129, "new\\nline"):
        r = client.get("/hello/bob", headers={"X-Request-ID": unsafe})
        made = r.headers["x-request-id"]
        assert made != unsafe and len(made) == 32  # a new one, logged as such
        assert json.loads(stream.getvalue().splitlines()[-1])["request_id"] == made
    assert client.get("/hello/eve").headers["x-request-id"] != made  # one per request


def test_a_log_line_outside_a_request_has_no_id_and_keeps_its_traceback() -> None:
    try:
        raise ValueError("boom")
    except ValueError:
        record = logging.LogRecord("affirl", logging.ERROR, __file__, 1, "failed: %s", ("x",), None)
        record.exc_info = sys.exc_info()
    line = json.loads(JsonLogs().format(record))
    assert line["message"] == "failed: x" and "request_id" not in line
    assert "ValueError: boom" in line["exception"]

"""``/health`` and ``/ready``."""

from __future__ import annotations

from typing import Any, Literal

from service.api.schemas.base import Response


class Health(Response):
    status: Literal["ok"] = "ok"
    version: str


class Ready(Response):
    ready: bool
    checks: dict[str, Any]

"""The integration tests' live service: :class:`service.bench.serving.LocalServer` with the
test's API key and the package's learned MLNs, plus job and answer helpers."""

from __future__ import annotations

import copy
import time
from collections.abc import Sequence
from pathlib import Path

import httpx

from mln_rules import RULES_DIR
from service.bench.serving import REPO, LocalServer

__all__ = ["REPO", "Server", "stable", "wait_job"]


class Server(LocalServer):
    def __init__(self, store: Path, log: Path, *args: str, key: str, levels: str = "symbolic",
                 env: dict[str, str] | None = None, wrap: Sequence[str] = ()) -> None:
        super().__init__(store, log, *args, levels=levels,
                         env={"AFFIRL_API_KEY": key, "AFFIRL_RULES_DIR": str(RULES_DIR),
                              **(env or {})}, wrap=wrap)

    def wait_ready(self, timeout: float = 120.0) -> dict:
        try:
            return super().wait_ready(timeout)
        except RuntimeError as exc:
            raise AssertionError(str(exc)) from None


def wait_job(http: httpx.Client, job: dict, timeout: float = 180.0) -> dict:
    """Poll a training job until it ends."""
    deadline = time.monotonic() + timeout
    while job["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.2)
        job = http.get(f"/jobs/{job['id']}").json()
    return job


def stable(answer: dict) -> dict:
    """An answer without what legitimately varies between runs (timings, cache hits)."""
    answer = copy.deepcopy(answer)
    for varying in ("timing", "seconds", "cached"):
        answer.pop(varying, None)
    return answer


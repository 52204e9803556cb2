"""A live ``affirl serve`` for the integration tests: a uvicorn subprocess on a free loopback
port (through ``python -m service.cli``, so no console script on PATH is needed), real HermiT,
real pracmln, its own model store."""

from __future__ import annotations

import copy
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx

from mln_rules import RULES_DIR

REPO = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class Server:
    """One service process; ``env`` adds ``AFFIRL_*`` settings to the inherited environment."""

    def __init__(self, store: Path, log: Path, *args: str, key: str, levels: str = "symbolic",
                 env: dict[str, str] | None = None) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = log
        environ = {**os.environ, "AFFIRL_API_KEY": key, "AFFIRL_RULES_DIR": str(RULES_DIR),
                   "PYTHONWARNINGS": "ignore", **(env or {})}
        with open(log, "ab") as out:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "service.cli", "serve",
                 "--port", str(self.port), "--models", str(store), "--default-levels", levels,
                 "--log-level", "warning", *args],
                cwd=REPO, env=environ, stdout=out, stderr=subprocess.STDOUT,
                start_new_session=True,  # its own process group: kill() reaches every worker
            )
        self.http = httpx.Client(base_url=self.url, timeout=120)

    def wait_ready(self, timeout: float = 120.0) -> dict:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError(f"server exited ({self.proc.returncode}):\n{self.tail()}")
            try:
                r = self.http.get("/ready")
                if r.status_code == 200:
                    return r.json()
            except httpx.HTTPError:
                pass
            time.sleep(0.25)
        raise AssertionError(f"server not ready after {timeout} s:\n{self.tail()}")

    def tail(self) -> str:
        return self.log.read_text(errors="replace")[-3000:]

    def rss_bytes(self) -> int:
        """The resident set size of the (single-worker) server process now."""
        for line in Path(f"/proc/{self.proc.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
        raise AssertionError("no VmRSS in /proc status")

    def kill(self) -> None:
        """SIGKILL, as a power cut or the OOM killer would: no handler, no cleanup."""
        self.http.close()
        os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait(15)

    def stop(self) -> None:
        self.http.close()
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)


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

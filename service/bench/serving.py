"""``affirl serve`` in a child process on a free loopback port, for the benchmarks and the
integration tests: started through ``python -m service.cli`` (no console script needed), in
its own process group so every uvicorn worker can be stopped or killed at once."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import httpx

REPO = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _status_kib(pid: int, field: str) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise LookupError(f"no {field} in /proc/{pid}/status")


class LocalServer:
    """One service process tree; ``env`` adds ``AFFIRL_*`` settings to the environment."""

    def __init__(
        self,
        store: Path,
        log: Path,
        *args: str,
        levels: str = "symbolic",
        env: dict[str, str] | None = None,
        wrap: Sequence[str] = (),
    ) -> None:
        """``wrap`` is a command the server runs under (``unshare --pid ...``)."""
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = log
        # no sample models of the other worlds: trained in the background after /ready, they
        # would weigh on what is measured (a caller that wants them says so in ``env``)
        environ = {
            **os.environ,
            "PYTHONWARNINGS": "ignore",
            "AFFIRL_SAMPLE_MODELS": "false",
            **(env or {}),
        }
        with open(log, "ab") as out:
            self.proc = subprocess.Popen(
                [
                    *wrap,
                    sys.executable,
                    "-m",
                    "service.cli",
                    "serve",
                    "--port",
                    str(self.port),
                    "--models",
                    str(store),
                    "--default-levels",
                    levels,
                    "--log-level",
                    "warning",
                    *args,
                ],
                cwd=REPO,
                env=environ,
                stdout=out,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        self.http = httpx.Client(base_url=self.url, timeout=120)

    def wait_ready(self, timeout: float = 300.0) -> dict:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited ({self.proc.returncode}):\n{self.tail()}")
            try:
                r = self.http.get("/ready")
                if r.status_code == 200:
                    return r.json()
            except httpx.HTTPError:
                pass
            time.sleep(0.25)
        raise RuntimeError(f"the server was not ready after {timeout} s:\n{self.tail()}")

    def tail(self) -> str:
        return self.log.read_text(errors="replace")[-3000:]

    def worker_pids(self) -> list[int]:
        """The processes that serve requests: the server itself with one worker, else the
        worker processes uvicorn spawned (not its supervisor or multiprocessing's helpers)."""
        children = Path(f"/proc/{self.proc.pid}/task/{self.proc.pid}/children")
        workers = [
            pid
            for pid in map(int, children.read_text().split())
            if b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes()
        ]
        return workers or [self.proc.pid]

    def rss_bytes(self) -> int:
        """The resident set size of the server process now."""
        return _status_kib(self.proc.pid, "VmRSS") * 1024

    def peak_rss_bytes(self) -> dict[int, int]:
        """Each worker's peak resident set size so far (VmHWM), by pid."""
        return {pid: _status_kib(pid, "VmHWM") * 1024 for pid in self.worker_pids()}

    def kill(self) -> None:
        """SIGKILL to the whole tree, as a power cut or the OOM killer would: no cleanup."""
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

    def __enter__(self) -> LocalServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

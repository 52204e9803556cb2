"""Throughput against the HTTP floor, measured by wrk (a native load generator: Python
clients on the same two cores would measure themselves as much as the server).

Each request kind runs at ``connections`` concurrent connections and at one, on the same
server in the same run as ``GET /health`` (routing, middleware, JSON: the floor every request
pays), so a figure is read beside the floor as a ratio.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from service.demonstration import Demonstration

from .serving import LocalServer

#: The body's file is read once by the script; every request sends it.
POST_SCRIPT = """
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
local f = assert(io.open(os.getenv("AFFIRL_BENCH_BODY"), "rb"))
wrk.body = f:read("*a")
f:close()
"""
_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "m": 60.0}


@dataclass(frozen=True)
class Load:
    """One wrk run: a request kind at a number of connections."""

    name: str
    connections: int
    seconds: float
    requests: int
    errors: int  # non-2xx answers, and connect, read, write and timeout errors
    requests_per_s: float
    p50_s: float
    p99_s: float

    def row(self, floor: Load | None = None) -> str:
        beside = (
            f"  ({self.requests_per_s / floor.requests_per_s:.1%} of the floor's at as many "
            "connections)"
            if floor is not None and floor is not self
            else ""
        )
        return (
            f"{self.name + f', {self.connections} connection(s)':<64}{self.requests_per_s:>9.1f}"
            f" req/s  p50 {1e3 * self.p50_s:7.2f} ms  p99 {1e3 * self.p99_s:7.2f} ms  "
            f"errors {self.errors}{beside}"
        )

    def as_dict(self) -> dict:
        return asdict(self)


def available() -> bool:
    return shutil.which("wrk") is not None


def bodies(demos: Sequence[Demonstration]) -> dict[str, bytes]:
    """The bodies of the issue's figures: a labelled demonstration's segments alone
    (symbolic), and the per-frame relations of the bundled sample's longest demonstration
    (qualitative)."""
    labelled = next(d for d in demos if d.segments and d.intent)
    longest = max((d for d in demos if d.relations), key=lambda d: len(d.relations or []))
    parts = {
        "symbolic": (labelled, {"relations", "frames"}),
        "qualitative": (longest, {"segments", "frames"}),
    }
    return {
        level: json.dumps(
            {
                "demonstration": demo.model_dump(mode="json", exclude_none=True, exclude=drop),
                "level": level,
            }
        ).encode()
        for level, (demo, drop) in parts.items()
    }


def run(
    server: LocalServer,
    name: str,
    path: str,
    body: bytes | None,
    connections: int,
    seconds: float,
) -> Load:
    """wrk on ``path`` (GET, or POST of ``body``) with ``connections`` connections."""
    with tempfile.TemporaryDirectory(prefix="affirl-wrk-") as tmp:
        args = ["wrk", f"-t{min(2, connections)}", f"-c{connections}", f"-d{seconds:g}s"]
        env = None
        if body is not None:
            (Path(tmp) / "body.json").write_bytes(body)
            (Path(tmp) / "post.lua").write_text(POST_SCRIPT)
            args += ["-s", str(Path(tmp) / "post.lua")]
            env = {**os.environ, "AFFIRL_BENCH_BODY": str(Path(tmp) / "body.json")}
        out = subprocess.run(
            [*args, "--latency", server.url + path],
            capture_output=True,
            text=True,
            env=env,
            check=True,
            timeout=seconds + 60,
        ).stdout
    return parse(name, connections, out)


def parse(name: str, connections: int, out: str) -> Load:
    """A :class:`Load` from wrk's report (with ``--latency``)."""

    def number(pattern: str) -> str:
        found = re.search(pattern, out)
        if found is None:
            raise ValueError(f"wrk's report has no {pattern!r}:\n{out}")
        return found.group(1)

    def seconds(text: str) -> float:
        value, unit = re.fullmatch(r"([\d.]+)(us|ms|s|m)", text).groups()  # type: ignore[union-attr]
        return float(value) * _UNITS[unit]

    errors = sum(int(n) for n in re.findall(r"(?:connect|read|write|timeout) (\d+)", out))
    non_2xx = re.search(r"Non-2xx or 3xx responses: (\d+)", out)
    return Load(
        name,
        connections,
        float(number(r"requests in ([\d.]+)s")),
        int(number(r"(\d+) requests in")),
        errors + (int(non_2xx.group(1)) if non_2xx else 0),
        float(number(r"Requests/sec:\s+([\d.]+)")),
        seconds(number(r"\s50%\s+([\d.]+\w+)")),
        seconds(number(r"\s99%\s+([\d.]+\w+)")),
    )

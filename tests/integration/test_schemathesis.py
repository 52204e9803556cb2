"""schemathesis with every check but one against a real ``affirl serve`` with keys: examples,
coverage, fuzzing and stateful phases over every operation. A limit of the server's that the
document states (maxItems, from its settings) is refused with 413, which the run counts as a
rejection (schemathesis' list does not have it).

Left out, ``positive_data_acceptance``: some requests valid by the document are still refused,
by rules JSON Schema cannot state: a pair key, a metric frame or a segment naming an object id
that ``objects`` lacks; two objects with one id and different types; frame numbers that do not
increase; intent weights with another number of values than ``criteria``; a stream chunk of the
other level's kind, or an end before any frame (the stream's state decides).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from live import Server

KEY = "schemathesis-write-key"
# schemathesis' negative_data_rejection statuses, and 413 for the documented limits
REJECTED = ["400", "401", "403", "404", "405", "406", "409", "413", "415", "422", "428", "429"]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    logs = tmp_path_factory.mktemp("logs")
    with Server(tmp_path_factory.mktemp("store"), logs / "server.log", key=KEY) as live:
        live.wait_ready()
        yield live


def test_schemathesis_finds_nothing_the_document_does_not_say(server: Server, tmp_path: Path):
    config = tmp_path / "schemathesis.toml"
    statuses = ", ".join(f'"{s}"' for s in REJECTED)
    config.write_text(f"[checks.negative_data_rejection]\nexpected-statuses = [{statuses}]\n")
    st = Path(sys.executable).parent / "st"
    run = subprocess.run(
        [str(st), "--config-file", str(config), "run", f"{server.url}/openapi.json"]
        + ["--checks", "all", "--exclude-checks", "positive_data_acceptance"]
        + ["--phases", "examples,coverage,fuzzing,stateful", "--max-examples", "5"]
        + ["--header", f"X-API-Key: {KEY}", "--request-timeout", "60", "--workers", "1"]
        + ["--generation-database", "none", "--seed", "26", "--no-color"],
        cwd=tmp_path,  # its caches stay out of the repository
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]

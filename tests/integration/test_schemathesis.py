"""schemathesis with every check against a real ``affirl serve`` with keys: examples,
coverage, fuzzing and stateful phases over every operation. A limit of the server's that the
document states (maxItems, from its settings) is refused with 413, which the run counts as a
rejection (schemathesis' list does not have it).

``positive_data_acceptance`` included: a request valid by the document is accepted. The rules
JSON Schema cannot state are stated in the document beside the schemas (``x-affirl-rules``),
and the run generates data that keeps them through schemathesis' hooks
(``schemathesis_hooks.py``, one ``map_case`` hook per rule, on positive cases only):

- a demonstration's pair keys, metric frames and segments name only ids of its ``objects``
  (pair keys also joints), a pair key two different entities;
- no two objects with one id (and different types);
- frame numbers that increase; segments in order, not overlapping, within the recorded frames;
- action advice: the frame before the segment is before it, a summary summarises exactly the
  objects;
- reward advice: one intent among the demonstrations; an episode of one shape;
- intent weights with one value per criterion;
- /recognize: the query's level is one the demonstration carries (the body's is JSON Schema);
- training: a labelled demonstration carries a level asked for; learn_mln with what it needs;
- a stream chunk of its stream's kind (segments, relations or frames), naming the stream's
  objects, its segments in order, and an end only after frames or segments (the stream's
  state decides).

The stateful phase follows the links the service's ``Location`` headers give (a training
job's, a stream's): schemathesis' inference from field names also links ``POST /models`` to
``/models/{model_id}``, which is not what the 202 creates (a job, whose model exists only if it
succeeds).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from live import Server

KEY = "schemathesis-write-key"
HOOKS = Path(__file__).with_name("schemathesis_hooks.py")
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
    config.write_text(
        f"[checks.negative_data_rejection]\nexpected-statuses = [{statuses}]\n"
        '[phases.stateful.inference]\nalgorithms = ["location-headers"]\n'
    )
    st = Path(sys.executable).parent / "st"
    run = subprocess.run(
        [str(st), "--config-file", str(config), "run", f"{server.url}/openapi.json"]
        + ["--checks", "all"]
        + ["--phases", "examples,coverage,fuzzing,stateful", "--max-examples", "5"]
        + ["--header", f"X-API-Key: {KEY}", "--request-timeout", "60", "--workers", "1"]
        + ["--generation-database", "none", "--seed", "26", "--no-color"],
        cwd=tmp_path,  # its caches stay out of the repository
        env={**os.environ, "SCHEMATHESIS_HOOKS": str(HOOKS)},
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]

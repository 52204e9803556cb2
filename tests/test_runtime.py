"""What service/runtime.py does for a started service: what it loaded is frozen out of the
garbage collector's scans."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.java  # HermiT reasons the ontology


def test_a_started_service_leaves_what_it_loaded_out_of_garbage_collection(tmp_path) -> None:
    """The loaded ontology, MLNs and models are frozen (service.runtime), so the collector's
    full passes, which scanned them all in each of the slowest warm requests, skip them."""
    import subprocess
    import sys

    script = (
        "import gc, sys\n"
        "from pathlib import Path\n"
        "from service.api.backend import Backend\n"
        "from service.api.settings import Settings\n"
        "before = gc.get_freeze_count()\n"
        "backend = Backend(Settings(models=Path(sys.argv[1]), default_levels=('symbolic',)))\n"
        "backend.start(background=False)\n"
        "backend.advisor.wait(120)\n"
        "loaded = backend.advisor._require()\n"
        "tracked = {id(o) for o in gc.get_objects()}\n"
        "made_later = [object()]\n"
        "print(before, backend.advisor.status()['ready'],\n"
        "      id(loaded.ontology) in tracked, id(loaded.action_engine) in tracked,\n"
        "      any(o is made_later for o in gc.get_objects()))\n"
        "backend.close()\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout.split()
    # the Advisor's ontology and MLN engine are frozen (the collector's passes no longer see
    # them); what is made afterwards is collected as usual
    assert out == ["0", "True", "False", "False", "True"]

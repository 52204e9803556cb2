"""What the layout of ``service/api`` promises about imports: the HTTP error layer loads
neither pracmln nor owlready2, and the generated client is needed only for a remote Advisor
(and says how to install it when it is missing). Each check runs in a fresh interpreter."""

from __future__ import annotations

import subprocess
import sys


def run(script: str) -> str:
    return subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=True
    ).stdout


def test_the_error_layer_loads_neither_pracmln_nor_owlready2() -> None:
    out = run(
        "import sys\n"
        "import service.api.problems\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in "
        "('pracmln', 'owlready2')))\n"
    )
    assert out.strip() == "[]"


def test_the_exceptions_are_the_same_classes_where_they_are_raised() -> None:
    from service import errors
    from service.advisor import ontology
    from service.advisor.mln import inference

    assert inference.InferenceTimeout is errors.InferenceTimeout
    assert ontology.UnknownObjectType is errors.UnknownObjectType


def test_without_the_generated_client_only_a_remote_advisor_is_refused(tmp_path) -> None:
    out = run(
        "import sys\n"
        "sys.modules['affordance_irl_client'] = None  # as if it were not installed\n"
        "from pathlib import Path\n"
        "from service.api.app import create_app\n"
        "from service.api.settings import Settings\n"
        f"store = Path({str(tmp_path)!r})\n"
        "create_app(Settings(models=store)).openapi()  # in-process: no client needed\n"
        "try:\n"
        "    create_app(Settings(models=store, advisor_url='http://127.0.0.1:9'))\n"
        "except ModuleNotFoundError as exc:\n"
        "    print(exc)\n"
    )
    assert "affordance_irl_client" in out
    assert "pip install --no-deps ./clients/python" in out

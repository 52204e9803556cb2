"""affordance-irl: SCAE, the Advisor and the HTTP service around the ``irl`` learning core.

The common entry points are importable from here (lazily, so ``import service.x`` does not
start the ontology or MLN machinery)::

    from service import SCAE, InProcessAdvisor, Demonstration, IntentRecognizer, SAMPLE_DEMOS
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_EXPORTS = {
    "Demonstration": "service.demonstration",
    "IntentModel": "service.models",
    "InProcessAdvisor": "service.advisor.in_process",
    "IntentRecognizer": "service.recognizer",
    "SAMPLE_DEMOS": "service.data",
    "SCAE": "service.scae.engine",
    "load_demonstrations": "service.data.loaders",
    "train_model": "service.models",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'service' has no attribute {name!r}")

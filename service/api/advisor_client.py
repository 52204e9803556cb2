"""The Advisor as the service layer reaches it: the :class:`AdvisorClient` protocol and its
in-process implementation.

SCAE asks the Advisor for State and Action advice, the learner (MLIRL) for Reward advice,
the AHP ranking for Intent advice. The services reach it through :class:`AdvisorClient`,
implemented by :class:`InProcessAdvisor` (here) and by
:class:`service.api.remote_advisor.RemoteAdvisor` (another affirl service over HTTP); both
give bit-identical answers.
"""

from __future__ import annotations

import collections
import contextlib
import logging
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from irl.camdp import CAMDP
from service.advisor.advisor import Advisor
from service.api.problems import Unavailable
from service.api.settings import Settings
from service.domain import ActionAdvice, SegmentSummary, StateAdvice
from service.errors import InferenceTimeout
from service.runtime import freeze_loaded_objects
from service.scae.engine import Advice

log = logging.getLogger("affirl.backend")


class AdvisorClient(Advice, Protocol):
    """What the services need from the Advisor, wherever it runs: what SCAE asks of it
    (:class:`service.scae.engine.Advice`) and more."""

    description: str

    def start(self) -> None:
        """Begin loading (may return before the Advisor is ready)."""

    def wait(self, timeout: float | None = None) -> bool:
        """Block until loading finished (successfully or not); False on time-out."""

    def status(self) -> dict[str, Any]:
        """``{"ready": bool, ...}`` with details for /ready."""

    def state_units(self) -> dict[str, StateAdvice]: ...

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray: ...

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]: ...

    def object_types(self) -> list[str]: ...

    def object_knowledge(self, object_type: str) -> dict[str, Any]: ...

    def with_networks(self, rules_dir: Path) -> AdvisorClient:
        """This Advisor with the learned MLNs of ``rules_dir`` instead of its own (a model's),
        the same ontology and the same serialisation of the calls."""

    def close(self) -> None: ...


class FairLock:
    """A FIFO lock with a bounded wait: a long training job that asks the Advisor segment
    after segment cannot starve a request that is waiting between two of its calls."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._queue: collections.deque[object] = collections.deque()
        self._held = False

    def acquire(self, timeout: float | None) -> bool:
        ticket = object()
        with self._cond:
            self._queue.append(ticket)
            if not self._cond.wait_for(
                lambda: not self._held and self._queue[0] is ticket, timeout
            ):
                self._queue.remove(ticket)
                self._cond.notify_all()
                return False
            self._queue.popleft()
            self._held = True
            return True

    def release(self) -> None:
        with self._cond:
            self._held = False
            self._cond.notify_all()

    @contextlib.contextmanager
    def hold(self, timeout: float | None) -> Iterator[None]:
        if not self.acquire(timeout):
            raise InferenceTimeout(timeout or 0.0, "enumeration", 0, waited_for_lock=True)
        try:
            yield
        finally:
            self.release()


def knowledge_dict(knowledge: Any, properties: Sequence[str]) -> dict[str, Any]:
    return {
        "type": knowledge.type,
        "owl_class": knowledge.owl_class,
        "volume": knowledge.volume,
        "weight": knowledge.weight,
        "shape": knowledge.shape,
        "concavity": knowledge.concavity,
        "base_concavity": knowledge.base_concavity,
        "parts": dict(knowledge.parts),
        "asserted_classes": sorted(knowledge.asserted_classes),
        "inferred_classes": sorted(knowledge.inferred_classes),
        "mln_properties": list(properties),
        "affordances": sorted(knowledge.affordances),
    }


class InProcessAdvisor:
    """The Advisor in this process, loaded in the background (HermiT reasons O-PrO first).

    Neither owlready2 nor pracmln is known to be thread-safe, so every call that reaches them
    is serialised by a :class:`FairLock` whose wait is bounded by the inference time limit (a
    request that cannot get the Advisor in time answers 503, not a hang)."""

    description = "in-process"

    def __init__(
        self,
        settings: Settings,
        loader: Callable[[], Advisor] | None = None,
        lock: FairLock | None = None,
    ) -> None:
        """``lock`` serialises the calls: another Advisor's, when this one shares its
        pracmln and owlready2 (:meth:`with_networks`)."""
        self._settings = settings
        self._loader = loader or (
            lambda: Advisor.load(
                rules_dir=settings.rules_dir,
                time_limit_s=settings.inference_timeout,
                cache_size=settings.mln_cache,
            )
        )
        self._advisor: Advisor | None = None
        self._error: str | None = None
        self._done = threading.Event()
        self._started = False
        self._lock = lock or FairLock()
        self._seconds: float | None = None

    def start(self) -> None:
        if self._started:
            return
        self._started = True
        threading.Thread(target=self._load, name="affirl-advisor-load", daemon=True).start()

    def _load(self) -> None:
        began = time.perf_counter()
        try:
            self._advisor = self._loader()
            log.info("Advisor loaded in %.1f s", time.perf_counter() - began)
            freeze_loaded_objects()
        except Exception as exc:  # noqa: BLE001 - reported by /ready and every advice call
            self._error = f"{type(exc).__name__}: {exc}"
            log.error("the Advisor failed to load: %s", self._error)
        self._seconds = time.perf_counter() - began
        self._done.set()

    def wait(self, timeout: float | None = None) -> bool:
        return self._done.wait(timeout)

    def _require(self) -> Advisor:
        if self._advisor is not None:
            return self._advisor
        if self._error is not None:
            raise Unavailable(
                f"the Advisor failed to load: {self._error}",
                retry_after=60,
                title="Advisor unavailable",
            )
        raise Unavailable(
            "the Advisor is loading (HermiT reasons the ontology, pracmln "
            "parses the MLNs); retry in a few seconds",
            retry_after=3,
            title="Advisor loading",
        )

    def status(self) -> dict[str, Any]:
        advisor = self._advisor
        out: dict[str, Any] = {
            "kind": self.description,
            "ready": advisor is not None,
            "state": "ready" if advisor else "failed" if self._error else "loading",
        }
        if self._error:
            out["error"] = self._error
        if advisor is not None:
            kb = advisor.ontology
            out["ontology"] = {
                "reasoned": kb.reasoned,
                "reasoning_seconds": round(kb.reasoning_seconds, 3),
                "types": len(kb.known_types),
            }
            out["mln"] = {
                "loaded": True,
                "rules": str(self._settings.rules_dir or "mln_rules (package)"),
            }
            out["load_seconds"] = round(self._seconds or 0.0, 3)
        return out

    def state_advice(self, unit: str) -> StateAdvice:
        return self._require().state_advice(unit)

    def state_units(self) -> dict[str, StateAdvice]:
        advisor = self._require()
        return {u: advisor.state_advice(u) for u in advisor.boundaries}

    def action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        advisor = self._require()
        with self._lock.hold(self._settings.inference_timeout):
            return advisor.action_advice(objects, summary, previous_action)

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray:
        # A pure function of the CA-MDP's features (numpy only): no lock, no loaded Advisor.
        return Advisor.reward_advice(mdp, first_trajectory, unsought)

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]:
        return Advisor.intent_advice(weights, criteria).as_dict()

    def object_types(self) -> list[str]:
        return self._require().ontology.known_types

    def object_knowledge(self, object_type: str) -> dict[str, Any]:
        advisor = self._require()
        knowledge = advisor.object_knowledge(object_type)  # UnknownObjectType -> 404
        with self._lock.hold(self._settings.inference_timeout):
            properties = advisor.properties(object_type)
        return knowledge_dict(knowledge, properties)

    def object_use(self, object_type: str) -> str:
        return self._require().object_use(object_type)

    def with_networks(self, rules_dir: Path) -> InProcessAdvisor:
        base = self._require()
        settings = self._settings
        twin = InProcessAdvisor(
            settings,
            lambda: Advisor.load(
                rules_dir=rules_dir,
                time_limit_s=settings.inference_timeout,
                cache_size=settings.mln_cache,
                ontology=base.ontology,  # reasoned once, for every model
            ),
            lock=self._lock,  # pracmln and owlready2 are one resource, whatever the MLN
        )
        twin._started = True
        with self._lock.hold(None):  # pracmln parses the networks
            twin._load()
        twin._require()  # a network that does not parse is said now
        return twin

    def close(self) -> None:
        pass

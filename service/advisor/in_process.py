"""The Advisor in this process: :class:`InProcessAdvisor`, loaded in the background (HermiT
reasons O-PrO, pracmln parses the MLNs) and answering through a :class:`Reasoner` whose calls
it serialises. With :class:`service.advisor.remote.RemoteAdvisor` (another affirl service over
HTTP) it is one of the two implementations of :class:`service.domain.Advisor`; both give
bit-identical answers.
"""

from __future__ import annotations

import collections
import contextlib
import hashlib
import json
import logging
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from irl import advice
from irl.camdp import CAMDP
from service.advisor.ontology import OntologyKB
from service.advisor.reasoner import Reasoner
from service.domain import ActionAdvice, SegmentSummary, StateAdvice
from service.errors import InferenceTimeout, Unavailable
from service.runtime import freeze_loaded_objects, work_folder
from service.worlds import World, load_world

log = logging.getLogger("affirl.backend")

NETWORKS = ("action", "affordance")  # the learned MLNs an Advisor infers with


def networks_digest(networks: Mapping[str, str]) -> str:
    """A short digest of learned MLN texts (by network name)."""
    return hashlib.sha256(json.dumps(dict(networks), sort_keys=True).encode()).hexdigest()[:20]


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
    """The Advisor in this process, loaded in the background by :meth:`start`, or at once by
    :meth:`load`.

    Neither owlready2 nor pracmln is known to be thread-safe, so every call that reaches them
    is serialised by a :class:`FairLock` whose wait is bounded by the inference time limit (a
    request that cannot get the Advisor in time answers 503, not a hang)."""

    description = "in-process"

    def __init__(
        self,
        *,
        world: World | None = None,
        rules_dir: str | Path | None = None,
        time_limit_s: float = 10.0,
        cache_size: int = 4096,
        extra_owl: Sequence[str | Path] = (),
        ontology: OntologyKB | None = None,
        loader: Callable[[], Reasoner] | None = None,
        lock: FairLock | None = None,
    ) -> None:
        """The ``world``'s ontology (default: CAD-120's) and the learned MLNs of ``rules_dir``
        (default: the world's), each query within
        ``time_limit_s`` and each MLN keeping its last ``cache_size`` answers; O-PrO with
        ``extra_owl``, or ``ontology`` already reasoned. ``loader``: what loads instead (a
        test's). ``lock`` serialises the calls: another Advisor's, when this one shares its
        pracmln and owlready2 (:meth:`with_networks`)."""
        self.world = world or (ontology.world if ontology is not None else load_world())
        self._rules_dir = Path(rules_dir) if rules_dir else None
        self._time_limit_s = time_limit_s
        self._cache_size = cache_size
        self._loader = loader or (
            lambda: Reasoner.load(
                extra_owl=extra_owl,
                world=self.world,
                rules_dir=rules_dir,
                time_limit_s=time_limit_s,
                cache_size=cache_size,
                ontology=ontology,
            )
        )
        self._reasoner: Reasoner | None = None
        self._error: str | None = None
        self._done = threading.Event()
        self._started = False
        self._lock = lock or FairLock()
        self._seconds: float | None = None
        self._twins: dict[str, InProcessAdvisor] = {}  # with_networks's, by networks_digest
        self._work: Path | None = None
        self._cleanup = contextlib.ExitStack()

    @classmethod
    def load(cls, **options: Any) -> InProcessAdvisor:
        """An Advisor loaded here and now (the options of :class:`InProcessAdvisor`); what
        fails to load raises."""
        advisor = cls(**options)
        advisor._started = True
        began = time.perf_counter()
        advisor._reasoner = advisor._loader()
        advisor._seconds = time.perf_counter() - began
        advisor._done.set()
        return advisor

    @property
    def reasoner(self) -> Reasoner:
        """The loaded reasoning (503 while loading or after a failed load)."""
        return self._require()

    def start(self) -> None:
        if self._started:
            return
        self._started = True
        threading.Thread(target=self._load, name="affirl-advisor-load", daemon=True).start()

    def _load(self) -> None:
        began = time.perf_counter()
        try:
            self._reasoner = self._loader()
            log.info("Advisor loaded in %.1f s", time.perf_counter() - began)
            freeze_loaded_objects()
        except Exception as exc:  # noqa: BLE001 - reported by /ready and every advice call
            self._error = f"{type(exc).__name__}: {exc}"
            log.error("the Advisor failed to load: %s", self._error)
        self._seconds = time.perf_counter() - began
        self._done.set()

    def wait(self, timeout: float | None = None) -> bool:
        return self._done.wait(timeout)

    def _require(self) -> Reasoner:
        if self._reasoner is not None:
            return self._reasoner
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
        reasoner = self._reasoner
        out: dict[str, Any] = {
            "kind": self.description,
            "ready": reasoner is not None,
            "state": "ready" if reasoner else "failed" if self._error else "loading",
        }
        if self._error:
            out["error"] = self._error
        if reasoner is not None:
            kb = reasoner.ontology
            out["ontology"] = {
                "reasoned": kb.reasoned,
                "reasoning_seconds": round(kb.reasoning_seconds, 3),
                "types": len(kb.known_types),
            }
            out["mln"] = {
                "loaded": True,
                "rules": str(self._rules_dir or self.world.rules_dir),
            }
            out["load_seconds"] = round(self._seconds or 0.0, 3)
        return out

    def state_advice(self, unit: str) -> StateAdvice:
        return self._require().state_advice(unit)

    def state_units(self) -> dict[str, StateAdvice]:
        reasoner = self._require()
        return {u: reasoner.state_advice(u) for u in reasoner.boundaries}

    def action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        reasoner = self._require()
        with self._lock.hold(self._time_limit_s):
            return reasoner.action_advice(objects, summary, previous_action)

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray:
        # A pure function of the CA-MDP's features (numpy only): no lock, no loaded Advisor.
        return advice.reward_advice(mdp, first_trajectory, unsought)

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]:
        return advice.intent_advice(weights, criteria).as_dict()

    def object_types(self) -> list[str]:
        return self._require().ontology.known_types

    def object_knowledge(self, object_type: str) -> dict[str, Any]:
        reasoner = self._require()
        knowledge = reasoner.object_knowledge(object_type)  # UnknownObjectType -> 404
        with self._lock.hold(self._time_limit_s):
            properties = reasoner.properties(object_type)
        return knowledge_dict(knowledge, properties)

    def object_use(self, object_type: str) -> str:
        return self._require().object_use(object_type)

    def with_networks(self, networks: Mapping[str, str]) -> InProcessAdvisor:
        """This Advisor with other learned MLNs (a model's), one per distinct networks: their
        texts are written to a folder of this Advisor's (swept at the next start if the
        process is killed) and parsed once."""
        base = self._require()
        digest = networks_digest(networks)
        with self._lock.hold(None):  # pracmln parses the networks
            twin = self._twins.get(digest)
            if twin is None:
                if self._work is None:
                    self._work = self._cleanup.enter_context(work_folder())
                folder = self._work / digest
                folder.mkdir()
                for name in NETWORKS:
                    (folder / f"{name}.learned.mln").write_text(networks[name], encoding="utf-8")
                twin = InProcessAdvisor(
                    world=self.world,
                    rules_dir=folder,
                    time_limit_s=self._time_limit_s,
                    cache_size=self._cache_size,
                    ontology=base.ontology,  # reasoned once, for every model
                    lock=self._lock,  # pracmln and owlready2 are one resource, whatever the MLN
                )
                twin._started = True
                twin._load()
                twin._require()  # a network that does not parse is said now
                self._twins[digest] = twin
        return twin

    def close(self) -> None:
        self._cleanup.close()

"""The recognition backend behind the HTTP API: model store, training jobs, and the Advisor.

The design puts the Advisor at the centre: SCAE asks it for State and Action advice, the
learner (MLIRL) for Reward advice, the AHP ranking for Intent advice. The backend reaches it
through one interface, :class:`AdvisorClient`, with two implementations:

- :class:`InProcessAdvisor` wraps :class:`service.advisor.advisor.Advisor` (HermiT-reasoned
  O-PrO, pracmln). Neither owlready2 nor pracmln is known to be thread-safe, so every call
  that reaches them is serialised by a FIFO lock whose wait is bounded by the inference
  time limit (a request that cannot get the Advisor in time answers 503, not a hang);
- :class:`RemoteAdvisor` calls another affirl service's ``/advice/*`` and ``/ontology/*``
  endpoints over HTTP through the generated Python client (``clients/python/``), so the
  heavy Advisor and the learner can run as separate services.

Both give bit-identical answers: the remote form of each advice carries exactly the inputs
the in-process call gets (an SCAE segment summary, the CA-MDP features along a trajectory),
and JSON keeps every float exactly.
"""

from __future__ import annotations

import collections
import contextlib
import datetime as dt
import fcntl
import hashlib
import json
import logging
import math
import os
import queue
import re
import socket
import tempfile
import threading
import time
import uuid
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Protocol

import httpx
import numpy as np
from affordance_irl_client import Client as AdvisorServiceClient
from affordance_irl_client.api.advice import (
    action_advice_advice_action_post,
    intent_advice_advice_intent_post,
    reward_advice_advice_reward_post,
    state_advice_advice_state_get,
)
from affordance_irl_client.api.health import ready_ready_get
from affordance_irl_client.api.ontology import (
    object_knowledge_ontology_objects_object_type_get,
    object_types_ontology_objects_get,
)
from affordance_irl_client.models import (
    ActionAdviceRequest,
    ActionAdviceRequestObjects,
    Episode,
    EpisodeStep,
    IntentAdviceRequest,
    IntentAdviceRequestWeights,
    ProblemDetails,
    Ready,
    RewardAdviceRequest,
    SegmentSummaryIn,
    SegmentSummaryInObjects,
)
from affordance_irl_client.types import UNSET
from pydantic import ValidationError

from irl.camdp import CAMDP
from mln_rules import RULES_DIR
from service.advisor.advisor import Advisor
from service.advisor.mln_engine import InferenceTimeout
from service.advisor.ontology import UnknownObjectType
from service.api import schemas as s
from service.api.problems import (
    Conflict,
    InvalidInput,
    NotFound,
    PayloadTooLarge,
    Problem,
    Unavailable,
    format_loc,
    invalid_from,
    unknown,
)
from service.api.settings import Settings
from service.api.store import ModelStore, atomic_write, hold_at
from service.demonstration import Demonstration, RelationFrame
from service.domain import (
    LEVELS,
    ActionAdvice,
    ObjectSummary,
    QDCBoundaries,
    SegmentSummary,
    StateAdvice,
    SymbolicTrajectory,
)
from service.episodes import FeatureSpace, build_episodes, fit_layout
from service.models import IntentModel, ModelLevelUnavailable, eligible, train_model
from service.recognizer import IntentRecognizer
from service.runtime import freeze_loaded_objects, single_threaded_blas
from service.scae.engine import SCAE
from service.scae.qdc import abstract_frames
from service.scae.summary import RelationTracks, summarise
from service.vocabulary import ACTIONS, QDC, normalise_action

log = logging.getLogger("affirl.backend")

DEFAULT_MODEL = "default"
ADVISOR_WAIT = 300.0  # seconds training waits for the Advisor to load before giving up


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="milliseconds")


# ============================================================================================
# the Advisor interface


class AdvisorClient(Protocol):
    """What the backend needs from the Advisor, wherever it runs."""

    description: str

    def start(self) -> None:
        """Begin loading (may return before the Advisor is ready)."""

    def wait(self, timeout: float | None = None) -> bool:
        """Block until loading finished (successfully or not); False on time-out."""

    def status(self) -> dict[str, Any]:
        """``{"ready": bool, ...}`` with details for /ready."""

    def state_advice(self, unit: str) -> StateAdvice: ...

    def state_units(self) -> dict[str, StateAdvice]: ...

    def action_advice(
        self, objects: Mapping[str, str], summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice: ...

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray: ...

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]: ...

    def object_types(self) -> list[str]: ...

    def object_knowledge(self, object_type: str) -> dict[str, Any]: ...

    def object_class(self, object_type: str) -> str: ...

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
            if not self._cond.wait_for(lambda: not self._held and self._queue[0] is ticket,
                                       timeout):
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
        "type": knowledge.type, "owl_class": knowledge.owl_class, "volume": knowledge.volume,
        "weight": knowledge.weight, "shape": knowledge.shape, "concavity": knowledge.concavity,
        "base_concavity": knowledge.base_concavity, "parts": dict(knowledge.parts),
        "asserted_classes": sorted(knowledge.asserted_classes),
        "inferred_classes": sorted(knowledge.inferred_classes),
        "mln_properties": list(properties),
        "affordances": sorted(knowledge.affordances),
    }


class InProcessAdvisor:
    """The Advisor in this process, loaded in the background (HermiT takes a few seconds)."""

    description = "in-process"

    def __init__(self, settings: Settings, loader: Callable[[], Advisor] | None = None) -> None:
        self._settings = settings
        self._loader = loader or (lambda: Advisor.load(rules_dir=settings.rules_dir,
                                                       time_limit_s=settings.inference_timeout,
                                                       cache_size=settings.mln_cache))
        self._advisor: Advisor | None = None
        self._error: str | None = None
        self._done = threading.Event()
        self._started = False
        self._lock = FairLock()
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
            raise Unavailable(f"the Advisor failed to load: {self._error}", retry_after=60,
                              title="Advisor unavailable")
        raise Unavailable("the Advisor is loading (HermiT reasons the ontology, pracmln "
                          "parses the MLNs); retry in a few seconds", retry_after=3,
                          title="Advisor loading")

    def status(self) -> dict[str, Any]:
        advisor = self._advisor
        out: dict[str, Any] = {"kind": self.description, "ready": advisor is not None,
                               "state": "ready" if advisor else "failed" if self._error
                               else "loading"}
        if self._error:
            out["error"] = self._error
        if advisor is not None:
            kb = advisor.ontology
            out["ontology"] = {"reasoned": kb.reasoned,
                               "reasoning_seconds": round(kb.reasoning_seconds, 3),
                               "types": len(kb.known_types)}
            out["mln"] = {"loaded": True,
                          "rules": str(self._settings.rules_dir or "mln_rules (package)")}
            out["load_seconds"] = round(self._seconds or 0.0, 3)
        return out

    def state_advice(self, unit: str) -> StateAdvice:
        return self._require().state_advice(unit)

    def state_units(self) -> dict[str, StateAdvice]:
        advisor = self._require()
        return {u: advisor.state_advice(u) for u in advisor.boundaries}

    def action_advice(
        self, objects: Mapping[str, str], summary: SegmentSummary,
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

    def object_class(self, object_type: str) -> str:
        return self._require().object_class(object_type)

    def close(self) -> None:
        pass


class RemoteAdvisor:
    """The Advisor of another affirl service, called over HTTP through the generated OpenAPI
    client (``affordance_irl_client``, ``clients/python/``).

    Every call goes through :meth:`_call`, which turns what the other service answers into
    what the in-process Advisor would raise: no answer in time or no connection -> 503, its
    own 503 -> 503 with its Retry-After, 404 -> :class:`NotFound` (an unknown object type ->
    :class:`UnknownObjectType`), 422 -> :class:`InvalidInput`, anything else -> 502."""

    def __init__(self, url: str, *, timeout: float = 60.0, api_key: str | None = None,
                 transport: httpx.BaseTransport | None = None) -> None:
        self.url = url.rstrip("/")
        self.description = f"remote {self.url}"
        headers = {"X-API-Key": api_key} if api_key else {}
        # The last response on each thread, for an answer the generated client cannot parse
        # (say a proxy's HTML 503): its status still decides the error.
        self._last = threading.local()
        httpx_args: dict[str, Any] = {"event_hooks": {"response": [self._remember]}}
        if transport is not None:
            httpx_args["transport"] = transport
        self._client = AdvisorServiceClient(base_url=self.url, headers=headers,
                                            timeout=httpx.Timeout(timeout),
                                            httpx_args=httpx_args)
        self._timeout = timeout
        self._units: dict[str, StateAdvice] | None = None
        self._types: list[str] | None = None
        self._classes: dict[str, str] = {}

    def _remember(self, response: httpx.Response) -> None:
        self._last.response = response

    def start(self) -> None:
        pass  # nothing to load here; readiness is the remote service's

    def wait(self, timeout: float | None = None) -> bool:
        """Poll the remote service until its Advisor is loaded (or ``timeout`` passes)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            status = self.status()
            if status.get("ready") or status.get("state") == "failed":
                return True
            if deadline is not None and time.monotonic() > deadline:
                return False
            time.sleep(0.5)

    def _call(self, operation: Any, what: str, *args: Any, **kw: Any) -> Any:
        """Run one generated operation (``sync_detailed``); its parsed 200 answer, or the
        exception its problem+json answer stands for."""
        self._last.response = None
        try:
            response = operation.sync_detailed(*args, client=self._client, **kw)
        except httpx.TimeoutException:
            raise Unavailable(f"the Advisor service at {self.url} did not answer {what} "
                              f"within {self._timeout:g} s", retry_after=5,
                              title="Advisor unavailable") from None
        except httpx.HTTPError as exc:
            raise Unavailable(f"cannot reach the Advisor service at {self.url}: {exc}",
                              retry_after=5, title="Advisor unavailable") from None
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            # The body does not fit the OpenAPI contract (not JSON, not a problem document,
            # an answer of another version): judge by the status alone.
            raw: httpx.Response | None = self._last.response
            if raw is None:
                raise
            raw.read()
            if raw.status_code == 200:
                raise Problem(f"the Advisor service at {self.url} answered {what} with a body "
                              f"that does not fit its OpenAPI document: {exc!r}", status=502,
                              title="Bad gateway", slug="bad-gateway") from None
            raise self._problem(what, raw.status_code, raw.headers,
                                self._json_object(raw.content), raw.text[:500]) from None
        if response.status_code == 200:
            return response.parsed
        parsed = response.parsed  # None for a status the document does not list
        body = (parsed.to_dict() if isinstance(parsed, ProblemDetails)
                else self._json_object(response.content))
        text = response.content.decode("utf-8", errors="replace")[:500]
        raise self._problem(what, response.status_code, response.headers, body, text)

    def _problem(self, what: str, status: int, headers: Mapping[str, str],
                 problem: Mapping[str, Any], text: str) -> Problem:
        detail = str(problem.get("detail", text))
        where = f"the Advisor service at {self.url}"
        if status == 503:
            retry = headers.get("Retry-After")
            return Unavailable(f"{where}: {detail}", title="Advisor unavailable",
                               retry_after=int(retry) if retry and retry.isdigit() else 5)
        if status == 404:
            return NotFound(detail, known=problem.get("known"))
        if status == 422:
            return InvalidInput(f"{where} refused the request: {detail}",
                                errors=problem.get("errors"))
        return Problem(f"{where} answered {status} to {what}: {detail}",
                       status=502, title="Bad gateway", slug="bad-gateway")

    @staticmethod
    def _json_object(content: bytes) -> dict[str, Any]:
        try:
            body = json.loads(content)
        except ValueError:
            return {}
        return body if isinstance(body, dict) else {}

    def status(self) -> dict[str, Any]:
        try:
            response = ready_ready_get.sync_detailed(client=self._client)
            parsed = response.parsed
            if isinstance(parsed, Ready):
                checks = parsed.checks.to_dict()
            elif isinstance(parsed, ProblemDetails):  # 503 "not ready yet", with the checks
                checks = parsed.additional_properties.get("checks", {})
            else:
                checks = json.loads(response.content).get("checks", {})
            remote = checks.get("advisor", {})
        except (httpx.HTTPError, ValueError, KeyError, TypeError, AttributeError) as exc:
            return {"kind": self.description, "ready": False, "state": "unreachable",
                    "error": str(exc)}
        return {**remote, "kind": self.description, "remote_kind": remote.get("kind")}

    def state_units(self) -> dict[str, StateAdvice]:
        if self._units is None:
            data = self._call(state_advice_advice_state_get, "GET /advice/state")
            vocabulary = tuple(data.vocabulary)
            self._units = {
                unit: StateAdvice(vocabulary, QDCBoundaries(touch=b.touch, near=b.near,
                                                            medium=b.medium, unit=b.unit))
                for unit, b in data.units.additional_properties.items()
            }
        return self._units

    def state_advice(self, unit: str) -> StateAdvice:
        units = self.state_units()
        if unit not in units:
            raise ValueError(f"no QDC boundaries for unit {unit!r}; known: {sorted(units)}")
        return units[unit]

    def action_advice(
        self, objects: Mapping[str, str], summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        body = ActionAdviceRequest(
            objects=ActionAdviceRequestObjects.from_dict(dict(objects)),
            summary=SegmentSummaryIn(
                start=summary.start, end=summary.end,
                objects=SegmentSummaryInObjects.from_dict(
                    {o: vars(v) for o, v in summary.objects.items()})),
            units=UNSET,  # a summary is already abstracted
            previous_action=previous_action,
        )
        data = self._call(action_advice_advice_action_post, "POST /advice/action", body=body)
        return ActionAdvice(data.action_marginals.to_dict(), data.affordance_marginals.to_dict(),
                            data.seconds, data.cached)

    def reward_advice(
        self, mdp: CAMDP, first_trajectory: Sequence[tuple[int, int]], unsought: float = -0.5
    ) -> np.ndarray:
        names = list(mdp.feature_names)
        steps = [EpisodeStep(action=int(a), features=mdp.features[int(st)].tolist())
                 for st, a in first_trajectory]
        if not steps:
            return np.zeros(len(names))
        body = RewardAdviceRequest(episode=Episode(feature_names=names, steps=steps),
                                   unsought=unsought)
        data = self._call(reward_advice_advice_reward_post, "POST /advice/reward", body=body)
        return np.array([data.weights[n] for n in names], dtype=float)

    def intent_advice(
        self, weights: Mapping[str, np.ndarray], criteria: Sequence[str]
    ) -> dict[str, Any]:
        body = IntentAdviceRequest(
            criteria=list(criteria),
            weights=IntentAdviceRequestWeights.from_dict(
                {i: np.asarray(w, dtype=float).tolist() for i, w in weights.items()}),
        )
        return self._call(intent_advice_advice_intent_post, "POST /advice/intent",
                          body=body).to_dict()

    def object_types(self) -> list[str]:
        if self._types is None:
            data = self._call(object_types_ontology_objects_get, "GET /ontology/objects")
            self._types = list(data.types)
        return self._types

    def object_knowledge(self, object_type: str) -> dict[str, Any]:
        try:
            data = self._call(object_knowledge_ontology_objects_object_type_get,
                              f"GET /ontology/objects/{object_type}", object_type)
        except NotFound as exc:
            raise UnknownObjectType(object_type, exc.extensions.get("known") or []) from None
        return data.to_dict()

    def object_class(self, object_type: str) -> str:
        # the ontology is fixed for the Advisor service's lifetime: ask once per type
        if object_type not in self._classes:
            self._classes[object_type] = self.object_knowledge(object_type)["owl_class"]
        return self._classes[object_type]

    def close(self) -> None:
        self._client.get_httpx_client().close()


# ============================================================================================
# recognizers that ask the backend's Advisor


# ============================================================================================
# training jobs


ACTIVE = ("queued", "running")


@dataclass
class Job:
    id: str
    model: str
    state: str = "queued"
    progress: list[str] = field(default_factory=list)
    created: str = field(default_factory=_now)
    started: str | None = None
    finished: str | None = None
    error: dict[str, Any] | None = None
    result: dict[str, Any] | None = None
    instance: str = ""  # the server instance that runs it (see Instances)
    kind: str = "train"

    def out(self) -> s.JobOut:
        return s.JobOut(id=self.id, kind="train", model=self.model, state=self.state,
                        progress=list(self.progress), created=self.created,
                        started=self.started, finished=self.finished, error=self.error,
                        result=self.result)


_INSTANCE_FILE = re.compile(r"^[0-9a-f]{32}\.json$")


class Instances:
    """The server instances (worker processes) that own job records, and which are alive.

    A PID cannot tell: in a container the server is PID 1 after every restart, so a dead
    server's jobs would look owned by the live one. Each instance takes a random id at start
    and holds an exclusive ``flock`` on ``<jobs>/instances/<id>.json`` (which records its start
    time, PID and host) for as long as its process lives. The kernel drops the lock when the
    process ends, however it ends (SIGKILL and the OOM killer included), so an instance is
    alive exactly while its file is locked; a shared, non-blocking ``flock`` tests that
    without disturbing other testers. The store already depends on ``flock`` for its writes.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder / "instances"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.id = uuid.uuid4().hex
        self.started = _now()
        self._dead: set[str] = set()  # an instance that died stays dead: no need to look again
        self._clean()
        self._handle = self._register()

    def _register(self) -> Any:
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".part", dir=self.folder)
        handle = os.fdopen(fd, "wb")
        # Locked before it has its name, so no one ever finds the file of a live instance
        # unlocked (and removes it as a dead one's).
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        handle.write(json.dumps({"instance": self.id, "started": self.started,
                                 "pid": os.getpid(), "host": socket.gethostname()}).encode())
        handle.flush()
        os.replace(tmp, self.folder / f"{self.id}.json")
        return handle  # kept open (and locked) until the process ends

    def alive(self, instance: str) -> bool:
        if instance == self.id:
            return True
        if instance in self._dead or not _INSTANCE_FILE.match(f"{instance}.json"):
            return False  # "" in records of servers from before instance ids: not alive
        if self._locked(self.folder / f"{instance}.json"):
            return True
        self._dead.add(instance)
        return False

    @staticmethod
    def _locked(path: Path) -> bool:
        """Whether a live process holds ``path``'s exclusive lock (False when it is gone)."""
        try:
            with open(path, "rb") as handle:
                try:
                    fcntl.flock(handle.fileno(), fcntl.LOCK_SH | fcntl.LOCK_NB)
                except BlockingIOError:
                    return True
        except FileNotFoundError:
            pass
        return False

    def _clean(self) -> None:
        """Remove the files of dead instances (and those of any that died registering)."""
        for path in self.folder.iterdir():
            with contextlib.suppress(FileNotFoundError):
                # A temporary file is unlocked for a moment while its instance registers.
                if path.name.startswith(".tmp-") and time.time() - path.stat().st_mtime < 60:
                    continue
                if not self._locked(path):
                    self._dead.add(path.stem)
                    path.unlink()


class JobManager:
    """Training jobs run one at a time in a worker thread; their records are also written
    to ``<store>/jobs/`` so any worker process can answer ``GET /jobs/{id}``, and each names
    the instance running it so that a job whose server died is reported interrupted."""

    KEEP = 200  # job records kept on disk

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.folder.mkdir(parents=True, exist_ok=True)
        self.instances = Instances(folder)
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        # One daemon thread, not a ThreadPoolExecutor: the interpreter joins an executor's
        # threads at exit, so a stopping server would wait for a training to finish. Killing
        # a training is safe, since nothing is stored until it has succeeded.
        self._queue: queue.Queue[tuple[Job, Callable, Callable[[], None]] | None] = \
            queue.Queue()
        self._worker = threading.Thread(target=self._serve, name="affirl-train", daemon=True)
        self._worker.start()
        self._prune()

    def submit(self, model_id: str, work: Callable[[Job], dict[str, Any]],
               done: Callable[[], None] = lambda: None) -> Job:
        """Queue ``work``; ``done`` is called when the job has ended, however it ended."""
        job = Job(uuid.uuid4().hex, model_id, instance=self.instances.id)
        with self._lock:
            self._jobs[job.id] = job
        self._save(job)
        self._queue.put((job, work, done))
        return job

    def _serve(self) -> None:
        while (item := self._queue.get()) is not None:
            job, work, done = item
            try:
                self._run(job, work)
            finally:
                done()

    def active(self, model_id: str) -> Job | None:
        """The queued or running job that will store ``model_id``: one of this process's, or
        one of another live instance sharing the store (read from its record)."""
        with self._lock:
            mine = next((j for j in self._jobs.values()
                         if j.model == model_id and j.state in ACTIVE), None)
        if mine is not None:
            return mine
        for path in self.folder.glob("*.json"):
            job = self._record(path.stem)
            if (job is not None and job.instance != self.instances.id
                    and job.model == model_id and job.state in ACTIVE):
                return job
        return None

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            job = self._jobs.get(job_id)
        if job is not None:
            return job
        if not (len(job_id) == 32 and all(c in "0123456789abcdef" for c in job_id)):
            return None
        return self._record(job_id)

    def _record(self, job_id: str) -> Job | None:
        """A job as its record on disk has it; one left queued or running by an instance
        that is no longer alive is reported interrupted."""
        try:
            data = json.loads((self.folder / f"{job_id}.json").read_bytes())
            # Records of servers from before instance ids carry a PID instead.
            job = Job(**{k: v for k, v in data.items() if k in Job.__dataclass_fields__})
        except (OSError, ValueError, TypeError):
            return None
        if job.state in ACTIVE and not self.instances.alive(job.instance):
            job.state, job.finished = "failed", job.finished or _now()
            job.error = {"type": "about:blank", "title": "Job interrupted", "status": 500,
                         "detail": "the server process running this job stopped before it "
                                   "finished; nothing was stored"}
        return job

    def ids(self) -> list[str]:
        with self._lock:
            return list(self._jobs)

    def _run(self, job: Job, work: Callable[[Job], dict[str, Any]]) -> None:
        job.state, job.started = "running", _now()
        self._save(job)
        hold_at("job.start")  # tests hold a running job here (AFFIRL_FAILPOINT)
        try:
            job.result = work(job)
            job.state = "succeeded"
        except Problem as exc:
            job.state = "failed"
            job.error = {"type": f"https://affordance-irl.org/problems/{exc.slug}",
                         "title": exc.title, "status": exc.status, "detail": exc.detail,
                         **{k: v for k, v in exc.extensions.items() if v is not None}}
        except (ValueError, UnknownObjectType, InferenceTimeout) as exc:
            job.state = "failed"
            status = 503 if isinstance(exc, InferenceTimeout) else 422
            job.error = {"type": "about:blank", "title": "Training failed", "status": status,
                         "detail": str(exc)}
        except Exception as exc:  # noqa: BLE001 - a job must end in a state, never vanish
            log.exception("training job %s failed", job.id)
            job.state = "failed"
            job.error = {"type": "about:blank", "title": "Training failed", "status": 500,
                         "detail": f"{type(exc).__name__}: {exc}"}
        job.finished = _now()
        self._save(job)

    def report(self, job: Job, message: str) -> None:
        job.progress.append(message)
        self._save(job)

    def _save(self, job: Job) -> None:
        data = {k: getattr(job, k) for k in Job.__dataclass_fields__}
        try:
            atomic_write(self.folder / f"{job.id}.json", json.dumps(data).encode("utf-8"))
        except OSError as exc:  # the record on disk is a convenience for other workers
            log.warning("cannot write job record %s: %s", job.id, exc)

    def _prune(self) -> None:
        records = sorted(self.folder.glob("*.json"), key=lambda p: p.stat().st_mtime)
        for path in records[: max(0, len(records) - self.KEEP)]:
            with contextlib.suppress(OSError):
                path.unlink()

    def close(self) -> None:
        self._queue.put(None)


# ============================================================================================
# the backend


@dataclass
class DefaultState:
    state: str = "pending"  # pending | training | ready | failed | disabled
    detail: str = ""
    progress: list[str] = field(default_factory=list)


class Backend:
    """Everything behind the routes. ``start`` opens the store and, in the background, loads
    the Advisor and makes sure the default model exists; nothing happens at construction, so
    building the app (e.g. for ``affirl openapi``) is free."""

    def __init__(self, settings: Settings, advisor: AdvisorClient | None = None) -> None:
        self.settings = settings
        if advisor is None:
            key = settings.advisor_key.get_secret_value() if settings.advisor_key else None
            advisor = (RemoteAdvisor(settings.advisor_url, timeout=settings.advisor_timeout,
                                     api_key=key)
                       if settings.advisor_url else InProcessAdvisor(settings))
        self.advisor: AdvisorClient = advisor
        self.scae = SCAE(advisor)  # type: ignore[arg-type]  # duck-typed Advisor
        self._store: ModelStore | None = None
        self._jobs: JobManager | None = None
        self.default = DefaultState("disabled" if not settings.default_levels else "pending")
        self._plot_lock = threading.Lock()
        self._plots: collections.OrderedDict[tuple[str, str], bytes] = \
            collections.OrderedDict()
        self._ready_thread: threading.Thread | None = None

    # -- lifecycle --------------------------------------------------------------------------
    def start(self, *, background: bool = True) -> None:
        """Open the store; load the Advisor and the default model (in a thread, or here)."""
        single_threaded_blas()
        self._store = ModelStore(self.settings.models, self._load_model)
        self._jobs = JobManager(self.settings.models / "jobs")
        self.advisor.start()
        if background:
            self._ready_thread = threading.Thread(target=self._prepare, daemon=True,
                                                  name="affirl-default-model")
            self._ready_thread.start()
        else:
            self._prepare()

    def close(self) -> None:
        if self._jobs is not None:
            self._jobs.close()
        self.advisor.close()

    @property
    def store(self) -> ModelStore:
        if self._store is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._store

    @property
    def jobs(self) -> JobManager:
        if self._jobs is None:
            raise Unavailable("the service is starting", retry_after=1)
        return self._jobs

    def _load_model(self, data: dict) -> IntentModel:
        model = IntentModel.from_dict(data)
        for recognizer in model.recognizers.values():
            recognizer.reward_advisor = self.advisor
        return model

    def _recognizer_factory(self, method: str, contact_events: bool = True
                            ) -> Callable[[], IntentRecognizer]:
        features = FeatureSpace() if contact_events else FeatureSpace(events=())
        return lambda: IntentRecognizer(method=method, features=features,
                                        reward_advisor=self.advisor)

    # -- the default model ------------------------------------------------------------------
    def _prepare(self) -> None:
        levels = self.settings.default_levels
        if not levels:
            return
        try:
            self._ensure_default(levels)
        except Exception as exc:  # noqa: BLE001 - reported by /ready and /recognize
            log.exception("the default model could not be prepared")
            self.default.state, self.default.detail = "failed", f"{type(exc).__name__}: {exc}"
        freeze_loaded_objects()

    def _ensure_default(self, levels: Sequence[str]) -> None:
        from service.data import SAMPLE_DEMOS
        from service.data.loaders import load_demonstrations

        demos = load_demonstrations(SAMPLE_DEMOS).demonstrations
        wanted = [lv for lv in levels if any(eligible(d, lv) for d in demos)]
        # Every worker process runs this; the flock makes one train while the others wait
        # and then find the model in the store.
        with open(self.settings.models / ".default.lock", "a+b") as lock:
            fcntl.flock(lock.fileno(), fcntl.LOCK_EX)
            # the Advisor gives the O-PrO classes at every level, and the Action advice below
            # the symbolic one; without it the symbolic level learns by key and other objects
            self.advisor.wait(ADVISOR_WAIT)
            advised = bool(self.advisor.status().get("ready"))
            if not advised:
                dropped = [lv for lv in wanted if lv != "symbolic"]
                wanted = [lv for lv in wanted if lv == "symbolic"]
                self.default.detail = (f"levels {dropped} left out, the symbolic level has no "
                                       "O-PrO classes: the Advisor is not available")
            stored = self.store.get(DEFAULT_MODEL)
            if (stored is not None and set(wanted) <= set(stored.recognizers)
                    and stored.training.get("fingerprint") == self._fingerprint(
                        stored.recognizers)):
                self.default.state = "ready"
                return
            self.default.state = "training"
            self.default.progress.append(f"training the default model ({', '.join(wanted)}) "
                                         f"from {len(demos)} sample demonstrations")
            model = train_model(
                demos, self.advisor if advised else None,  # type: ignore[arg-type]
                model_id=DEFAULT_MODEL, levels=wanted,
                description="trained from the bundled CAD-120 sample (Subjects 1 and 3)",
                recognizer=self._recognizer_factory("ahp"),
                progress=self.default.progress.append,
            )
            model.training["fingerprint"] = self._fingerprint(model.recognizers)
            self.store.save(model)
            self.default.state = "ready"

    def _fingerprint(self, levels: Iterable[str]) -> str:
        """What the default model was trained with beyond the (fixed) sample: the reward
        feature space and, when a level below the symbolic one is there, the learned MLNs.
        When one changes, the next start retrains the default model instead of serving a
        stale one; so does a change of what a recognizer learns (the salt's version: v2
        learns the key objects, v3 the scene and from labels where relations are missing)."""
        digest = hashlib.sha256(b"default-model/v3")
        digest.update(repr(FeatureSpace()).encode())
        if any(lv != "symbolic" for lv in levels) and isinstance(self.advisor,
                                                                   InProcessAdvisor):
            rules = self.settings.rules_dir or RULES_DIR
            for name in ("action", "affordance"):
                with contextlib.suppress(OSError):
                    digest.update((rules / f"{name}.learned.mln").read_bytes())
        return digest.hexdigest()[:16]

    # -- readiness --------------------------------------------------------------------------
    def readiness(self) -> s.Ready:
        advisor = self.advisor.status()
        default: dict[str, Any] = {"state": self.default.state}
        if self.default.detail:
            default["detail"] = self.default.detail
        if self.default.progress:
            default["progress"] = self.default.progress[-1]
        if self._store is not None and self.default.state != "disabled":
            present = self._store.get(DEFAULT_MODEL)
            default["present"] = present is not None
            if present is not None:
                default["levels"] = sorted(present.recognizers)
                if self.default.state in ("pending", "training"):
                    default["state"] = "ready"  # another worker stored it
        default_ok = default["state"] in ("ready", "disabled")
        ready = bool(advisor.get("ready")) and default_ok
        return s.Ready(ready=ready, checks={"advisor": advisor, "default_model": default})

    # -- models -----------------------------------------------------------------------------
    def model(self, model_id: str | None, field: str | None = None) -> IntentModel:
        model_id = model_id or DEFAULT_MODEL
        found = self.store.get(model_id)
        if found is not None:
            return found
        if model_id == DEFAULT_MODEL and self.default.state in ("pending", "training"):
            raise Unavailable("the default model is being trained from the bundled sample "
                              "(first start only); see /ready", retry_after=10,
                              title="Default model not ready")
        if model_id == DEFAULT_MODEL and self.default.state == "failed":
            raise Unavailable(f"the default model could not be prepared: "
                              f"{self.default.detail}", retry_after=60,
                              title="Default model unavailable")
        refused = self.store.error(model_id)
        if refused:
            raise NotFound(f"model {model_id!r} is stored but refused: {refused}",
                           known=self.store.ids())
        job = self.jobs.active(model_id)
        if job is not None:
            raise NotFound(f"model {model_id!r} is still being trained (job {job.id}; poll "
                           f"/jobs/{job.id})", known=self.store.ids())
        raise unknown("model", model_id, self.store.ids(), field)

    def list_models(self) -> s.ModelList:
        out = []
        for item in self.store.listing():
            stored = s.StoredInfo(**item.entry.as_dict())
            m = item.model
            if m is None:
                out.append(s.ModelSummary(id=item.id, available=False, error=item.error,
                                          stored=stored))
            else:
                out.append(s.ModelSummary(id=m.id, available=True, description=m.description,
                                          created=m.created, intents=m.intents,
                                          levels=sorted(m.recognizers), stored=stored))
        return s.ModelList(models=out, default=DEFAULT_MODEL)

    def model_detail(self, model_id: str) -> s.ModelDetail:
        m = self.model(model_id)
        entry = next((i.entry for i in self.store.listing() if i.id == model_id), None)
        levels = {}
        for lv, rec in m.recognizers.items():
            names = list(rec.feature_names_)
            levels[lv] = s.LevelDetail(
                method=rec.method, beta=rec.beta, gamma=rec.gamma, feature_names=names,
                weights={i: dict(zip(names, w.tolist(), strict=True))
                         for i, w in rec.weights_.items()},
                training=_plain(rec.training_summary_),
            )
        return s.ModelDetail(id=m.id, description=m.description, created=m.created,
                             intents=m.intents, levels=levels, training=_plain(m.training),
                             stored=s.StoredInfo(**entry.as_dict()) if entry else None)

    def reward_png(self, model_id: str, level: str | None) -> bytes:
        m = self.model(model_id)
        level = level or next(lv for lv in LEVELS if lv in m.recognizers)
        if level not in m.recognizers:
            raise unknown("level of model " + repr(model_id), level, m.recognizers, "level")
        rec = m.recognizers[level]
        key = (f"{m.id}@{m.created}", level)
        with self._plot_lock:  # matplotlib's pyplot state is not thread-safe
            if key in self._plots:
                return self._plots[key]
            from service.plots import reward_weights

            names = list(rec.feature_names_)
            weights = {i: dict(zip(names, w.tolist(), strict=True))
                       for i, w in rec.weights_.items()}
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "reward.png"
                reward_weights(weights, path, f"Reward weights of model {m.id} ({level})")
                png = path.read_bytes()
            self._plots[key] = png
            while len(self._plots) > 32:
                self._plots.popitem(last=False)
            return png

    def delete_model(self, model_id: str) -> None:
        """Delete a stored model, or refuse (409) while a training job will store it: a
        delete that a finishing job undid would be a 204 that did not happen."""
        if model_id == DEFAULT_MODEL:
            raise Conflict("the default model cannot be deleted: the service rebuilds it from "
                           "the bundled sample and serves it when no model is named")

        def no_job_will_store_it() -> None:
            job = self.jobs.active(model_id)
            if job is not None:
                raise Conflict(f"model {model_id!r} is being trained by job {job.id} "
                               f"({job.state}), which will store it when it succeeds; delete "
                               f"it after the job has ended (poll /jobs/{job.id})",
                               job=job.id, job_state=job.state)

        if not self.store.delete(model_id, check=no_job_will_store_it):
            raise unknown("model", model_id, self.store.ids())

    def submit_training(self, req: s.TrainRequest,
                        done: Callable[[], None] = lambda: None) -> Job:
        """Queue a training job; ``done`` is called when it has ended (the request's
        admission is held until then, since the job holds its demonstrations)."""
        if req.id == DEFAULT_MODEL:
            raise Conflict("the id 'default' is reserved for the model trained from the bundled "
                           "sample; choose another id")
        if self.store.get(req.id) is not None and not req.replace:
            raise Conflict(f"model {req.id!r} already exists; send \"replace\": true to "
                           "replace it, or DELETE /models/{id} first")
        busy = self.jobs.active(req.id)
        if busy is not None:
            raise Conflict(f"model {req.id!r} is already being trained by job {busy.id}")
        for i, demo in enumerate(req.demonstrations):
            self.check_limits(demo, f"demonstrations[{i}]")
        levels = list(req.levels) if req.levels else list(LEVELS)
        usable = {lv: [d for d in req.demonstrations if eligible(d, lv)] for lv in levels}
        usable = {lv: ds for lv, ds in usable.items() if ds}
        if not usable:
            raise InvalidInput(
                f"nothing to train at {', '.join(levels)}: the demonstrations need intent "
                "labels and segments (symbolic), relations (qualitative) or frames (metric)")
        # the Advisor gives the objects' O-PrO classes at every level
        self._check_advisor_up()
        for i, demo in enumerate(req.demonstrations):
            if any(eligible(demo, lv) for lv in usable):
                self.check_object_types(demo, f"demonstrations[{i}]")

        def work(job: Job) -> dict[str, Any]:
            self.advisor.wait(ADVISOR_WAIT)
            model = train_model(
                req.demonstrations, self.advisor,  # type: ignore[arg-type]
                model_id=req.id, levels=list(usable), description=req.description,
                recognizer=self._recognizer_factory(req.method, req.contact_events),
                progress=lambda message: self.jobs.report(job, message),
            )
            entry = self.store.save(model)
            self.jobs.report(job, f"stored as {entry.file}")
            return {"model": model.id, "levels": sorted(model.recognizers),
                    "intents": model.intents, "href": f"/models/{model.id}"}

        return self.jobs.submit(req.id, work, done)

    def job(self, job_id: str) -> Job:
        job = self.jobs.get(job_id)
        if job is None:
            raise NotFound(f"unknown job {job_id!r} (jobs are kept for the {JobManager.KEEP} "
                           "most recent trainings)")
        return job

    # -- checks -----------------------------------------------------------------------------
    def check_limits(self, demo: Demonstration, where: str) -> None:
        """413 for a demonstration over the frame or object limits."""
        self._check_count(len(demo.objects), self.settings.max_objects, f"{where}.objects",
                          "objects", "AFFIRL_MAX_OBJECTS")
        for part in ("frames", "relations", "segments"):
            items = getattr(demo, part) or []
            self._check_count(len(items), self.settings.max_frames, f"{where}.{part}", part,
                              "AFFIRL_MAX_FRAMES")

    @staticmethod
    def _check_count(n: int, limit: int, field: str, what: str, variable: str) -> None:
        if n > limit:
            raise PayloadTooLarge(f"{field} has {n} {what}; the limit is {limit} ({variable})",
                                  limit=limit, size=n, field=field)

    def check_object_types(self, demo: Demonstration, where: str) -> None:
        self.check_types(demo.object_types, [f"{where}.objects[{i}].type"
                                             for i in range(len(demo.objects))])

    def check_types(self, objects: Mapping[str, str], fields: Sequence[str]) -> None:
        """404 naming the known types for an object type the ontology does not describe."""
        known = self.advisor.object_types()
        for (_, kind), where in zip(objects.items(), fields, strict=True):
            if kind not in known:
                raise unknown("object type", kind, known, where)

    def _check_advisor_up(self) -> None:
        status = self.advisor.status()
        if status.get("state") == "failed":
            raise Unavailable(f"the Advisor is not available: {status.get('error')}",
                              retry_after=60, title="Advisor unavailable")

    # -- /recognize -------------------------------------------------------------------------
    def recognize(self, req: s.RecognizeRequest) -> s.RecognizeResponse:
        began = time.perf_counter()
        demo = req.demonstration
        self.check_limits(demo, "demonstration")
        model = self.model(req.model, "model")
        requested = req.level or self._default_level(model, demo)
        self.check_object_types(demo, "demonstration")  # the features are by O-PrO class
        level, model_level = model.level_for(demo, requested)
        # The intent label is never seen; below the symbolic level no label is, either.
        seen = (demo.model_copy(update={"intent": None}) if level == "symbolic"
                else demo.without_labels())
        trajectory = self.scae.trajectory(seen, level)  # type: ignore[arg-type]
        abstracted = time.perf_counter()
        recognition = model.recognizers[model_level].rank(trajectory, req.method)
        ranked = time.perf_counter()
        ranking = recognition.ranking
        return s.RecognizeResponse(
            demonstration_id=demo.id, model=model.id, method=ranking.method, level=level,
            model_level=model_level, intent=recognition.intent, best=list(ranking.best),
            decided=len(ranking.best) == 1, ranking=_ranked(ranking.ranked, ranking.ties),
            ties=[list(t) for t in ranking.ties],
            drivers=[s.Driver(feature=f, affordance=FeatureSpace().affordance_of(f),
                              contribution=c) for f, c in ranking.drivers],
            key_object=recognition.key_object, reward_weights=recognition.reward_weights,
            trajectory=trajectory_out(trajectory), details=_plain(ranking.details),
            labelled_intent=demo.intent, warnings=[str(r) for r in demo.repairs],
            timing=s.Timing(total_ms=_ms(ranked - began), abstraction_ms=_ms(abstracted - began),
                            ranking_ms=_ms(ranked - abstracted)),
        )

    @staticmethod
    def _default_level(model: IntentModel, demo: Demonstration) -> str:
        """The most abstract level the demonstration carries that the model can recognise
        (a model trained on relations only still serves a demonstration with labels too)."""
        for level in LEVELS:
            if level in demo.levels:
                try:
                    model.level_for(demo, level)
                except ModelLevelUnavailable:
                    continue
                return level
        return SCAE.best_level(demo)  # level_for then says what the model lacks

    # -- /advice ----------------------------------------------------------------------------
    def _advice_demo(self, objects: Mapping[str, str], **parts: Any) -> Demonstration:
        """The request's objects and frames as a demonstration, for its consistency checks
        (pair entities, increasing frame numbers, object ids)."""
        self._check_count(len(objects), self.settings.max_objects, "objects", "objects",
                          "AFFIRL_MAX_OBJECTS")
        for part, items in parts.items():
            if isinstance(items, list):
                self._check_count(len(items), self.settings.max_frames, part, part,
                                  "AFFIRL_MAX_FRAMES")
        try:
            return Demonstration(id="advice", objects=[{"id": o, "type": t}
                                                       for o, t in objects.items()], **parts)
        except ValidationError as exc:
            raise invalid_from(exc) from None

    def action_advice(self, req: s.ActionAdviceRequest) -> s.ActionAdviceResponse:
        previous = req.previous_action
        if previous is not None:
            previous = normalise_action(previous)
            if previous not in ACTIONS:
                raise InvalidInput(f"previous_action: unknown action {previous!r}; expected "
                                   f"one of {', '.join(ACTIONS)}")
        objects = dict(req.objects)
        if req.summary is not None:
            self._check_count(len(objects), self.settings.max_objects, "objects", "objects",
                              "AFFIRL_MAX_OBJECTS")
            if set(req.summary.objects) != set(objects):
                raise InvalidInput("summary.objects must summarise exactly the objects "
                                   f"({', '.join(objects)})")
            if req.summary.end < req.summary.start:
                raise InvalidInput("summary: end is before start")
            summary = SegmentSummary(req.summary.start, req.summary.end, {
                o: ObjectSummary(**req.summary.objects[o].model_dump()) for o in objects})
        else:
            if req.relations is not None:
                demo = self._advice_demo(objects, relations=list(req.relations))
                relations: list[RelationFrame] = list(demo.relations or [])
            else:
                demo = self._advice_demo(objects, frames=list(req.frames or []),
                                         units=req.units)
                boundaries = self.advisor.state_advice(req.units).boundaries
                relations = abstract_frames(demo.frames or [], demo.object_ids, boundaries)
            summary = summarise(RelationTracks.from_relations(relations, list(objects)))
        self.check_types(objects, [format_loc(("objects", o)) for o in objects])
        advice = self.advisor.action_advice(objects, summary, previous)
        return s.ActionAdviceResponse(
            action=advice.action, action_marginals=advice.action_marginals,
            affordances=advice.activated(), affordance_marginals=advice.affordance_marginals,
            segment={"start": summary.start, "end": summary.end},
            summary={o: vars(v) for o, v in summary.objects.items()},
            seconds=advice.seconds, cached=advice.cached,
        )

    def state_advice(self) -> s.StateAdviceResponse:
        units = self.advisor.state_units()
        vocabulary = list(next(iter(units.values())).vocabulary) if units else list(QDC)
        return s.StateAdviceResponse(vocabulary=vocabulary, units={
            u: s.Boundaries(**a.boundaries.as_dict()) for u, a in units.items()})

    def state(self, req: s.StateRequest) -> s.StateResponse:
        demo = self._advice_demo(dict(req.objects), frames=list(req.frames), units=req.units)
        boundaries = self.advisor.state_advice(req.units).boundaries
        relations = abstract_frames(demo.frames or [], demo.object_ids, boundaries)
        spans = SCAE(min_duration=req.min_duration).segment(demo, relations)
        return s.StateResponse(units=req.units, boundaries=s.Boundaries(**boundaries.as_dict()),
                               relations=relations,
                               segments=[s.Span(start=a, end=b) for a, b in spans])

    def reward_advice(self, req: s.RewardAdviceRequest) -> s.RewardAdviceResponse:
        if req.episode is not None:
            return self._reward_from_episode(req.episode, req.unsought)
        demos = list(req.demonstrations or [])
        intents = sorted({d.intent for d in demos if d.intent})
        if len(intents) > 1:
            raise InvalidInput(f"the reward advice is for demonstrations of one intent; these "
                               f"are labelled {', '.join(intents)}")
        trajectories: list[SymbolicTrajectory] = []
        for i, demo in enumerate(demos):
            where = f"demonstrations[{i}]"
            self.check_limits(demo, where)
            level = req.level or SCAE.best_level(demo)
            if level != "symbolic":
                self.check_object_types(demo, where)
                demo = demo.without_labels()
            trajectories.append(self.scae.trajectory(demo, level))  # type: ignore[arg-type]
        space, keys = fit_layout(trajectories, FeatureSpace())
        episodes = build_episodes(trajectories, space, keys=keys)
        walks = [d for d in episodes.demos if d]
        if not walks:
            raise InvalidInput("no demonstration gave a trajectory with steps")
        w0 = self.advisor.reward_advice(episodes.mdp, walks[0], req.unsought)
        return s.RewardAdviceResponse(weights=dict(zip(space.names, w0.tolist(), strict=True)),
                                      demonstrations=len(demos), steps=len(walks[0]))

    def _reward_from_episode(self, episode: s.Episode, unsought: float) -> s.RewardAdviceResponse:
        n_features = len(episode.feature_names)
        if len(set(episode.feature_names)) != n_features:
            raise InvalidInput("episode.feature_names has duplicates")
        self._check_count(len(episode.steps), self.settings.max_frames, "episode.steps",
                          "steps", "AFFIRL_MAX_FRAMES")
        n_actions = len(episode.steps[0].features)
        for t, step in enumerate(episode.steps):
            if len(step.features) != n_actions:
                raise InvalidInput(f"episode.steps[{t}].features has {len(step.features)} "
                                   f"actions; steps[0] has {n_actions}")
            if step.action >= n_actions:
                raise InvalidInput(f"episode.steps[{t}].action {step.action} is not one of "
                                   f"the {n_actions} actions")
            bad = next((a for a, row in enumerate(step.features) if len(row) != n_features),
                       None)
            if bad is not None:
                raise InvalidInput(f"episode.steps[{t}].features[{bad}] does not have one value "
                                   f"per feature ({n_features})")
        # The steps' states, each once per step, form a CA-MDP just large enough for the
        # advice, which reads only the features of the trajectory's states.
        features = np.array([step.features for step in episode.steps], dtype=float)
        mdp = SimpleNamespace(features=features)
        walk = [(t, step.action) for t, step in enumerate(episode.steps)]
        w0 = self.advisor.reward_advice(mdp, walk, unsought)  # type: ignore[arg-type]
        return s.RewardAdviceResponse(
            weights=dict(zip(episode.feature_names, w0.tolist(), strict=True)),
            demonstrations=1, steps=len(walk))

    def intent_advice_for(self, model_id: str, level: str | None) -> s.IntentAdviceResponse:
        m = self.model(model_id, "model")
        if level is not None and level not in m.recognizers:
            raise unknown(f"level of model {m.id!r}", level, m.recognizers, "level")
        levels = [level] if level else [lv for lv in LEVELS if lv in m.recognizers]
        out = {lv: s.IntentAdviceOut(**self.advisor.intent_advice(
            m.recognizers[lv].weights_, m.recognizers[lv].feature_names_)) for lv in levels}
        return s.IntentAdviceResponse(model=m.id, levels=out)

    def intent_advice(self, req: s.IntentAdviceRequest) -> s.IntentAdviceOut:
        if len(set(req.criteria)) != len(req.criteria):
            raise InvalidInput("criteria has duplicates")
        weights = {i: np.asarray(w, dtype=float) for i, w in req.weights.items()}
        return s.IntentAdviceOut(**self.advisor.intent_advice(weights, req.criteria))

    # -- /ontology --------------------------------------------------------------------------
    def object_types(self) -> s.ObjectTypes:
        status = self.advisor.status()
        reasoned = bool(status.get("ontology", {}).get("reasoned", status.get("ready")))
        return s.ObjectTypes(types=self.advisor.object_types(), reasoned=reasoned)

    def object_knowledge(self, object_type: str) -> s.ObjectKnowledgeOut:
        return s.ObjectKnowledgeOut(**self.advisor.object_knowledge(object_type))


# ============================================================================================
# helpers


def _ms(seconds: float) -> float:
    return round(seconds * 1000.0, 3)


def _ranked(ranked: Sequence[tuple[str, float]], ties: Sequence[Sequence[str]]) -> list:
    """Competition ranking: intents tied with an earlier one share its rank."""
    group_of = {i: g for g in ties for i in g}
    out, rank_of = [], {}
    for position, (intent, score) in enumerate(ranked, start=1):
        group = group_of.get(intent)
        rank = next((rank_of[o] for o in (group or ()) if o in rank_of), position)
        rank_of[intent] = rank
        out.append(s.RankedIntent(intent=intent, score=score, rank=rank))
    return out


def trajectory_out(trajectory: SymbolicTrajectory) -> s.TrajectoryOut:
    steps = []
    for step in trajectory.steps:
        steps.append(s.StepOut(
            start=step.start, end=step.end, action=step.action,
            affordances=dict(step.affordances), source=step.source,
            action_marginals=step.action_marginals,
            affordance_marginals=step.affordance_marginals,
            summary={o: vars(v) for o, v in step.summary.objects.items()}
            if step.summary else None,
        ))
    return s.TrajectoryOut(demonstration_id=trajectory.demonstration_id,
                           level=trajectory.level, objects=dict(trajectory.objects),
                           untouched=list(trajectory.untouched), steps=steps)


def _plain(value: Any) -> Any:
    """numpy scalars and arrays, tuples and non-finite floats -> JSON-ready Python values."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


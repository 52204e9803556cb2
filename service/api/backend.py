"""The backend: builds the Advisor client and the services the routes use, starts and stops
them, makes sure the default model exists, and answers ``/ready``."""

from __future__ import annotations

import contextlib
import functools
import hashlib
import logging
import threading
from collections.abc import Iterable, Sequence
from typing import Any

from service.advisor.in_process import InProcessAdvisor
from service.api import schemas as s
from service.api.services.advice import AdviceService
from service.api.services.context import (
    ADVISOR_WAIT,
    DEFAULT_MODEL,
    DefaultState,
    ServiceContext,
)
from service.api.services.models import ModelService
from service.api.services.recognition import RecognitionService
from service.api.services.samples import SampleService
from service.api.services.streams import StreamService
from service.api.services.training import TrainingService
from service.api.settings import Settings
from service.demonstration import Demonstration
from service.domain import Advisor
from service.episodes import FeatureSpace
from service.models import eligible
from service.runtime import freeze_loaded_objects, single_threaded_blas, sweep_work_folders
from service.scae.engine import SCAE
from service.store import Models
from service.training import TrainingOptions, train
from service.worlds import World, load_world

log = logging.getLogger("affirl.backend")

__all__ = ["DEFAULT_MODEL", "Backend"]


def advisor_from(settings: Settings) -> Advisor:
    """The Advisor of the first served world the settings name: another service's
    (``advisor_url``), or in-process."""
    if not settings.advisor_url:
        return InProcessAdvisor(
            world=load_world(settings.worlds[0]),
            rules_dir=settings.rules_dir,
            time_limit_s=settings.inference_timeout,
            cache_size=settings.mln_cache,
        )
    # Imported here: only a remote Advisor needs the generated client (see its module).
    from service.advisor.remote import RemoteAdvisor

    key = settings.advisor_key.get_secret_value() if settings.advisor_key else None
    return RemoteAdvisor(settings.advisor_url, timeout=settings.advisor_timeout, api_key=key)


@functools.cache
def _bundled_sample(world: World) -> tuple[Demonstration, ...]:
    """A world's bundled sample, which its default model is trained on and warmed up with."""
    from service.data.loaders import detect_and_load

    if world.sample is None:
        return ()
    return tuple(detect_and_load(world.sample, world=world).demonstrations)


class Backend:
    """Everything behind the routes: the services (``recognition``, ``streams``, ``advice``,
    ``models``, ``training``, ``samples``) over one :class:`ServiceContext`. ``start`` opens
    the store and, in the background, loads the Advisor and makes sure the default model
    exists; nothing happens at construction, so building the app (e.g. for ``affirl
    openapi``) is free."""

    def __init__(self, settings: Settings, advisor: Advisor | None = None) -> None:
        self.settings = settings
        self.advisor: Advisor = advisor if advisor is not None else advisor_from(settings)
        self.context = ServiceContext(settings, self.advisor)
        self.models = ModelService(self.context)
        self.training = TrainingService(self.context)
        self.recognition = RecognitionService(self.context, self.models)
        self.advice = AdviceService(self.context, self.models)
        self.streams = StreamService(self.context, self.models)
        worlds = list(self.context.worlds.values())
        self.samples = SampleService(worlds, [DEFAULT_MODEL, *(w.name for w in worlds[1:])])
        self._ready_thread: threading.Thread | None = None
        self._warm = threading.Event()  # set once the default model is ready and warmed up

    @property
    def scae(self) -> SCAE:
        return self.context.scae

    @property
    def default(self) -> DefaultState:
        return self.context.default

    @property
    def store(self) -> Models:
        return self.context.store

    # -- lifecycle --------------------------------------------------------------------------
    def start(self, *, background: bool = True) -> None:
        """Open the store; load the Advisor and the default model (in a thread, or here)."""
        single_threaded_blas()
        for folder in sweep_work_folders():
            log.warning("removed %s, left by a learning run whose server was killed", folder)
        self.context.open(self.training.run)
        for advisor in self.context.advisors.values():
            advisor.start()
        if background:
            self._ready_thread = threading.Thread(
                target=self._prepare, daemon=True, name="affirl-default-model"
            )
            self._ready_thread.start()
        else:
            self._prepare()

    def close(self) -> None:
        self.context.close()
        for advisor in self.context.advisors.values():
            advisor.close()

    # -- the default model ------------------------------------------------------------------
    def _prepare(self) -> None:
        levels = self.settings.default_levels
        if not levels:
            self._warm.set()
            return
        try:
            self._ensure_default(levels)
            self._warm_up()
        except Exception as exc:  # noqa: BLE001 - reported by /ready and /recognize
            log.exception("the default model could not be prepared")
            self.default.state, self.default.detail = "failed", f"{type(exc).__name__}: {exc}"
        finally:
            self._warm.set()
        if self.settings.sample_models:
            for world in list(self.context.worlds.values())[1:]:
                self._ensure_sample_model(world)
        freeze_loaded_objects()

    def _ensure_sample_model(self, world: World) -> None:
        """The model of another served world learned from its bundled sample, by the world's
        name (``breakfast``), at the levels the world can read; after the default model, so
        the service is ready first. A failure is logged: the world is still served."""
        demos = _bundled_sample(world)
        if not demos:
            return
        levels = ["symbolic", *(["qualitative"] if world.has_learned_rules else [])]
        advisor = self.context.advisors[world.name]
        try:
            with self.context.opened_store.lock(world.name):
                stored = self.store.get(world.name)
                fingerprint = self._fingerprint(levels, world)
                if stored is not None and stored.training.get("fingerprint") == fingerprint:
                    return
                advisor.wait(ADVISOR_WAIT)
                model = train(
                    demos,
                    advisor if advisor.status().get("ready") else None,
                    TrainingOptions(
                        model_id=world.name,
                        levels=[lv for lv in levels if any(eligible(d, lv) for d in demos)],
                        description=f"trained from {world.sample_description or 'its sample'}",
                        method="ahp",
                        world=world,
                    ),
                    lambda message: log.info("%s model: %s", world.name, message),
                )
                model.training["fingerprint"] = fingerprint
                self.store.save(model)
        except Exception:  # noqa: BLE001 - the world's other models are still served
            log.exception("the %s world's sample model could not be prepared", world.name)

    def _warm_up(self) -> None:
        """One recognition of a bundled sample at each level of the default model, before
        this worker says it is ready: what a first request would pay once (the first MLN
        queries, numpy's first calls) is paid here."""
        model = self.store.get(DEFAULT_MODEL)
        if model is None:
            return
        for level in model.recognizers:
            sample = next(
                (d for d in _bundled_sample(self.context.world) if level in d.levels), None
            )
            if sample is not None:
                model.recognize(sample, level=level)

    def _ensure_default(self, levels: Sequence[str]) -> None:
        world = self.context.world
        demos = _bundled_sample(world)
        wanted = [lv for lv in levels if any(eligible(d, lv) for d in demos)]
        # Every worker process (of every replica) runs this; the store's lock makes one
        # train while the others wait and then find the model in the store.
        with self.context.opened_store.lock("default"):
            # the Advisor gives the O-PrO classes at every level, and the Action advice below
            # the symbolic one; without it the symbolic level learns by key and other objects
            self.advisor.wait(ADVISOR_WAIT)
            advised = bool(self.advisor.status().get("ready"))
            if not advised:
                dropped = [lv for lv in wanted if lv != "symbolic"]
                wanted = [lv for lv in wanted if lv == "symbolic"]
                self.default.detail = (
                    f"levels {dropped} left out, the symbolic level has no "
                    "O-PrO classes: the Advisor is not available"
                )
            stored = self.store.get(DEFAULT_MODEL)
            if (
                stored is not None
                and set(wanted) <= set(stored.recognizers)
                and stored.training.get("fingerprint")
                == self._fingerprint(stored.recognizers, world)
            ):
                self.default.state = "ready"
                return
            self.default.state = "training"
            self.default.progress.append(
                f"training the default model ({', '.join(wanted)}) "
                f"from {len(demos)} sample demonstrations"
            )
            model = train(
                demos,
                self.advisor if advised else None,
                TrainingOptions(
                    model_id=DEFAULT_MODEL,
                    levels=wanted,
                    description=f"trained from {world.sample_description or 'its sample'}",
                    method="ahp",
                    world=world,
                ),
                self.default.progress.append,
            )
            model.training["fingerprint"] = self._fingerprint(model.recognizers, world)
            self.store.save(model)
            self.default.state = "ready"

    def _fingerprint(self, levels: Iterable[str], world: World) -> str:
        """What a sample's model was trained with beyond the sample: the world's files, the
        reward feature space and, when a level below the symbolic one is there, the learned
        MLNs.
        When one changes, the next start retrains the default model instead of serving a
        stale one; so does a change of what a recognizer learns (the salt's version: v2
        learns the key objects, v3 the scene and from labels where relations are missing)."""
        digest = hashlib.sha256(b"default-model/v3")
        digest.update(repr(FeatureSpace(world=world)).encode())
        digest.update(world.digest.encode())
        advisor = self.context.advisors[world.name]
        if any(lv != "symbolic" for lv in levels) and isinstance(advisor, InProcessAdvisor):
            first = world == self.context.world
            rules = (self.settings.rules_dir if first else None) or world.rules_dir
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
        if self.default.progress and self.default.state == "training":
            default["progress"] = self.default.progress[-1]  # what it is doing, while it is
        store = self.context.opened_store.reachable() if self.context.opened else {}
        if store.get("reachable") and self.default.state != "disabled":
            present = self.store.get(DEFAULT_MODEL)
            default["present"] = present is not None
            if present is not None:
                default["levels"] = sorted(present.recognizers)
                if self.default.state in ("pending", "training"):
                    default["state"] = "ready"  # another worker stored it
        if self.default.state != "disabled" and not self._warm.is_set():
            default["warming_up"] = True  # a first recognition of each level, before ready
        default_ok = default["state"] in ("ready", "disabled") and self._warm.is_set()
        # the other served worlds' Advisors: until each is done loading, a model of its world
        # answers 503; one that failed is told here and does not hold up the other worlds
        worlds = {
            name: other.status()
            for name, other in self.context.advisors.items()
            if other is not self.advisor
        }
        loaded = all(w["state"] != "loading" for w in worlds.values())
        ready = (
            bool(advisor.get("ready")) and loaded and default_ok and bool(store.get("reachable"))
        )
        checks = {"advisor": advisor, "default_model": default, "store": store}
        return s.Ready(ready=ready, checks=checks | ({"world_advisors": worlds} if worlds else {}))

"""The stored intent models: look-up (with the default model's state), listing, detail,
reward plots and deletion."""

from __future__ import annotations

import collections
import tempfile
import threading
from pathlib import Path

from service.api import mappers
from service.api import schemas as s
from service.api.problems import Conflict, NotFound, Unavailable, unknown
from service.api.services.context import DEFAULT_MODEL, ServiceContext
from service.domain import LEVELS
from service.models import IntentModel

PLOTS_KEPT = 32  # reward plots cached per process


class ModelService:
    def __init__(self, context: ServiceContext) -> None:
        self.context = context
        self._plot_lock = threading.Lock()
        self._plots: collections.OrderedDict[tuple[str, str], bytes] = collections.OrderedDict()

    def get(self, model_id: str | None, field: str | None = None) -> IntentModel:
        """The model ``model_id`` (default: the default model), or the problem that says why
        it cannot be served; ``field`` names the request field in a 404."""
        ctx = self.context
        model_id = model_id or DEFAULT_MODEL
        found = ctx.store.get(model_id)
        if found is not None:
            return found
        if model_id == DEFAULT_MODEL and ctx.default.state in ("pending", "training"):
            raise Unavailable(
                "the default model is being trained from the bundled sample "
                "(first start only); see /ready",
                retry_after=10,
                title="Default model not ready",
            )
        if model_id == DEFAULT_MODEL and ctx.default.state == "failed":
            raise Unavailable(
                f"the default model could not be prepared: {ctx.default.detail}",
                retry_after=60,
                title="Default model unavailable",
            )
        refused = ctx.store.error(model_id)
        if refused:
            raise NotFound(
                f"model {model_id!r} is stored but refused: {refused}", known=ctx.store.ids()
            )
        job = ctx.jobs.active(model_id)
        if job is not None:
            raise NotFound(
                f"model {model_id!r} is still being trained (job {job.id}; poll /jobs/{job.id})",
                known=ctx.store.ids(),
            )
        raise unknown("model", model_id, ctx.store.ids(), field)

    def list_models(self) -> s.ModelList:
        return mappers.model_list(self.context.store.listing(), DEFAULT_MODEL)

    def detail(self, model_id: str) -> s.ModelDetail:
        m = self.get(model_id)
        entry = next((i.entry for i in self.context.store.listing() if i.id == model_id), None)
        return mappers.model_detail(m, entry)

    def reward_png(self, model_id: str, level: str | None) -> bytes:
        m = self.get(model_id)
        level = level or next(lv for lv in LEVELS if lv in m.recognizers)
        if level not in m.recognizers:
            raise unknown("level of model " + repr(model_id), level, m.recognizers, "level")
        rec = m.recognizers[level]
        key = (f"{m.id}@{m.created}", level)
        with self._plot_lock:  # matplotlib's pyplot state is not thread-safe
            if key in self._plots:
                return self._plots[key]
            from service.plots import reward_weights

            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "reward.png"
                reward_weights(
                    mappers.weights_by_feature(rec),
                    path,
                    f"Reward weights of model {m.id} at the {level} level",
                    _trained_from(m, level),
                    f"GET /models/{m.id} (levels.{level}.weights)",
                )
                png = path.read_bytes()
            self._plots[key] = png
            while len(self._plots) > PLOTS_KEPT:
                self._plots.popitem(last=False)
            return png

    def delete(self, model_id: str) -> None:
        """Delete a stored model, or refuse (409) while a training job will store it: a
        delete that a finishing job undid would be a 204 that did not happen."""
        if model_id == DEFAULT_MODEL:
            raise Conflict(
                "the default model cannot be deleted: the service rebuilds it from "
                "the bundled sample and serves it when no model is named"
            )
        store, jobs = self.context.store, self.context.jobs

        def no_job_will_store_it() -> None:
            job = jobs.active(model_id)
            if job is not None:
                raise Conflict(
                    f"model {model_id!r} is being trained by job {job.id} "
                    f"({job.state}), which will store it when it succeeds; delete "
                    f"it after the job has ended (poll /jobs/{job.id})",
                    job=job.id,
                    job_state=job.state,
                )

        if not store.delete(model_id, check=no_job_will_store_it):
            raise unknown("model", model_id, store.ids())


def _trained_from(model: IntentModel, level: str) -> str:
    """Which demonstrations a level's weights were learned from, as the model's training
    summary records it (models stored before it was recorded say so)."""
    trained = model.training.get("levels", {}).get(level)
    if not trained:
        return "learned from the model's training demonstrations (not recorded in detail)"
    text = (
        f"learned from the model's {trained['demonstrations']} training demonstrations that "
        f"carry this level's data (subjects {', '.join(trained['subjects'])})"
    )
    if trained.get("from_labels"):
        text += f" and {trained['from_labels']} more from their labelled segments"
    if model.training.get("data_sha256"):
        text += f"; training data SHA-256 {model.training['data_sha256'][:16]}"
    return text + ", not a cross-validation fold"

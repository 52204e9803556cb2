"""Recognition: rank a model's intents for a demonstration."""

from __future__ import annotations

import time

from service.api import mappers
from service.api import schemas as s
from service.api.problems import InvalidInput
from service.api.services.context import ServiceContext
from service.api.services.models import ModelService
from service.demonstration import LEVEL_PARTS, Demonstration
from service.domain import LEVELS
from service.models import IntentModel, ModelLevelUnavailable
from service.scae.engine import SCAE


class RecognitionService:
    def __init__(self, context: ServiceContext, models: ModelService) -> None:
        self.context = context
        self.models = models

    def recognize(self, req: s.RecognizeRequest) -> s.RecognizeResponse:
        ctx = self.context
        began = time.perf_counter()
        demo = req.demonstration
        ctx.checks.limits(demo, "demonstration")
        model = self.models.get(req.model, "model")
        requested = req.level or self._default_level(model, demo)
        part = LEVEL_PARTS[requested]
        if not getattr(demo, part):
            # what the request itself gets wrong before what the model lacks (a 404)
            raise InvalidInput(
                f"level: demonstration {demo.id!r} carries no {part}, which the {requested} "
                f"level reads; it carries {', '.join(demo.levels)}"
            )
        ctx.checks.object_types(demo, "demonstration")  # the features are by O-PrO class
        level, model_level = model.level_for(demo, requested)
        # The intent label is never seen; below the symbolic level no label is, either.
        seen = (
            demo.model_copy(update={"intent": None})
            if level == "symbolic"
            else demo.without_labels()
        )
        trajectory = ctx.scae_for(model).trajectory(seen, mappers.level_of(level))
        abstracted = time.perf_counter()
        recognition = model.recognizers[model_level].rank(
            trajectory, req.method, ctx.settings.decide_at
        )
        ranked = time.perf_counter()
        timing = s.Timing(
            total_ms=mappers.ms(ranked - began),
            abstraction_ms=mappers.ms(abstracted - began),
            ranking_ms=mappers.ms(ranked - abstracted),
        )
        return mappers.recognize_response(
            demo, model, level, model_level, trajectory, recognition, timing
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

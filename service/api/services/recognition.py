"""Recognition: rank a model's intents for a demonstration."""

from __future__ import annotations

import time

from service.api import mappers
from service.api import schemas as s
from service.api.observability import count_recognition
from service.api.problems import InvalidInput
from service.api.services.context import ServiceContext
from service.api.services.models import ModelService
from service.demonstration import LEVEL_PARTS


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
        part = LEVEL_PARTS[req.level] if req.level else None
        if part and not getattr(demo, part):
            # what the request itself gets wrong before what the model lacks (a 404)
            raise InvalidInput(
                f"level: demonstration {demo.id!r} carries no {part}, which the {req.level} "
                f"level reads; it carries {', '.join(demo.levels)}"
            )
        demo = ctx.checks.in_world(demo, model.world, req.demonstration_at, ctx.worlds.values())
        if model.world == ctx.world:
            ctx.checks.object_types(demo, "demonstration")  # the features are by O-PrO class
        answer = model.recognize(
            demo,
            level=req.level,
            method=req.method,
            decide_at=ctx.settings.decide_at,
            explain=req.explain,
        )
        count_recognition(answer.recognition.intent, answer.level)
        timing = s.Timing(
            total_ms=mappers.ms(time.perf_counter() - began),
            abstraction_ms=mappers.ms(answer.abstraction_seconds),
            ranking_ms=mappers.ms(answer.recognition.seconds),
        )
        return mappers.recognize_response(
            demo,
            model,
            answer.level,
            answer.model_level,
            answer.recognition,
            timing,
        )

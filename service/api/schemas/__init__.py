"""Request and response models of the HTTP API (pydantic v2), kept apart from the logic.

Requests reuse the ``demonstration/v1`` model and its parts, so a demonstration is validated
the same way over HTTP as from a file. Every request model forbids unknown fields: a
misspelt option is an error, not silently ignored. The OpenAPI document (``/openapi.json``,
``affirl openapi``) is generated from these models and is the contract of the clients.
"""

from __future__ import annotations

from service.api.schemas.advice import (
    CONTEXT,
    ActionAdviceRequest,
    ActionAdviceResponse,
    AdviceContext,
    Boundaries,
    Episode,
    EpisodeStep,
    IntentAdviceOut,
    IntentAdviceRequest,
    IntentAdviceResponse,
    ObjectKnowledgeOut,
    ObjectSummaryIn,
    ObjectTypes,
    RewardAdviceRequest,
    RewardAdviceResponse,
    SegmentSummaryIn,
    Span,
    StateAdviceResponse,
    StateRequest,
    StateResponse,
)
from service.api.schemas.base import (
    FieldError,
    FiniteFloat,
    ModelId,
    Objects,
    ObjectType,
    ProblemDetails,
    QDCLabel,
    Request,
    RequestObjects,
    Response,
    Units,
)
from service.api.schemas.health import Health, Ready
from service.api.schemas.models import (
    JobOut,
    LevelDetail,
    ModelDetail,
    ModelList,
    ModelSummary,
    StoredInfo,
    TrainRequest,
)
from service.api.schemas.recognition import (
    Driver,
    RankedIntent,
    RecognizeRequest,
    RecognizeResponse,
    StepOut,
    Timing,
    TrajectoryOut,
)
from service.api.schemas.samples import SampleList, SampleSummary
from service.api.schemas.streams import StreamChunk, StreamLevel, StreamOpenRequest, StreamOut
from service.api.schemas.worlds import WorldList, WorldOut

# the levels and methods requests name are the domain's own
from service.domain import Level, Method

__all__ = [
    "Level",
    "Method",
    "ActionAdviceRequest",
    "ActionAdviceResponse",
    "AdviceContext",
    "Boundaries",
    "CONTEXT",
    "Driver",
    "Episode",
    "EpisodeStep",
    "FieldError",
    "FiniteFloat",
    "Health",
    "IntentAdviceOut",
    "IntentAdviceRequest",
    "IntentAdviceResponse",
    "JobOut",
    "LevelDetail",
    "ModelDetail",
    "ModelId",
    "ModelList",
    "ModelSummary",
    "ObjectKnowledgeOut",
    "ObjectSummaryIn",
    "ObjectType",
    "ObjectTypes",
    "Objects",
    "ProblemDetails",
    "QDCLabel",
    "RankedIntent",
    "Ready",
    "RecognizeRequest",
    "RecognizeResponse",
    "Request",
    "RequestObjects",
    "Response",
    "RewardAdviceRequest",
    "RewardAdviceResponse",
    "SampleList",
    "SampleSummary",
    "SegmentSummaryIn",
    "Span",
    "StateAdviceResponse",
    "StateRequest",
    "StateResponse",
    "StepOut",
    "StoredInfo",
    "StreamChunk",
    "StreamLevel",
    "StreamOpenRequest",
    "StreamOut",
    "Timing",
    "TrainRequest",
    "TrajectoryOut",
    "Units",
    "WorldList",
    "WorldOut",
]

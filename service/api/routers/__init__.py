"""The API's routers, one per resource family (FastAPI's "bigger applications" layout)."""

from __future__ import annotations

from typing import Any

from service.api.problems import PROBLEM_JSON
from service.api.schemas import ProblemDetails

_WHY = {
    401: "API key missing or wrong",
    403: "writes disabled (AFFIRL_API_KEY unset)",
    404: "unknown model, job, object type or stream, or a level the model has no recognizer "
    "for (the known ones are listed)",
    408: "the request's headers or body did not arrive in time (AFFIRL_HEADER_TIMEOUT, "
    "AFFIRL_BODY_TIMEOUT, AFFIRL_BODY_STALL_TIMEOUT)",
    409: "conflict with the stored models, with a training job that will store the model, "
    "or with a stream's frames (a chunk's frames must follow its last frame), or a stream "
    "whose journal does not verify",
    410: "the stream expired: no chunk came for AFFIRL_STREAM_IDLE seconds",
    413: "body, frames, segments or objects over the limits",
    415: "the body is not JSON (application/json; a body without a type is read as JSON)",
    422: "invalid request (field paths in errors)",
    429: "AFFIRL_MAX_STREAMS streams are open, or AFFIRL_MAX_STREAMS_PER_CLIENT of this client's",
    503: "Advisor or default model not ready, inference over its time limit, or this worker "
    "at its limit of concurrent requests with bodies (see Retry-After)",
    507: "the model store's disk is full: nothing of the request was kept; send it again",
}


def problems(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """OpenAPI ``responses`` for the given error statuses, all problem+json."""
    return {
        status: {
            "model": ProblemDetails,
            "description": _WHY.get(status, "error"),
            "content": {PROBLEM_JSON: {"schema": {"$ref": "#/components/schemas/ProblemDetails"}}},
        }
        for status in statuses
    }

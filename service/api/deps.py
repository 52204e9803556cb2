"""FastAPI dependencies: the settings, the backend and its services, the API-key checks.

Writes (``POST``/``DELETE /models``) need ``X-API-Key`` equal to ``AFFIRL_API_KEY``; with no
key configured they are refused with a problem that says how to enable them. Reads are open
unless ``AFFIRL_READ_KEY`` is set; then they need that key (or the write key).
"""

from __future__ import annotations

import hashlib
import hmac
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader

from service.api.backend import Backend
from service.api.problems import Forbidden, Unauthorized
from service.api.services.advice import AdviceService
from service.api.services.models import ModelService
from service.api.services.recognition import RecognitionService
from service.api.services.samples import SampleService
from service.api.services.streams import StreamService
from service.api.services.training import TrainingService
from service.api.settings import Settings

API_KEY_HEADER = "X-API-Key"

# Two schemes on one header, because the document must tell a required key (writes) from one
# a server may ask for (reads, only with AFFIRL_READ_KEY): app.py declares the read scheme
# optional. auto_error=False: a missing key is reported by our own problem documents.
WRITE_SCHEME = "WriteKey"
READ_SCHEME = "ReadKey"
write_key = APIKeyHeader(
    name=API_KEY_HEADER,
    scheme_name=WRITE_SCHEME,
    auto_error=False,
    description="the server's AFFIRL_API_KEY: needed for POST and DELETE /models",
)
read_key = APIKeyHeader(
    name=API_KEY_HEADER,
    scheme_name=READ_SCHEME,
    auto_error=False,
    description="needed for reads only when the server sets AFFIRL_READ_KEY: that key or "
    "AFFIRL_API_KEY",
)


# The dependencies are async: they only read attributes and compare keys, and FastAPI runs a
# plain function in its thread pool, a round trip between threads per dependency that under
# load waits for the GIL each way.
async def get_settings(request: Request) -> Settings:
    return request.app.state.settings


async def get_backend(request: Request) -> Backend:
    return request.app.state.backend


async def get_recognition(request: Request) -> RecognitionService:
    return request.app.state.backend.recognition


async def get_streams(request: Request) -> StreamService:
    return request.app.state.backend.streams


async def get_advice(request: Request) -> AdviceService:
    return request.app.state.backend.advice


async def get_models(request: Request) -> ModelService:
    return request.app.state.backend.models


async def get_training(request: Request) -> TrainingService:
    return request.app.state.backend.training


async def get_samples(request: Request) -> SampleService:
    return request.app.state.backend.samples


SettingsDep = Annotated[Settings, Depends(get_settings)]
BackendDep = Annotated[Backend, Depends(get_backend)]
RecognitionDep = Annotated[RecognitionService, Depends(get_recognition)]
StreamsDep = Annotated[StreamService, Depends(get_streams)]
AdviceDep = Annotated[AdviceService, Depends(get_advice)]
ModelsDep = Annotated[ModelService, Depends(get_models)]
TrainingDep = Annotated[TrainingService, Depends(get_training)]
SamplesDep = Annotated[SampleService, Depends(get_samples)]


def _matches(given: str | None, *secrets: str | None) -> bool:
    if not given:
        return False
    # compare_digest on every configured secret: timing does not reveal which one matched.
    results = [hmac.compare_digest(given.encode(), s.encode()) for s in secrets if s]
    return any(results)


_HINT = {"WWW-Authenticate": f'APIKey header="{API_KEY_HEADER}"'}


async def require_write_key(
    settings: SettingsDep, key: Annotated[str | None, Security(write_key)] = None
) -> None:
    if not settings.writes_enabled:
        raise Forbidden(
            "writes are disabled on this server: start it with the environment variable "
            "AFFIRL_API_KEY set to a secret, and send that secret in the X-API-Key header",
            title="Writes disabled",
            slug="writes-disabled",
        )
    assert settings.api_key is not None
    if not _matches(key, settings.api_key.get_secret_value()):
        raise Unauthorized(
            "this request changes stored models: send the server's AFFIRL_API_KEY in the "
            "X-API-Key header"
            if not key
            else "the X-API-Key header does not match AFFIRL_API_KEY",
            headers=_HINT,
        )


async def require_read_key(
    settings: SettingsDep, key: Annotated[str | None, Security(read_key)] = None
) -> None:
    if settings.read_key is None or not settings.read_key.get_secret_value():
        return
    write = settings.api_key.get_secret_value() if settings.api_key else None
    if not _matches(key, settings.read_key.get_secret_value(), write):
        raise Unauthorized(
            "reads are keyed on this server: send AFFIRL_READ_KEY (or the write key) in the "
            "X-API-Key header",
            headers=_HINT,
        )


WriteKey = Depends(require_write_key)
ReadKey = Depends(require_read_key)


def client_of(settings: Settings, key: str | None, address: str | None) -> str:
    """Who a request is from, for per-client bounds: its API key when it is one of the
    server's (a digest, never the key), else its address (a key the server does not know
    would let one client pass for many)."""
    keys = [k.get_secret_value() for k in (settings.api_key, settings.read_key) if k]
    if key and _matches(key, *keys):
        return "key:" + hashlib.sha256(key.encode()).hexdigest()[:16]
    return f"address:{address or '?'}"

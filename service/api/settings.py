"""Service settings, read from ``AFFIRL_*`` environment variables (command-line options win).

pydantic-settings is not a dependency of the project, so :meth:`Settings.from_env` maps the
variables onto a plain pydantic model itself; the model still validates every value and names
the variable in its error, so a typo in the environment stops the server at start with a
reason instead of surfacing later.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, SecretStr, ValidationError, field_validator

from service.domain import LEVELS
from service.worlds import DEFAULT_WORLD, WorldError, load_world, spec_of

ENV_PREFIX = "AFFIRL_"
MB = 1024 * 1024


def default_models_dir() -> Path:
    """``$XDG_DATA_HOME/affordance-irl/models`` (``~/.local/share/...`` when unset)."""
    base = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(base) / "affordance-irl" / "models"


class Settings(BaseModel):
    """Everything the service needs to start; immutable once built."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    host: str = Field("127.0.0.1", description="interface to listen on (AFFIRL_HOST)")
    port: Annotated[int, Field(ge=0, le=65535)] = Field(8000, description="AFFIRL_PORT")
    workers: Annotated[int, Field(ge=1, le=64)] = Field(
        1, description="uvicorn worker processes (AFFIRL_WORKERS); they share the model store"
    )
    models: Path = Field(
        default_factory=default_models_dir, description="model store directory (AFFIRL_MODELS)"
    )
    store: str | None = Field(
        None,
        description="a PostgreSQL URL (postgresql://user@host:port/db) for the store that "
        "replicas on several machines share (AFFIRL_STORE); unset: the folder AFFIRL_MODELS",
    )
    replica: str | None = Field(
        None,
        description="this replica's name in its jobs' records and logs (AFFIRL_REPLICA); "
        "unset: <host>:<port>",
    )
    job_lease: Annotated[float, Field(gt=0)] = Field(
        15.0,
        description="seconds a replica holds a training job of the PostgreSQL store without "
        "renewing it; then another replica takes it over (AFFIRL_JOB_LEASE)",
    )
    api_key: SecretStr | None = Field(
        None, description="key for writes, sent as X-API-Key (AFFIRL_API_KEY); unset: no writes"
    )
    read_key: SecretStr | None = Field(
        None,
        description="when set, reads need X-API-Key equal to it or to the write key "
        "(AFFIRL_READ_KEY)",
    )
    advisor_url: str | None = Field(
        None,
        description="base URL of another affirl service whose /advice/* and /ontology/* "
        "endpoints act as the Advisor (AFFIRL_ADVISOR_URL); unset: in-process",
    )
    advisor_key: SecretStr | None = Field(
        None,
        description="X-API-Key sent to the remote Advisor when its reads are keyed "
        "(AFFIRL_ADVISOR_KEY)",
    )
    max_body: Annotated[int, Field(ge=1024)] = Field(
        10 * MB, description="largest request body in bytes (AFFIRL_MAX_BODY)"
    )
    max_frames: Annotated[int, Field(ge=1)] = Field(
        20_000,
        description="most metric frames, relation frames or segments in one "
        "demonstration or advice request (AFFIRL_MAX_FRAMES)",
    )
    max_segments: Annotated[int, Field(ge=1)] = Field(
        2_000,
        description="most labelled segments in one demonstration (AFFIRL_MAX_SEGMENTS): "
        "each costs a recognition about 55 KB, as much as 1.5 KB of metric frames",
    )
    max_objects: Annotated[int, Field(ge=1)] = Field(
        10, description="most objects in one demonstration or advice request (AFFIRL_MAX_OBJECTS)"
    )
    max_concurrent: Annotated[int, Field(ge=1)] = Field(
        32,
        description="most requests with a body (recognition, advice, training uploads) "
        "one worker has in hand at once; more are answered 503 "
        "(AFFIRL_MAX_CONCURRENT)",
    )
    max_concurrent_bytes: Annotated[int, Field(ge=1024)] | None = Field(
        None,
        description="most bytes of bodies one worker has in hand at once, by their "
        "Content-Length (a body without one counts as AFFIRL_MAX_BODY); "
        "more are answered 503 (AFFIRL_MAX_CONCURRENT_BYTES; unset: "
        "AFFIRL_MAX_BODY)",
    )
    max_streams: Annotated[int, Field(ge=1)] = Field(
        256,
        description="most streams open at once, all workers together (AFFIRL_MAX_STREAMS)",
    )
    max_streams_per_client: Annotated[int, Field(ge=1)] = Field(
        32,
        description="most streams one client has open at once, all workers together; a "
        "client is its API key when it sends a valid one, else its address "
        "(AFFIRL_MAX_STREAMS_PER_CLIENT)",
    )
    max_stream_frames: Annotated[int, Field(ge=1)] = Field(
        20_000,
        description="most frames one stream takes, a symbolic stream's segments counting as "
        "frames (AFFIRL_MAX_STREAM_FRAMES)",
    )
    stream_idle: Annotated[float, Field(gt=0)] = Field(
        300.0,
        description="seconds a stream may go without a chunk before it expires "
        "(AFFIRL_STREAM_IDLE)",
    )
    header_timeout: Annotated[float, Field(gt=0)] = Field(
        10.0,
        description="seconds a request's headers may take to arrive, from its "
        "connection or its first byte; then 408 (AFFIRL_HEADER_TIMEOUT)",
    )
    body_timeout: Annotated[float, Field(gt=0)] = Field(
        30.0,
        description="seconds a request's body may take to arrive after its headers; "
        "then 408 (AFFIRL_BODY_TIMEOUT)",
    )
    body_stall_timeout: Annotated[float, Field(gt=0)] = Field(
        5.0,
        description="seconds a request's body may go without a byte arriving; then 408 "
        "(AFFIRL_BODY_STALL_TIMEOUT)",
    )
    inference_timeout: Annotated[float, Field(gt=0)] = Field(
        10.0,
        description="seconds one MLN query (or the wait for the Advisor) may take before "
        "the request answers 503 (AFFIRL_INFERENCE_TIMEOUT)",
    )
    mln_cache: Annotated[int, Field(ge=0)] = Field(
        4096,
        description="MLN answers kept per network, by canonical evidence "
        "(AFFIRL_MLN_CACHE); 0: every query is inferred afresh",
    )
    default_levels: tuple[str, ...] = Field(
        ("symbolic", "qualitative"),
        description="levels of the default model trained from the bundled sample "
        "(AFFIRL_DEFAULT_LEVELS, comma separated; empty: no default model)",
    )
    worlds: tuple[str, ...] = Field(
        (DEFAULT_WORLD, "breakfast"),
        description="the worlds served (AFFIRL_WORLDS, comma separated): bundled worlds by "
        "name, or folders with a world.toml (docs/worlds.md); the first is the default "
        "model's and the Advisor's",
    )
    sample_models: bool = Field(
        True,
        description="also train, after the default model, a model of each other served world "
        "from its bundled sample, by the world's name (AFFIRL_SAMPLE_MODELS)",
    )
    rules_dir: Path | None = Field(
        None,
        description="folder with action.learned.mln and affordance.learned.mln "
        "(AFFIRL_RULES_DIR); unset: the first world's rules/",
    )
    decide_at: Annotated[float, Field(ge=0, le=1)] = Field(
        0.9,
        description="the calibrated confidence from which an answer is decided "
        "(AFFIRL_DECIDE_AT): decided means the top intent is right at least this often on "
        "people the model did not learn from",
    )
    advisor_timeout: Annotated[float, Field(gt=0)] = Field(
        60.0,
        description="HTTP timeout in seconds for calls to a remote Advisor "
        "(AFFIRL_ADVISOR_TIMEOUT)",
    )

    @field_validator("default_levels", mode="before")
    @classmethod
    def _split_levels(cls, value: Any) -> Any:
        if isinstance(value, str):
            value = [v.strip() for v in value.split(",") if v.strip()]
        if value is not None and not isinstance(value, str):
            if "none" in value:
                return ()
            unknown = [v for v in value if v not in LEVELS]
            if unknown:
                raise ValueError(f"unknown levels {unknown}; use some of {', '.join(LEVELS)}")
            # Training order matters for progress messages only; keep the canonical one.
            return tuple(lv for lv in LEVELS if lv in value)
        return value

    @field_validator("worlds", mode="before")
    @classmethod
    def _split_worlds(cls, value: Any) -> Any:
        if isinstance(value, str):
            value = [v.strip() for v in value.split(",") if v.strip()]
        if not value:
            raise ValueError("serve at least one world (e.g. cad120)")
        try:
            return tuple(spec_of(load_world(v)) for v in value)
        except WorldError as exc:
            raise ValueError(str(exc)) from None

    @field_validator("advisor_url")
    @classmethod
    def _url(cls, value: str | None) -> str | None:
        if value in (None, ""):
            return None
        if not value.startswith(("http://", "https://")):
            raise ValueError(f"advisor URL {value!r} must start with http:// or https://")
        return value.rstrip("/")

    @field_validator("store")
    @classmethod
    def _store_url(cls, value: str | None) -> str | None:
        if value in (None, ""):
            return None
        if not value.startswith(("postgresql://", "postgres://")):
            raise ValueError(
                f"store {value!r} is not a PostgreSQL URL (postgresql://user@host:port/db); "
                "leave it unset for the folder AFFIRL_MODELS"
            )
        return value

    @field_validator("models", "rules_dir")
    @classmethod
    def _expand(cls, value: Path | None) -> Path | None:
        return value.expanduser() if value is not None else None

    @classmethod
    def from_env(cls, environ: Mapping[str, str] | None = None, **overrides: Any) -> Settings:
        """Settings from ``AFFIRL_<FIELD>`` variables; ``overrides`` (not None) take precedence.

        Raises ValueError naming the variable for a value that does not validate.
        """
        environ = os.environ if environ is None else environ
        values: dict[str, Any] = {}
        for name in cls.model_fields:
            raw = environ.get(ENV_PREFIX + name.upper())
            if raw is not None and (raw != "" or name in {"default_levels"}):
                values[name] = raw
        values.update({k: v for k, v in overrides.items() if v is not None})
        try:
            return cls(**values)
        except ValidationError as exc:
            faults = "; ".join(
                f"{ENV_PREFIX}{'.'.join(map(str, e['loc'])).upper()}: {e['msg']}"
                for e in exc.errors(include_url=False)
            )
            raise ValueError(f"invalid settings: {faults}") from None

    def to_env(self) -> dict[str, str]:
        """The environment that rebuilds these settings (for uvicorn worker processes)."""
        env: dict[str, str] = {}
        for name in type(self).model_fields:
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, SecretStr):
                value = value.get_secret_value()
            elif isinstance(value, tuple):
                value = ",".join(value) if value else "none"
            env[ENV_PREFIX + name.upper()] = str(value)
        return env

    @property
    def concurrent_bytes(self) -> int:
        """AFFIRL_MAX_CONCURRENT_BYTES, by default the body limit: a worker recognising the
        largest demonstration the limits allow is already near the memory it may take, so a
        bound above one largest body's worth would let its peak pass that."""
        return self.max_concurrent_bytes or self.max_body

    @property
    def replica_name(self) -> str:
        """AFFIRL_REPLICA, by default ``<host>:<port>``."""
        return self.replica or f"{socket.gethostname()}:{self.port}"

    @property
    def writes_enabled(self) -> bool:
        return self.api_key is not None and bool(self.api_key.get_secret_value())

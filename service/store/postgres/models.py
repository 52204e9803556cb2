"""The intent models in PostgreSQL: a manifest of current versions and the documents."""

from __future__ import annotations

import hashlib
import json
import logging
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import psycopg

from service.models import IntentModel
from service.store.interface import (
    Entry,
    Listed,
    now,
)
from service.store.postgres.database import (
    _MODELS,
    Database,
)

log = logging.getLogger("affirl.store")


class PgModels:
    """The intent models in the database (a :class:`service.store.Models`); ``loader`` turns
    a stored document into the model served, as :class:`service.store.ModelStore`'s."""

    def __init__(self, db: Database, loader: Callable[[dict], IntentModel]) -> None:
        self._db = db
        self._loader = loader
        self._lock = threading.Lock()
        self._loaded: dict[tuple[str, str], IntentModel] = {}  # by (id, sha256): never stale
        self._errors: dict[tuple[str, str], str] = {}

    def _current(self) -> list[Listed]:
        """The manifest as it is now, each model loaded (once per version)."""
        with self._db.connection("the model store") as conn:
            rows = conn.execute(
                "SELECT id, version, sha256, bytes, stored FROM affirl_models ORDER BY id"
            ).fetchall()
            listed = []
            for mid, version, sha256, size, stored in rows:
                entry = Entry(mid, f"{mid}.v{version}", sha256, size, stored)
                key = (mid, sha256)
                with self._lock:
                    known = key in self._loaded or key in self._errors
                if not known:
                    self._load(conn, entry, version)
                with self._lock:
                    listed.append(Listed(mid, entry, self._loaded.get(key), self._errors.get(key)))
        with self._lock:  # forget what is no longer listed
            keep = {(x.id, x.entry.sha256) for x in listed}
            self._loaded = {k: v for k, v in self._loaded.items() if k in keep}
            self._errors = {k: v for k, v in self._errors.items() if k in keep}
        return listed

    def _load(self, conn: psycopg.Connection[Any], entry: Entry, version: int) -> None:
        row = conn.execute(
            "SELECT document FROM affirl_model_versions WHERE model = %s AND version = %s",
            (entry.id, version),
        ).fetchone()
        key = (entry.id, entry.sha256)
        try:
            payload = bytes(row[0]) if row else b""
            if hashlib.sha256(payload).hexdigest() != entry.sha256:
                raise ValueError(f"its version {version} does not match the manifest's checksum")
            model = self._loader(json.loads(payload))
            if model.id != entry.id:
                raise ValueError(f"its version {version} holds model {model.id!r}")
        except (ValueError, KeyError, TypeError) as exc:
            log.error("refusing stored model %s: %s", entry.id, exc)
            with self._lock:
                self._errors[key] = str(exc)
            return
        with self._lock:
            self._loaded[key] = model

    def get(self, model_id: str) -> IntentModel | None:
        return next((x.model for x in self._current() if x.id == model_id), None)

    def ids(self) -> list[str]:
        return [x.id for x in self._current() if x.model is not None]

    def error(self, model_id: str) -> str | None:
        return next((x.error for x in self._current() if x.id == model_id), None)

    def listing(self) -> list[Listed]:
        return self._current()

    def save(self, model: IntentModel) -> Entry:
        payload = json.dumps(model.to_dict(), indent=1, sort_keys=True, allow_nan=False).encode()
        digest = hashlib.sha256(payload).hexdigest()
        stored = now()
        with self._db.transaction(f"storing model {model.id}", _MODELS) as conn:
            row = conn.execute(
                "SELECT coalesce(max(version), 0) + 1 FROM affirl_model_versions WHERE model = %s",
                (model.id,),
            ).fetchone()
            version = int(row[0]) if row else 1
            conn.execute(
                "INSERT INTO affirl_model_versions (model, version, document) VALUES (%s, %s, %s)",
                (model.id, version, payload),
            )
            conn.execute(
                "INSERT INTO affirl_models (id, version, sha256, bytes, stored) "
                "VALUES (%s, %s, %s, %s, %s) ON CONFLICT (id) DO UPDATE SET "
                "version = excluded.version, sha256 = excluded.sha256, "
                "bytes = excluded.bytes, stored = excluded.stored",
                (model.id, version, digest, len(payload), stored),
            )
            conn.execute(  # the versions before it are no longer served
                "DELETE FROM affirl_model_versions WHERE model = %s AND version < %s",
                (model.id, version),
            )
        with self._lock:
            self._loaded[(model.id, digest)] = model
        log.info("stored model %s (version %d, %d bytes)", model.id, version, len(payload))
        return Entry(model.id, f"{model.id}.v{version}", digest, len(payload), stored)

    def delete(self, model_id: str, check: Callable[[], None] | None = None) -> bool:
        with self._db.transaction(f"deleting model {model_id}", _MODELS) as conn:
            if check is not None:
                check()
            gone = conn.execute("DELETE FROM affirl_models WHERE id = %s", (model_id,)).rowcount
            conn.execute("DELETE FROM affirl_model_versions WHERE model = %s", (model_id,))
        if gone:
            log.info("deleted model %s", model_id)
        return bool(gone)

    @contextmanager
    def exclusive(self) -> Iterator[None]:
        """The advisory lock every write takes, in every replica: what runs under it (on this
        thread, in its transaction) sees no model stored or deleted meanwhile."""
        with self._db.transaction("the model store's lock", _MODELS):
            yield

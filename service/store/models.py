"""The model store: intent models on disk, one JSON file each, listed by a manifest, safe
against crashes and shared by the worker processes (:class:`ModelStore`)."""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import json
import logging
import os
import re
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

from service.domain import MODEL_ID_PATTERN
from service.models import IntentModel
from service.store.disk import TMP_PREFIX, atomic_write, exclusive_flock
from service.store.interface import Entry, Listed

log = logging.getLogger("affirl.store")

MANIFEST = "manifest.json"
FORMAT = "model-store/v1"
MODEL_ID = re.compile(MODEL_ID_PATTERN)
_MODEL_FILE = re.compile(r"^(?P<id>.+)\.(?P<digest>[0-9a-f]{16})\.json$")


class ModelStore:
    """Thread- and process-safe access to a store directory.

    Crash safety comes from two rules:

    - every file is written atomically: a temporary file in the same directory, ``fsync``,
      ``os.replace`` onto the final name, ``fsync`` of the directory (so the rename itself
      is on disk);
    - a model file is named after its content (``<id>.<sha256[:16]>.json``) and is never
      overwritten; the manifest, replaced atomically after the file is complete, is what
      makes it part of the store. A crash before the manifest is replaced leaves the
      previous version served and an orphan file that the next start removes; a crash
      after leaves the new one.

    At start the store serves exactly the models the manifest lists whose file exists,
    matches the manifest's checksum and parses as an ``intent-model/v1``; any other entry is
    refused, logged and reported by :meth:`listing` as unavailable, without affecting the
    rest.

    The manifest is input like any other: an entry may have been edited to name ``../x`` or
    an absolute path. Every file of an entry is found through :meth:`_file` (reading,
    replacing and deleting alike), which accepts only the store's own name for that model's
    files, ``<id>.<16 hex digits>.json`` in the store directory; an entry naming anything
    else is refused, and deleting or replacing its model drops the entry without touching
    what it names.

    Several uvicorn workers may share one store: writes take an exclusive ``flock`` on
    ``.lock`` and re-read the manifest from disk, and readers reload it when its ``stat``
    changes, so every worker serves what the last writer stored.

    ``loader`` turns a parsed model document into the model served (the backend wraps the
    recognizers so they ask its Advisor); it may raise ``ValueError``/``KeyError``/
    ``TypeError`` for a document that does not describe a model.
    """

    def __init__(
        self, root: Path, loader: Callable[[dict], IntentModel] = IntentModel.from_dict
    ) -> None:
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)
        self._loader = loader
        self._lock = threading.RLock()
        self._entries: dict[str, Entry] = {}
        self._models: dict[str, IntentModel] = {}
        self._errors: dict[str, str] = {}
        self._by_file: dict[str, IntentModel] = {}  # content-addressed, so never stale
        self._stat: tuple[int, int, int] | None = None
        with self._exclusive():
            manifest_ok = self._reload()
            if manifest_ok:
                self._clean()

    # -- reading ----------------------------------------------------------------------------
    @property
    def manifest_path(self) -> Path:
        return self.root / MANIFEST

    def get(self, model_id: str) -> IntentModel | None:
        """The served model ``model_id`` (None when absent or refused)."""
        self.refresh()
        with self._lock:
            return self._models.get(model_id)

    def ids(self) -> list[str]:
        self.refresh()
        with self._lock:
            return sorted(self._models)

    def error(self, model_id: str) -> str | None:
        """Why a listed model is refused, if it is."""
        self.refresh()
        with self._lock:
            return self._errors.get(model_id)

    def listing(self) -> list[Listed]:
        """Every manifest entry, served or refused, sorted by id."""
        self.refresh()
        with self._lock:
            return [
                Listed(i, self._entries[i], self._models.get(i), self._errors.get(i))
                for i in sorted(self._entries)
            ]

    def refresh(self) -> None:
        """Reload the manifest if another process (or thread) replaced it."""
        with self._lock:
            if self._manifest_stat() != self._stat:
                self._reload()

    # -- writing ----------------------------------------------------------------------------
    def save(self, model: IntentModel) -> Entry:
        """Store ``model`` (replacing a model with the same id) and serve it."""
        if not MODEL_ID.match(model.id):
            raise ValueError(f"invalid model id {model.id!r}")
        data = json.dumps(model.to_dict(), indent=1, sort_keys=True, allow_nan=False)
        payload = data.encode("utf-8")
        digest = hashlib.sha256(payload).hexdigest()
        name = f"{model.id}.{digest[:16]}.json"
        entry = Entry(
            model.id,
            name,
            digest,
            len(payload),
            dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        )
        with self._exclusive():
            entries = self._read_manifest_strict()
            atomic_write(self._file(entry), payload, failpoint="store.model-file")
            previous = entries.get(model.id)
            entries[model.id] = entry
            self._write_manifest(entries)
            if previous is not None and previous.file != name:
                self._remove(previous)
            self._by_file[name] = model
            self._reload()  # also picks up what other processes stored meanwhile
        log.info("stored model %s (%s, %d bytes)", model.id, name, len(payload))
        return entry

    def delete(self, model_id: str, check: Callable[[], None] | None = None) -> bool:
        """Remove ``model_id`` from the store; False when it was not listed.

        ``check`` runs first, under the store's lock, and may raise to refuse the delete (the
        backend refuses while a training job will store the model): a job stores its model
        under this lock, so none can store it between the check and the delete.
        """
        with self._exclusive():
            if check is not None:
                check()
            entries = self._read_manifest_strict()
            entry = entries.pop(model_id, None)
            if entry is None:
                return False
            self._write_manifest(entries)  # from here on the model is gone, even after a crash
            self._remove(entry)
            self._reload()
        log.info("deleted model %s", model_id)
        return True

    @contextlib.contextmanager
    def exclusive(self) -> Iterator[None]:
        """The lock every write takes (thread and process): what runs under it sees no
        model stored or deleted meanwhile."""
        with self._exclusive():
            yield

    # -- internals --------------------------------------------------------------------------
    @contextlib.contextmanager
    def _exclusive(self) -> Iterator[None]:
        """The thread lock plus an exclusive flock shared with other processes."""
        with self._lock, exclusive_flock(self.root / ".lock"):
            yield

    def _manifest_stat(self) -> tuple[int, int, int] | None:
        try:
            st = self.manifest_path.stat()
        except FileNotFoundError:
            return None
        return (st.st_ino, st.st_mtime_ns, st.st_size)

    def _parse_manifest(self) -> dict[str, Entry]:
        """Manifest entries; ValueError for a manifest that cannot be read."""
        if not self.manifest_path.exists():
            return {}
        try:
            data = json.loads(self.manifest_path.read_bytes())
            if data.get("format") != FORMAT:
                raise ValueError(f"format is {data.get('format')!r}, not {FORMAT}")
            return {
                mid: Entry(
                    mid, str(e["file"]), str(e["sha256"]), int(e["bytes"]), str(e.get("stored", ""))
                )
                for mid, e in data["models"].items()
            }
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise ValueError(f"unreadable manifest {self.manifest_path}: {exc}") from exc

    def _read_manifest_strict(self) -> dict[str, Entry]:
        """For writers: a corrupt manifest is set aside (never silently overwritten)."""
        try:
            return self._parse_manifest()
        except ValueError as exc:
            aside = self.manifest_path.with_name(
                f"{MANIFEST}.corrupt-{dt.datetime.now(dt.UTC):%Y%m%dT%H%M%S}"
            )
            os.replace(self.manifest_path, aside)
            log.error("%s; moved it to %s and started a new manifest", exc, aside.name)
            return {}

    def _write_manifest(self, entries: dict[str, Entry]) -> None:
        doc = {"format": FORMAT, "models": {mid: entries[mid].as_dict() for mid in sorted(entries)}}
        atomic_write(
            self.manifest_path,
            json.dumps(doc, indent=1).encode("utf-8"),
            failpoint="store.manifest",
        )

    def _reload(self) -> bool:
        """Serve what the manifest lists; False when the manifest itself is unreadable."""
        for _ in range(5):
            stat = self._manifest_stat()
            try:
                entries = self._parse_manifest()
                ok = True
            except ValueError as exc:
                entries, ok, problem = {}, False, str(exc)
            models, errors = {}, {}
            for mid, entry in entries.items():
                try:
                    models[mid] = self._load(entry)
                except (OSError, ValueError, KeyError, TypeError) as exc:
                    errors[mid] = str(exc)
            # Another process may have replaced the manifest (and removed a file it listed)
            # while this one was reading: read again rather than refuse a model wrongly.
            if self._manifest_stat() == stat:
                break
        if not ok:
            log.error("%s; serving no stored model until it is replaced", problem)
        for mid, reason in errors.items():
            if self._errors.get(mid) != reason:
                log.error("refusing stored model %s: %s", mid, reason)
        self._entries, self._models, self._errors, self._stat = entries, models, errors, stat
        self._by_file = {e.file: models[m] for m, e in entries.items() if m in models}
        return ok

    def _file(self, entry: Entry) -> Path:
        """The path of ``entry``'s model file; ValueError for an entry that names anything
        but one of this model's files in the store (``../x``, an absolute path, another
        model's file, the manifest)."""
        name = _MODEL_FILE.match(entry.file)
        if (
            Path(entry.file).name != entry.file
            or name is None
            or name["id"] != entry.id
            or not MODEL_ID.match(entry.id)
        ):
            raise ValueError(
                f"its manifest entry names the file {entry.file!r}, which is not "
                f"a file of this store for model {entry.id!r} (expected "
                f"{entry.id}.<16 hex digits>.json)"
            )
        return self.root / entry.file

    def _remove(self, entry: Entry) -> None:
        """Remove the file of an entry that has left the manifest, if it is the store's."""
        try:
            path = self._file(entry)
        except ValueError as exc:
            log.error("model %s: %s; left it alone", entry.id, exc)
            return
        self._unlink(path)

    def _load(self, entry: Entry) -> IntentModel:
        path = self._file(entry)
        if entry.file in self._by_file:
            return self._by_file[entry.file]
        try:
            payload = path.read_bytes()
        except FileNotFoundError:
            raise ValueError(f"its file {entry.file} is missing") from None
        if hashlib.sha256(payload).hexdigest() != entry.sha256:
            raise ValueError(
                f"its file {entry.file} does not match the manifest's checksum "
                "(changed or truncated after it was stored)"
            )
        try:
            data = json.loads(payload)
        except ValueError as exc:
            raise ValueError(f"its file {entry.file} is not JSON: {exc}") from exc
        if not isinstance(data, dict):
            raise ValueError(f"its file {entry.file} is not a model document")
        model = self._loader(data)
        if model.id != entry.id:
            raise ValueError(f"its file {entry.file} holds model {model.id!r}")
        return model

    def _clean(self) -> None:
        """Remove temporary files and files no manifest entry points at (crash leftovers)."""
        listed = {e.file for e in self._entries.values()}
        for path in self.root.iterdir():
            name = path.name
            leftover = name.startswith(TMP_PREFIX) or (
                _MODEL_FILE.match(name) is not None and name not in listed
            )
            if leftover and path.is_file():
                log.info("removing leftover %s from the model store", name)
                self._unlink(path)

    @staticmethod
    def _unlink(path: Path) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)

"""The bundled CAD-120 sample's demonstrations, read-only: what one tries the service with
(the recognition page among others) before having recordings of one's own."""

from __future__ import annotations

import threading
from pathlib import Path

from service.api import mappers
from service.api import schemas as s
from service.api.problems import unknown
from service.data import SAMPLE_DEMOS
from service.demonstration import Demonstration


class SampleService:
    def __init__(self, folder: Path = SAMPLE_DEMOS) -> None:
        # Looked up by id in this listing, never joined onto the folder: a path parameter
        # cannot name a file outside it.
        self._files = {p.stem: p for p in sorted(folder.glob("*.json"))}
        self._lock = threading.Lock()
        self._listing: s.SampleList | None = None

    def list_samples(self) -> s.SampleList:
        # Validated once per process, on first use (a second or so for the whole sample), so
        # the listing says what /recognize will read; only the summaries are kept.
        with self._lock:
            if self._listing is None:
                summaries = []
                for path in self._files.values():
                    raw = path.read_bytes()
                    demo = Demonstration.model_validate_json(raw)
                    summaries.append(mappers.sample_summary(demo, len(raw)))
                self._listing = s.SampleList(samples=summaries)
            return self._listing

    def document(self, sample_id: str) -> bytes:
        """The demonstration/v1 file as it is bundled (glitches and all: /recognize reports
        what it repairs)."""
        path = self._files.get(sample_id)
        if path is None:
            raise unknown("sample", sample_id, self._files, "sample_id")
        return path.read_bytes()

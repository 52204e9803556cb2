"""The served worlds' bundled samples, read-only: what one tries the service with (the
recognition page among others) before having recordings of one's own."""

from __future__ import annotations

import threading
from collections.abc import Sequence

from service.api import mappers
from service.api import schemas as s
from service.api.problems import unknown
from service.data.loaders import detect_and_load
from service.demonstration import Demonstration
from service.worlds import World


class SampleService:
    def __init__(self, worlds: Sequence[World], models: Sequence[str]) -> None:
        """``worlds``' samples, each read by the model of the same position in ``models``
        (the default model for the first world, the world's sample model for the others)."""
        self._worlds = [(w, m) for w, m in zip(worlds, models, strict=True) if w.sample]
        self._lock = threading.Lock()
        # Looked up by id in this table, never joined onto a folder: a path parameter cannot
        # name a file outside the samples.
        self._documents: dict[str, bytes] | None = None
        self._listing: s.SampleList | None = None

    def _read(self) -> tuple[dict[str, bytes], s.SampleList]:
        # Read once per process, on first use (a second or so), so the listing says what
        # /recognize will read; only the documents and summaries are kept.
        with self._lock:
            if self._documents is None or self._listing is None:
                documents: dict[str, bytes] = {}
                summaries = []
                for world, model in self._worlds:
                    assert world.sample is not None, "only worlds with a sample are kept"
                    for demo, raw in _documents(world):
                        documents[demo.id] = raw
                        summaries.append(mappers.sample_summary(demo, len(raw), world, model))
                self._documents, self._listing = documents, s.SampleList(samples=summaries)
            return self._documents, self._listing

    def list_samples(self) -> s.SampleList:
        return self._read()[1]

    def document(self, sample_id: str) -> bytes:
        """The demonstration/v1 document (a JSON sample as it is bundled, glitches and all:
        /recognize reports what it repairs; another layout's as demonstration/v1)."""
        documents = self._read()[0]
        if sample_id not in documents:
            raise unknown("sample", sample_id, documents, "sample_id")
        return documents[sample_id]


def _documents(world: World) -> list[tuple[Demonstration, bytes]]:
    assert world.sample is not None
    report = detect_and_load(world.sample, world=world)
    out = []
    for demo in report.demonstrations:
        path, _ = report.origins.get(demo.id, (None, None))
        if path is not None and path.suffix == ".json":
            out.append((demo, path.read_bytes()))
        else:
            out.append((demo, demo.model_dump_json(by_alias=True, exclude_none=True).encode()))
    return out

"""The store in a folder on a local disk (:class:`FileStore`), the service's default: the
model store in ``<root>/`` (a manifest and one file per model), the jobs' records in
``<root>/jobs/`` and the streams' journal in ``<root>/streams/``, shared by the worker
processes that open the same folder."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from service.models import IntentModel
from service.store.disk import exclusive_flock
from service.store.interface import StreamLimits
from service.store.jobs import JobFolder
from service.store.models import ModelStore
from service.store.streams import StreamJournal


class FileStore:
    """A :class:`service.store.Store` in the folder ``root`` (created if need be).

    ``loader`` turns a stored model document into the model served (see
    :class:`ModelStore`); ``limits`` bound the open streams; ``refusal`` tells which
    exceptions a stream's block raises leave its follower as it was (see
    :class:`StreamJournal`)."""

    kind = "file"

    def __init__(
        self,
        root: Path,
        *,
        limits: StreamLimits,
        loader: Callable[[dict], IntentModel] = IntentModel.from_dict,
        refusal: Callable[[BaseException], bool] = lambda exc: False,
    ) -> None:
        self.root = Path(root)
        self._models = ModelStore(self.root, loader)
        self._jobs = JobFolder(self.root / "jobs")
        self._streams = StreamJournal(
            self.root / "streams",
            max_streams=limits.max_streams,
            idle=limits.idle,
            per_client=limits.per_client,
            refusal=refusal,
        )

    @property
    def models(self) -> ModelStore:
        return self._models

    @property
    def jobs(self) -> JobFolder:
        return self._jobs

    @property
    def streams(self) -> StreamJournal:
        return self._streams

    def reachable(self) -> dict[str, Any]:
        """The folder is there (a local disk's failures show as the writes' own errors)."""
        reachable = self.root.is_dir()
        status: dict[str, Any] = {"kind": self.kind, "reachable": reachable}
        if not reachable:
            status["detail"] = f"the folder {self.root} is gone"
        return status

    @contextmanager
    def lock(self, name: str) -> Iterator[None]:
        """An exclusive ``flock`` on ``<root>/.<name>.lock``."""
        with exclusive_flock(self.root / f".{name}.lock"):
            yield

    def close(self) -> None:
        """Nothing to release: this instance's lock in ``jobs/instances/``, which tells the
        other workers it is alive, is held until the process ends, however it ends."""

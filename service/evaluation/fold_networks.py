"""The MLNs an evaluation learns per fold, from that fold's training demonstrations only.

Each fold's networks are learned once and cached on disk, keyed by the training set's
content, the rule templates and the source of the evidence code, so a repeated evaluation
reuses them; several folds are learned at once, each in a process of its own.
:class:`HeldOutReaders` gives SCAE with the MLN learned without some groups of the evaluated
demonstrations.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from functools import partial
from multiprocessing import get_context
from pathlib import Path

from tqdm import tqdm

from mln_rules import RULES_DIR
from service.advisor.in_process import InProcessAdvisor
from service.advisor.mln.evidence import object_properties
from service.advisor.mln.from_demonstrations import evidence_version, learn_in_worker, learn_into
from service.advisor.mln.inference import MLNEngine
from service.advisor.ontology import OntologyKB
from service.advisor.reasoner import Reasoner
from service.demonstration import Demonstration
from service.scae.engine import SCAE


def _mln_cache_dir() -> Path:
    base = os.environ.get("AFFIRL_CACHE") or Path.home() / ".cache" / "affordance-irl"
    return Path(base) / "mln"


def fold_folder(training: Sequence[Demonstration]) -> Path:
    """Where the MLNs learned from ``training`` are cached: keyed by the training set's
    content, the rule templates and the source of the evidence code."""
    digest = hashlib.sha256()
    for demo in sorted(training, key=lambda d: d.id):
        parts = {"id", "objects", "segments", "relations"}
        if demo.frames:
            parts |= {"units", "frames"}
        digest.update(demo.model_dump_json(include=parts).encode())
    for name in ("action", "affordance"):
        digest.update((RULES_DIR / f"{name}.mln").read_bytes())
    digest.update(evidence_version().encode())
    return _mln_cache_dir() / digest.hexdigest()[:20]


def _is_learned(folder: Path) -> bool:
    # a cache entry appears whole (see learn_into); the affordance network is written last
    return (folder / "affordance.learned.mln").exists()


def _learn_fold_quietly(
    training: Sequence[Demonstration], properties: dict[str, list[str]], folder: Path
) -> None:
    """:func:`learn_in_worker`, leaving a fold without labelled segments to learn from to
    the caller, which reports it."""
    with contextlib.suppress(ValueError):
        learn_in_worker(training, properties, folder)


def learn_folds(
    ontology: OntologyKB,
    trainings: Sequence[Sequence[Demonstration]],
    jobs: int,
    progress: bool = True,
) -> None:
    """Learn, ``jobs`` at a time, the MLNs of the training sets not cached yet (each is an
    independent pracmln run of several minutes)."""
    missing = {}
    for training in trainings:
        folder = fold_folder(training)
        if not _is_learned(folder):
            missing[folder] = training
    if jobs < 2 or len(missing) < 2:
        return  # learned one after the other, when first asked for
    types = {o.type for training in missing.values() for d in training for o in d.objects}
    properties = {t: object_properties(ontology, t) for t in sorted(types)}
    # spawn: the worker starts clean, not as a copy of this process's threads and Java bridge
    with ProcessPoolExecutor(min(jobs, len(missing)), mp_context=get_context("spawn")) as pool:
        futures = [
            pool.submit(_learn_fold_quietly, training, properties, folder)
            for folder, training in missing.items()
        ]
        for future in tqdm(
            as_completed(futures),
            total=len(futures),
            unit="MLN",
            desc=f"learning MLNs ({min(jobs, len(missing))} at a time)",
            disable=not progress,
        ):
            future.result()


def learned_advisor(ontology: OntologyKB, training: Sequence[Demonstration]) -> InProcessAdvisor:
    """An Advisor whose MLNs are learned from ``training``'s labelled segments (cached on disk,
    see :func:`fold_folder`, so the same fold is learned once)."""
    folder = fold_folder(training)
    if not _is_learned(folder):
        learn_into(training, partial(object_properties, ontology), folder)
    return InProcessAdvisor.load(
        loader=lambda: Reasoner(
            ontology,
            MLNEngine.from_file(folder / "action.learned.mln"),
            MLNEngine.from_file(folder / "affordance.learned.mln"),
        )
    )


class HeldOutReaders:
    """SCAE with the MLN learned on every group of ``demos`` but some (``held_out``), each
    built once."""

    def __init__(
        self, ontology: OntologyKB, demos: Sequence[Demonstration], groups: list[list[int]]
    ) -> None:
        self.ontology = ontology
        self.demos = demos
        self.groups = groups
        self.group_of = {i: g for g, members in enumerate(groups) for i in members}
        self._readers: dict[frozenset[int], SCAE | None] = {}

    def training_without(self, held_out: frozenset[int]) -> list[Demonstration]:
        return [d for i, d in enumerate(self.demos) if self.group_of[i] not in held_out]

    def without(self, held_out: frozenset[int]) -> SCAE | None:
        """SCAE with the MLN learned on every group but ``held_out`` (None when that leaves
        no labelled segment to learn from)."""
        if held_out not in self._readers:
            try:
                advisor = learned_advisor(self.ontology, self.training_without(held_out))
                self._readers[held_out] = SCAE(advisor)
            except ValueError:
                self._readers[held_out] = None
        return self._readers[held_out]

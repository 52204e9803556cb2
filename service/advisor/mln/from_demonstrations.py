"""The Advisor's two networks learned from labelled demonstrations (``affirl learn-mln``).

The networks are asked, at recognition time, about SCAE's symbolic states (runs of unchanged
relations), which rarely contain a relation change and do not line up with the labelled
segments; learned from the labelled segments alone, they classify those states little better
than chance. So they learn from both: SCAE's states of each demonstration that carries
labelled segments and per-frame relations (given, or abstracted from its metric frames),
each labelled with the action and affordances of the labelled segment it overlaps most, and
the labelled segments themselves. Every state or segment is summarised with the frame before
it (how it was entered: approach, contact made...) and gives one training database of the
action network (all objects' relations, the previous action, the action) and one of the
affordance network per object whose affordance is labelled (CAD-120 labels object 1 only).
The weights are fitted by :func:`~service.advisor.mln.weight_learning.learn_weights`.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import shutil
import sys
import tempfile
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

from mln_rules import RULES_DIR
from service.advisor.mln import evidence as ev
from service.advisor.mln.weight_learning import learn_weights
from service.demonstration import Demonstration, RelationFrame
from service.domain import DEFAULT_BOUNDARIES, QDCBoundaries
from service.runtime import die_with_parent, single_threaded_blas
from service.scae import engine as scae_engine
from service.scae import summary as scae_summary
from service.scae.engine import DEFAULT_MIN_DURATION, SCAE
from service.scae.qdc import abstract_frames
from service.worlds import World, load_world

TRAINING_STATES = "both"  # "scae", "labelled" (the ground-truth segments) or "both"
STATE_NAMES = {
    "scae": "SCAE states",
    "labelled": "labelled segments",
    "both": "SCAE states and labelled segments",
}


def evidence_version() -> str:
    """What turns demonstrations into training databases (the states used and the source of
    the code that summarises them and writes their evidence), for the learned-MLN cache key:
    changing that code cannot silently reuse MLNs learned from the old evidence."""
    digest = hashlib.sha256(TRAINING_STATES.encode())
    for module in (ev, scae_summary, scae_engine, sys.modules[__name__]):
        digest.update(inspect.getsource(module).encode())
    return digest.hexdigest()[:16]


@dataclass
class TrainingSet:
    action: list[list[str]]
    affordance: list[list[str]]
    domains: dict[str, dict[str, list[str]]]  # network -> domain -> constants
    n_demonstrations: int


def _positive(literals: Sequence[str]) -> list[str]:
    # Learning databases are closed-world: what is not stated true is false.
    return [lit for lit in literals if not lit.startswith("!")]


def _relations(
    demo: Demonstration, boundaries: Mapping[str, QDCBoundaries]
) -> list[RelationFrame] | None:
    """The demonstration's relations, or those SCAE abstracts from its metric frames."""
    if demo.relations:
        return list(demo.relations)
    if demo.frames:
        return abstract_frames(demo.frames, demo.object_ids, boundaries[demo.units])
    return None


def _labelled(demo: Demonstration, start: int, end: int):
    """The labelled segment overlapping frames [start, end] most (None if none does)."""
    best, overlap = None, 0
    for seg in demo.segments or ():
        n = min(end, seg.end) - max(start, seg.start) + 1
        if n > overlap:
            best, overlap = seg, n
    return best


def training_set(
    demos: Sequence[Demonstration],
    properties: Callable[[str], list[str]],
    boundaries: Mapping[str, QDCBoundaries] = DEFAULT_BOUNDARIES,
    min_duration: int = DEFAULT_MIN_DURATION,
    states: str = TRAINING_STATES,
    world: World | None = None,
) -> TrainingSet:
    """Training databases from the labelled demonstrations that have relations or frames,
    over the names of ``world`` (default: CAD-120's)."""
    world = world or load_world()
    action_dbs: list[list[str]] = []
    affordance_dbs: list[list[str]] = []
    domain_props: set[str] = set()
    used = max_objects = 0
    for demo in demos:
        relations = _relations(demo, boundaries) if demo.segments else None
        if not relations:
            continue
        used += 1
        # the windows SCAE summarises at recognition, over the objects it keeps there
        scae = SCAE(min_duration=min_duration)
        objects, spans, summaries = scae.windows(demo, relations)
        max_objects = max(max_objects, len(objects))
        props = {o: properties(t) for o, t in objects.items()}
        domain_props |= {p for ps in props.values() for p in ps}
        chains = []  # (labelled segments, summaries), one per segmentation learned from
        if states in ("scae", "both"):
            chains.append(([_labelled(demo, start, end) for start, end in spans], summaries))
        if states in ("labelled", "both"):
            segments = demo.segments or []
            labelled = scae.windows(demo, relations, [(seg.start, seg.end) for seg in segments])
            chains.append((segments, labelled[2]))
        for labels, window_summaries in chains:
            previous = None
            for seg, summary in zip(labels, window_summaries, strict=True):
                if seg is None or summary is None:
                    continue
                literals, _ = ev.action_evidence(summary.objects, props, previous, world)
                action_dbs.append(_positive(literals) + [f"action({ev.constant(seg.action)})"])
                for obj, label in seg.affordances.items():
                    if obj not in summary.objects:
                        continue  # an object the activity does not handle
                    literals, _ = ev.affordance_evidence(
                        summary.objects[obj], props[obj], seg.action, world
                    )
                    affordance_dbs.append(
                        _positive(literals)
                        + [f"affordance({ev.FOCUS_OBJECT},{ev.constant(label)})"]
                    )
                previous = seg.action
    properties_domain = {"property": sorted(domain_props)}
    domains = {
        "action": ev.base_domains("action", world)
        | properties_domain
        | {"obj": [f"Obj{i + 1}" for i in range(max_objects)]},
        "affordance": ev.base_domains("affordance", world)
        | properties_domain
        | {"obj": [ev.FOCUS_OBJECT]},
    }
    return TrainingSet(action_dbs, affordance_dbs, domains, used)


def learn_network(
    name: str,
    databases: Sequence[Sequence[str]],
    domains: Mapping[str, Sequence[str]],
    templates_dir: str | Path = RULES_DIR,
    prior_stdev: float = 2.0,
    max_iter: int = 150,
    *,
    naive: bool = False,
) -> str:
    """The learned ``.mln`` text of one network (``action`` or ``affordance``)."""
    # Discriminative pseudo-likelihood of the query predicate only: the evidence is always
    # given at inference, and modelling it too costs pracmln an order of magnitude more. The
    # Gaussian prior keeps weights finite on separable data.
    return learn_weights(
        Path(templates_dir) / f"{name}.mln",
        databases,
        domains,
        method="DBPLL_CG",
        qpreds=[name],
        prior_stdev=prior_stdev,
        maxiter=max_iter,
        gtol=1e-3,
        naive=naive,
    )


def learn(
    demos: Sequence[Demonstration],
    properties: Callable[[str], list[str]],
    out_dir: str | Path,
    templates_dir: str | Path | None = None,
    prior_stdev: float = 2.0,
    max_iter: int = 150,
    world: World | None = None,
) -> dict[str, Path]:
    """Learn both networks and write ``action.learned.mln`` and ``affordance.learned.mln``
    (over the names of ``world``, default CAD-120's; the formulas of ``templates_dir``,
    default the world's)."""
    world = world or load_world()
    templates_dir = templates_dir or world.templates_dir
    data = training_set(demos, properties, world=world)
    if not data.action:
        raise ValueError(
            "no labelled segments with per-frame relations to learn from: the MLN needs "
            "demonstrations that carry `segments` and `relations` (or metric `frames`)"
        )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = {}
    for name, dbs in (("action", data.action), ("affordance", data.affordance)):
        text = learn_network(name, dbs, data.domains[name], templates_dir, prior_stdev, max_iter)
        path = out / f"{name}.learned.mln"
        path.write_text(
            f"// learned from {len(dbs)} databases ({STATE_NAMES[TRAINING_STATES]}) of "
            f"{data.n_demonstrations} labelled demonstrations\n{text}"
        )
        written[name] = path
    return written


def learn_into(
    training: Sequence[Demonstration], properties: Callable[[str], list[str]], folder: Path
) -> None:
    """Learn both MLNs into a fresh folder and rename it to ``folder``, so a cache entry is
    always complete (another process may finish the same fold first)."""
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="mln-", dir=folder.parent))
    learn(training, properties, out_dir=work)
    if folder.exists():
        shutil.rmtree(work)
    else:
        work.rename(folder)


def learn_in_worker(
    training: Sequence[Demonstration], properties: dict[str, list[str]], folder: Path
) -> None:
    """:func:`learn_into` in a worker process: one BLAS thread (the workers share the CPUs),
    ``properties`` as a dict (a worker's arguments are pickled)."""
    single_threaded_blas()
    learn_into(training, properties.__getitem__, folder)


def learn_apart(
    training: Sequence[Demonstration], properties: dict[str, list[str]], folder: Path
) -> None:
    """:func:`learn_into` in a process of its own (spawned: it starts clean), so pracmln's
    learning, neither thread-safe nor short, stays off the caller's threads (a service
    answering requests). ``properties``: each object type's MLN property constants. Raises
    the ValueError of a training set without labelled segments with relations. The process
    ends with the caller's, however that ends (:func:`die_with_parent`)."""
    with ProcessPoolExecutor(
        1, mp_context=get_context("spawn"), initializer=die_with_parent, initargs=(os.getpid(),)
    ) as pool:
        pool.submit(learn_in_worker, training, properties, folder).result()

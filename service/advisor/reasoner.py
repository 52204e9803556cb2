"""The Advisor's reasoning: what the State and Action advice of the paper (section 5.2.1)
need of O-PrO and the MLNs, behind one object.

- State advice As: the QDC vocabulary and region boundaries SCAE abstracts with.
- Action advice Aa: MLN marginals of a segment's base action and of each object's affordance.

(The Reward advice Ar and the Intent advice Ai are numerical, :mod:`irl.advice`: the
Advisor gives them without reasoning.)

It is the only part of the system that reaches the ontology (owlready2/HermiT) and the MLN
engine (pracmln). SCAE and the learner do not ask it directly: they ask the Advisor
(:class:`service.domain.Advisor`), which the in-process Advisor
(:class:`service.advisor.in_process.InProcessAdvisor`) answers with a :class:`Reasoner`.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from pathlib import Path

from service.advisor.mln import evidence as ev
from service.advisor.mln.inference import MLNEngine
from service.advisor.ontology import ObjectKnowledge, OntologyKB
from service.demonstration import Demonstration
from service.domain import (
    DEFAULT_BOUNDARIES,
    ActionAdvice,
    QDCBoundaries,
    SegmentSummary,
    StateAdvice,
)
from service.scae.engine import LevelUnavailable
from service.vocabulary import QDC
from service.worlds import World


def offered_only(marginals: Mapping[str, float], offered: frozenset[str]) -> dict[str, float]:
    """An object's affordance marginals conditioned on what its type offers (O-PrO's
    ``opro:affords``): a cloth is not openable, a microwave not movable, whatever the
    relations look like. The affordance network has one query variable per object, so
    conditioning its posterior on this hard knowledge is zeroing the rest and renormalising.
    A type the ontology says nothing about (``offered`` empty) keeps the MLN's answer."""
    if not offered:
        return dict(marginals)
    kept = {f: (p if f in offered else 0.0) for f, p in marginals.items()}
    total = sum(kept.values())
    if total <= 0:  # the MLN gave every offered affordance probability 0
        kept = {f: float(f in offered) for f in marginals}
        total = sum(kept.values()) or 1.0
    return {f: p / total for f, p in kept.items()}


def unoffered_labels(demos: Sequence[Demonstration], ontology: OntologyKB) -> list[str]:
    """Labelled affordances that O-PrO says the object's type does not offer, one message
    each: the MLN still learns from them, but :func:`offered_only` rules them out at every
    inference, so the Advisor never gives them."""
    problems = []
    for demo in demos:
        types = demo.object_types
        for seg in demo.segments or []:
            for obj, label in seg.affordances.items():
                offered = ontology.object(types[obj]).affordances
                if offered and label not in offered:
                    problems.append(
                        f"{demo.id} frames {seg.start}-{seg.end}: {obj} ({types[obj]}) is "
                        f"labelled {label}, which O-PrO says a {types[obj]} does not offer; "
                        f'the Advisor will not infer it (add opro:affords "{label}" to one '
                        f"of its classes, e.g. in an extra OWL file)"
                    )
    return problems


class Reasoner:
    """O-PrO reasoned by HermiT and the two learned MLNs, asked synchronously (not
    thread-safe: :class:`service.advisor.in_process.InProcessAdvisor` serialises the calls)."""

    def __init__(
        self,
        ontology: OntologyKB,
        action_engine: MLNEngine | None,
        affordance_engine: MLNEngine | None,
        boundaries: Mapping[str, QDCBoundaries] | None = None,
    ) -> None:
        self.ontology = ontology
        self.action_engine = action_engine
        self.affordance_engine = affordance_engine
        self.boundaries = dict(boundaries or DEFAULT_BOUNDARIES)
        self._properties: dict[str, list[str]] = {}
        self.action_mass_floor = 0.1
        # Whole Action advices by canonical segment: qualitative abstraction makes the same
        # (objects, summary, previous action) recur across segments and demonstrations.
        self._advice: OrderedDict[tuple, ActionAdvice] = OrderedDict()
        self._advice_lock = threading.Lock()

    @classmethod
    def load(
        cls,
        *,
        extra_owl: Sequence[str | Path] = (),
        world: World | str | Path | None = None,
        rules_dir: str | Path | None = None,
        time_limit_s: float = 10.0,
        cache_size: int = 4096,
        ontology: OntologyKB | None = None,
    ) -> Reasoner:
        """The ``world``'s ontology (default: CAD-120's) reasoned once with HermiT (or
        ``ontology``, already reasoned) and the learned MLNs from ``rules_dir`` (default: the
        world's); each MLN keeps the answers of its last ``cache_size`` distinct queries."""
        kb = ontology or OntologyKB.load(extra_owl, world=world)
        rules = Path(rules_dir) if rules_dir else kb.world.rules_dir
        paths = [rules / f"{name}.learned.mln" for name in ("action", "affordance")]
        missing = [p for p in paths if not p.exists()]
        if rules_dir and missing:
            raise FileNotFoundError(
                f"{missing[0]} is missing: learn it with `affirl learn-mln DATA --out {rules}`"
            )
        if missing:
            # a world whose demonstrations are labelled segments only (Breakfast) has no
            # relations to learn the networks from: its Advisor reasons the ontology alone
            return cls(kb, None, None)
        action, affordance = (
            MLNEngine.from_file(p, time_limit_s=time_limit_s, cache_size=cache_size) for p in paths
        )
        return cls(kb, action, affordance)

    # -- As ---------------------------------------------------------------------------------
    def state_advice(self, unit: str = "m") -> StateAdvice:
        if unit not in self.boundaries:
            known = sorted(self.boundaries)
            raise ValueError(f"no QDC boundaries for unit {unit!r}; known: {known}")
        return StateAdvice(QDC, self.boundaries[unit])

    # -- background knowledge ---------------------------------------------------------------
    def object_knowledge(self, object_type: str) -> ObjectKnowledge:
        return self.ontology.object(object_type)

    def object_use(self, object_type: str) -> str:
        """What the reward features call an object of that type: its use, the affordances
        O-PrO says it offers (:meth:`service.worlds.World.use_of`), so that types of the
        same use are one to the recognizer."""
        return self.ontology.world.use_of(self.ontology.object(object_type).affordances)

    def properties(self, object_type: str) -> list[str]:
        """A type's inferred O-PrO classes as MLN constants (memoised: the ontology is fixed)."""
        if object_type not in self._properties:
            self._properties[object_type] = ev.object_properties(self.ontology, object_type)
        return self._properties[object_type]

    # -- Aa ---------------------------------------------------------------------------------
    def action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None = None,
    ) -> ActionAdvice:
        """MLN marginals for the segment's base action, then for each object's affordance
        given the action (a cascade: each ground network stays small enough for exact
        inference), restricted to the affordances O-PrO says the object's type offers."""
        began = time.perf_counter()
        key = (tuple(sorted(objects.items())), summary.key(), previous_action)
        with self._advice_lock:
            hit = self._advice.get(key)
            if hit is not None:
                self._advice.move_to_end(key)
        if hit is not None:
            return hit.copy(seconds=time.perf_counter() - began, cached=True)
        advice = self._infer_action_advice(objects, summary, previous_action, began)
        if self.action_engine is not None and self.action_engine.cache_size:
            with self._advice_lock:
                self._advice[key] = advice
                while len(self._advice) > self.action_engine.cache_size:
                    self._advice.popitem(last=False)
        return advice.copy()

    def _infer_action_advice(
        self,
        objects: Mapping[str, str],
        summary: SegmentSummary,
        previous_action: str | None,
        began: float,
    ) -> ActionAdvice:
        world = self.ontology.world
        if self.action_engine is None or self.affordance_engine is None:
            raise LevelUnavailable(
                f"the {world.name} world has no learned MLNs ({world.rules_dir}/"
                "action.learned.mln): its demonstrations are read at the symbolic level only "
                "(learn them from labelled segments with relations: affirl learn-mln)"
            )
        props = {o: self.properties(t) for o, t in objects.items()}
        offered = {o: self.ontology.object(t).affordances for o, t in objects.items()}
        literals, domains = ev.action_evidence(summary.objects, props, previous_action, world)
        result = self.action_engine.infer(literals, ["action"], domains)
        actions = ev.action_marginals(result.marginals, world)
        # Affordances are conditioned on each action that is not negligible and mixed by
        # its probability, so an uncertain action makes uncertain affordances.
        likely = {a: p for a, p in actions.items() if p >= self.action_mass_floor}
        likely = likely or {max(actions, key=actions.__getitem__): 1.0}
        total = sum(likely.values())
        cached = result.cached
        affordances = {}
        for obj, obj_summary in summary.objects.items():
            mixed: dict[str, float] = {}
            for action, p in likely.items():
                literals, domains = ev.affordance_evidence(obj_summary, props[obj], action, world)
                res = self.affordance_engine.infer(literals, ["affordance"], domains)
                cached = cached and res.cached
                marginals = offered_only(
                    ev.affordance_marginals(res.marginals, world), offered[obj]
                )
                for aff, q in marginals.items():
                    mixed[aff] = mixed.get(aff, 0.0) + p / total * q
            affordances[obj] = mixed
        return ActionAdvice(actions, affordances, time.perf_counter() - began, cached)

    def cache_clear(self) -> None:
        """Forget cached Action advices and MLN answers."""
        with self._advice_lock:
            self._advice.clear()
        for engine in (self.action_engine, self.affordance_engine):
            if engine is not None:
                engine.cache_clear()

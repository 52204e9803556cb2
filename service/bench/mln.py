"""MLN costs on the bundled sample. Queries, on real segment summaries: the Action advice
cold and cached, and single action queries through the adapter (cold, cached) beside the
naive use of pracmln (a fresh ``MLNQuery`` with default MC-SAT per query). Weight learning, on
the training databases ``affirl learn-mln`` builds: the adapter's (equal databases grounded
once and counted, the pseudo-likelihood vectorised) beside pracmln's own ``MLN.learn``."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

from service.advisor.mln import evidence as mln_evidence
from service.advisor.mln import from_demonstrations
from service.advisor.ontology import OntologyKB
from service.advisor.reasoner import Reasoner
from service.demonstration import Demonstration
from service.domain import SegmentSummary
from service.scae.engine import SCAE

from .timing import Timing, durations


def segments(demos: Sequence[Demonstration], limit: int) -> list[tuple[dict, SegmentSummary]]:
    """The first ``limit`` SCAE segments (objects and summary, as recognition summarises
    them) of the demonstrations."""
    out = []
    for demo in demos:
        if not demo.relations:
            continue
        objects, summaries = SCAE().states(demo, list(demo.relations))
        out += [(objects, summary) for summary in summaries]
    return out[:limit]


def action_advice_costs(
    advisor: Reasoner, segs: Sequence[tuple[dict, SegmentSummary]]
) -> list[Timing]:
    """The whole Action advice (an action query, then the affordance queries of every
    object), cold (empty caches) and cached (the same evidence again)."""

    def advise(seg: tuple[dict, SegmentSummary]) -> None:
        advisor.action_advice(*seg)

    cold = durations(segs, advise, before=advisor.cache_clear)
    durations(segs, advise)  # fill the caches
    return [
        Timing.of("action advice, cold (MLN caches empty)", cold),
        Timing.of("action advice, cached", durations(segs, advise)),
    ]


def action_query_costs(
    advisor: Reasoner, segs: Sequence[tuple[dict, SegmentSummary]], naive_limit: int
) -> list[Timing]:
    """One action query per segment: the adapter cold and cached, and naive pracmln on the
    first ``naive_limit`` segments (it takes seconds a query)."""
    engine = advisor.action_engine
    assert engine is not None, "CAD-120's world has learned MLNs"
    world = advisor.ontology.world
    evidence = []
    for objects, summary in segs:
        props = {o: advisor.properties(t) for o, t in objects.items()}
        evidence.append(mln_evidence.action_evidence(summary.objects, props, None, world))

    def adapter(item: tuple) -> None:
        engine.infer(item[0], ["action"], item[1])

    cold = durations(evidence, adapter, before=engine.cache_clear)
    durations(evidence, adapter)
    cached = durations(evidence, adapter)
    naive = durations(
        evidence[:naive_limit], lambda item: engine.naive_infer(item[0], ["action"], item[1])
    )
    return [
        Timing.of("action query, adapter cold", cold),
        Timing.of("action query, adapter cached", cached),
        Timing.of("action query, naive pracmln (MLNQuery, MC-SAT)", naive),
    ]


def _learn_into(
    texts: dict[bool, str], name: str, dbs: list[list[str]], domains: dict, naive: bool
) -> None:
    texts[naive] = from_demonstrations.learn_network(name, dbs, domains, naive=naive)


@dataclass(frozen=True)
class LearningCost:
    """One network learned both ways from the same databases."""

    network: str
    databases: int
    adapter: Timing
    naive: Timing
    same_weights: bool


def learning_costs(
    ontology: OntologyKB, demos: Sequence[Demonstration], n_demos: int, rounds: int
) -> list[LearningCost]:
    """Learning each network from the training databases of the first ``n_demos`` labelled
    demonstrations with relations, ``rounds`` times each way."""
    labelled = [d for d in demos if d.segments and d.relations][:n_demos]
    data = from_demonstrations.training_set(
        labelled, partial(mln_evidence.object_properties, ontology)
    )
    costs = []
    for name, dbs in (("action", data.action), ("affordance", data.affordance)):
        texts: dict[bool, str] = {}
        learn = partial(_learn_into, texts, name, dbs, data.domains[name])
        adapter, naive = (
            Timing.of(f"learn {name} network, {how}", durations([flag] * rounds, learn))
            for flag, how in ((False, "adapter"), (True, "naive pracmln (MLN.learn)"))
        )
        # The first line names the method and counts databases; the weights follow it.
        same = texts[False].split("\n", 1)[1] == texts[True].split("\n", 1)[1]
        costs.append(LearningCost(name, len(dbs), adapter, naive, same))
    return costs

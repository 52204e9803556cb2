"""MLN query costs on real segment summaries of the bundled sample: the Action advice cold
and cached, and single action queries through the adapter (cold, cached) beside the naive use
of pracmln (a fresh ``MLNQuery`` with default MC-SAT per query)."""

from __future__ import annotations

from collections.abc import Sequence

from service.advisor import mln_evidence as ev
from service.advisor.advisor import Advisor
from service.demonstration import Demonstration
from service.scae.engine import DEFAULT_MIN_DURATION
from service.scae.summary import RelationTracks, SegmentSummary, segment_spans, span_summaries

from .timing import Timing, durations


def segments(demos: Sequence[Demonstration], limit: int) -> list[tuple[dict, SegmentSummary]]:
    """The first ``limit`` SCAE segments (objects and summary, as recognition summarises
    them) of the demonstrations."""
    out = []
    for demo in demos:
        if not demo.relations:
            continue
        tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
        spans = segment_spans(tracks, DEFAULT_MIN_DURATION)
        out += [(demo.object_types, summary) for summary in span_summaries(tracks, spans)
                if summary is not None]
    return out[:limit]


def action_advice_costs(advisor: Advisor, segs: Sequence[tuple[dict, SegmentSummary]]
                        ) -> list[Timing]:
    """The whole Action advice (an action query, then the affordance queries of every
    object), cold (empty caches) and cached (the same evidence again)."""
    def advise(seg: tuple[dict, SegmentSummary]) -> None:
        advisor.action_advice(*seg)

    cold = durations(segs, advise, before=advisor.cache_clear)
    durations(segs, advise)  # fill the caches
    return [Timing.of("action advice, cold (MLN caches empty)", cold),
            Timing.of("action advice, cached", durations(segs, advise))]


def action_query_costs(advisor: Advisor, segs: Sequence[tuple[dict, SegmentSummary]],
                       naive_limit: int) -> list[Timing]:
    """One action query per segment: the adapter cold and cached, and naive pracmln on the
    first ``naive_limit`` segments (it takes seconds a query)."""
    engine = advisor.action_engine
    evidence = []
    for objects, summary in segs:
        props = {o: advisor.properties(t) for o, t in objects.items()}
        evidence.append(ev.action_evidence(summary.objects, props, None))

    def adapter(item: tuple) -> None:
        engine.infer(item[0], ["action"], item[1])

    cold = durations(evidence, adapter, before=engine.cache_clear)
    durations(evidence, adapter)
    cached = durations(evidence, adapter)
    naive = durations(evidence[:naive_limit],
                   lambda item: engine.naive_infer(item[0], ["action"], item[1]))
    return [Timing.of("action query, adapter cold", cold),
            Timing.of("action query, adapter cached", cached),
            Timing.of("action query, naive pracmln (MLNQuery, MC-SAT)", naive)]

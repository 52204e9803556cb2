"""Benchmarks (``affirl bench``): medians and spreads measured side by side in one run."""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass

from service.advisor.advisor import Advisor
from service.demonstration import Demonstration
from service.scae.summary import RelationTracks, SegmentSummary, segment_spans, summarise


@dataclass(frozen=True)
class Timing:
    name: str
    median_s: float
    p10_s: float
    p90_s: float
    n: int

    @classmethod
    def of(cls, name: str, samples: Sequence[float]) -> Timing:
        ordered = sorted(samples)
        pick = lambda q: ordered[min(len(ordered) - 1, int(q * len(ordered)))]  # noqa: E731
        return cls(name, statistics.median(ordered), pick(0.1), pick(0.9), len(ordered))

    def row(self) -> str:
        return (f"{self.name:<44}{1e3 * self.median_s:>10.3f} ms  "
                f"[p10 {1e3 * self.p10_s:.3f}, p90 {1e3 * self.p90_s:.3f}]  n={self.n}")


def _segments(demos: Sequence[Demonstration], limit: int) -> list[tuple[dict, SegmentSummary]]:
    out = []
    for demo in demos:
        if not demo.relations:
            continue
        tracks = RelationTracks.from_relations(demo.relations, demo.object_ids)
        for start, end in segment_spans(tracks, 10):
            out.append((demo.object_types, summarise(tracks.window(start, end))))
    return out[:limit]


def mln_query_costs(
    advisor: Advisor, demos: Sequence[Demonstration], limit: int = 60
) -> list[Timing]:
    """Action advice (one action query plus the affordance queries of every object) on real
    segment summaries: cold (empty caches) and cached (the same evidence again)."""
    segments = _segments(demos, limit)

    def run(clear: bool) -> list[float]:
        samples = []
        for objects, summary in segments:
            if clear:
                advisor.action_engine.cache_clear()
                advisor.affordance_engine.cache_clear()
            began = time.perf_counter()
            advisor.action_advice(objects, summary)
            samples.append(time.perf_counter() - began)
        return samples

    cold = run(clear=True)
    run(clear=False)  # fill the caches
    cached = run(clear=False)
    return [Timing.of("action advice, cold (MLN caches empty)", cold),
            Timing.of("action advice, cached", cached)]


def ratio(slow: Timing, fast: Timing) -> float:
    return slow.median_s / fast.median_s if fast.median_s else float("inf")

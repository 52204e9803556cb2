"""Latency summaries: medians and spreads, with the tail percentiles a service is judged by."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Timing:
    name: str
    median_s: float
    p10_s: float
    p90_s: float
    p99_s: float
    n: int

    @classmethod
    def of(cls, name: str, samples: Sequence[float]) -> Timing:
        if not samples:
            raise ValueError(f"no samples for {name!r}")
        ordered = sorted(samples)

        def pick(q: float) -> float:  # nearest rank
            return ordered[min(len(ordered) - 1, max(0, round(q * len(ordered)) - 1))]

        return cls(name, statistics.median(ordered), pick(0.1), pick(0.9), pick(0.99), len(ordered))

    def row(self) -> str:
        ms = lambda s: f"{1e3 * s:.3f}"  # noqa: E731
        return (
            f"{self.name:<72}p50 {ms(self.median_s):>9} ms  p99 {ms(self.p99_s):>9} ms  "
            f"[p10 {ms(self.p10_s)}, p90 {ms(self.p90_s)}]  n={self.n}"
        )

    def as_dict(self) -> dict:
        return asdict(self)


def ratio(slow: Timing, fast: Timing) -> float:
    """How many times faster ``fast`` is, by medians."""
    return slow.median_s / fast.median_s if fast.median_s else float("inf")


def durations(
    items: Sequence, call: Callable, rounds: int = 1, before: Callable[[], None] | None = None
) -> list[float]:
    """Seconds of ``call(item)`` for every item, ``rounds`` times; ``before`` runs untimed
    ahead of each call (e.g. to empty a cache)."""
    samples = []
    for _ in range(rounds):
        for item in items:
            if before is not None:
                before()
            began = time.perf_counter()
            call(item)
            samples.append(time.perf_counter() - began)
    return samples

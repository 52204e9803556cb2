"""Process-wide settings that every entry point (the command line, the app factory) applies."""

from __future__ import annotations

import gc

from threadpoolctl import threadpool_limits


def single_threaded_blas() -> None:
    """Keep BLAS/LAPACK to one thread.

    The numerical work is many tiny dense operations (soft value iteration and L-BFGS-B on
    CA-MDPs of tens of states), where a multi-threaded BLAS spends longer waking and spinning
    its threads than computing (docs/benchmarks.md has the measurement). Concurrency comes
    from uvicorn workers and concurrent requests instead.
    """
    threadpool_limits(limits=1, user_api="blas")


def freeze_loaded_objects() -> None:
    """Exempt everything loaded so far from the cyclic garbage collector's scans.

    What a service loads at start-up (the reasoned ontology, pracmln's parsed networks, the
    models) lives as long as the process, and every full collection would traverse all of it,
    the pauses that made ``/recognize``'s p99 (docs/benchmarks.md). Frozen, a full collection
    scans only what requests create. Reference counting still frees frozen objects; only
    cycles among them stay.
    """
    gc.collect()
    gc.freeze()

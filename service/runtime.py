"""Process-wide settings that every entry point (the command line, the app factory) applies."""

from __future__ import annotations

from threadpoolctl import threadpool_limits


def single_threaded_blas() -> None:
    """Keep BLAS/LAPACK to one thread.

    The numerical work is many tiny dense operations (soft value iteration and L-BFGS-B on
    CA-MDPs of tens of states), where a multi-threaded BLAS spends longer waking and spinning
    its threads than computing: recognising the sample's demonstrations in-process took a
    median of ~90 ms with OpenBLAS's two threads on this 2-core machine under load and ~16 ms
    with one. Concurrency comes from uvicorn workers and concurrent requests instead.
    """
    threadpool_limits(limits=1, user_api="blas")

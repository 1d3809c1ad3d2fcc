"""How many threads the linear algebra library (OpenBLAS under numpy and scipy) may use in this process.

The engine's matrices are small (a full car with its road filters: 14-62 states), and a server runs
several processes at once (gunicorn's workers, their threads, the jobs). OpenBLAS's default, one
thread a core, then costs more than it gives: the full car's coherent-road measures took 2.4-2.5 ms
wall and 3.4-3.6 ms of CPU with two threads, 2.0-2.4 ms and 2.0-2.3 ms with one, on this 2-core
machine at load 2 (benchmarks/bench_car.py, 2026-12-18). The app, its workers and the jobs they
fork take :attr:`background.settings.Settings.blas_threads` (``INERTERLAB_BLAS_THREADS``, default 1;
0 leaves the library's own default). Through threadpoolctl, which finds the library numpy loaded.

Every process of InerterLab takes the same setting (:func:`follow_settings`: the app, the command
line, the Celery workers through the app, the test processes): the thread count changes the order of
BLAS's sums, so a catalogue answer a worker computed and one computed here agree to the last bit only
when both ran with the same count (the production tests compare them exactly).
"""

from __future__ import annotations

import functools

from threadpoolctl import threadpool_info, threadpool_limits


def limit_blas_threads(threads: int) -> int | None:
    """Limit the BLAS library's threads in this process (and the processes it forks) to ``threads``.

    Parameters
    ----------
    threads : int
        Most threads [-] a BLAS call may use; 0 leaves the library's default.

    Returns
    -------
    int or None
        The threads the BLAS library now uses (the fewest of its libraries), None when none is found.
    """
    import numpy  # noqa: F401  (loads the BLAS library threadpoolctl looks for)

    if threads > 0:
        threadpool_limits(limits=threads, user_api="blas")
    return blas_threads()


def blas_threads() -> int | None:
    """The threads the process's BLAS library uses now (the fewest of them; None when none is loaded)."""
    counts = [pool["num_threads"] for pool in threadpool_info() if pool.get("user_api") == "blas"]
    return min(counts) if counts else None


@functools.cache
def follow_settings() -> int | None:
    """Apply ``INERTERLAB_BLAS_THREADS`` (:func:`background.settings.settings`) once a process; the threads in force."""
    from background.settings import settings

    return limit_blas_threads(settings().blas_threads)

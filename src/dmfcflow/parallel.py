"""Worker processes inside one workflow job, with results that do not depend on them.

A job given ``threads: 2`` by Snakemake gets ``OPENBLAS_NUM_THREADS=2`` (and the other
BLAS/OpenMP thread variables), and two BLAS threads split some reductions differently,
which changes last digits (e.g. SLSQP steps). A job that uses its cores for worker
processes instead calls :func:`single_blas_thread` before numpy is imported, so that
the job process and every worker run BLAS on one thread, as a one-thread job does; then
:func:`map_processes` gives the same results for any number of processes.

This module imports nothing numeric, so that a script can call
:func:`single_blas_thread` first.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Sequence

#: The variables Snakemake sets to a job's thread count (snakemake/shell.py).
BLAS_THREAD_VARIABLES: tuple[str, ...] = (
    "OMP_NUM_THREADS",
    "GOTO_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


#: Forked workers only on Linux: on macOS, numpy's Accelerate BLAS is not safe to use
#: after a fork, so the work runs in the job's process there (same results, one core).
FORK_SAFE = sys.platform.startswith("linux")


def single_blas_thread() -> None:
    """Set every BLAS/OpenMP thread variable to 1 for this process and its children.

    Must run before numpy is imported: a BLAS library reads them once, at load."""
    if "numpy" in sys.modules:
        raise RuntimeError(
            "single_blas_thread() must run before numpy is imported (call it first in the script)"
        )
    for name in BLAS_THREAD_VARIABLES:
        os.environ[name] = "1"


def map_processes(fn: Callable, items: Iterable, processes: int) -> list:
    """``[fn(item) for item in items]``, in order, on up to ``processes`` forked workers.

    ``processes <= 1`` (or a single item) runs in this process, as does every call where
    forking is not safe (:data:`FORK_SAFE`). Workers are forked, so
    ``fn`` and the items need not be picklable beyond what a fork copies; the results
    travel back pickled. Every worker inherits this process's BLAS thread count (see
    :func:`single_blas_thread`) and its log handlers."""
    items = list(items)
    processes = min(int(processes), len(items))
    if processes <= 1 or not FORK_SAFE:
        return [fn(item) for item in items]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    sys.stdout.flush()  # a fork copies unwritten buffers (the job log among them)
    sys.stderr.flush()
    global _WORK
    _WORK = (fn, items)  # forked workers inherit it; only indices are pickled
    try:
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=processes, mp_context=context) as pool:
            return list(pool.map(_call, range(len(items))))
    finally:
        _WORK = None


_WORK: tuple[Callable, Sequence] | None = None


def _call(index: int):
    fn, items = _WORK
    return fn(items[index])

"""Worker processes inside a job (dmfcflow.parallel): results in item order, the same as
in one process, worker errors raised in the job, and the BLAS pin refused once numpy is
loaded (it would then be silently ineffective)."""

import os
import subprocess
import sys

import pytest

from dmfcflow.parallel import BLAS_THREAD_VARIABLES, map_processes, single_blas_thread


def _square_and_pid(x):
    return x * x, os.getpid()


def test_results_in_order_from_other_processes():
    results = map_processes(_square_and_pid, range(7), 2)
    assert [r[0] for r in results] == [x * x for x in range(7)]
    assert {r[1] for r in results} - {os.getpid()}  # not run here


def test_one_process_runs_here():
    results = map_processes(_square_and_pid, range(3), 1)
    assert {r[1] for r in results} == {os.getpid()}


def test_closures_need_no_pickling():
    offset = 10
    assert map_processes(lambda x: x + offset, [1, 2, 3], 2) == [11, 12, 13]


def _fail(x):
    if x == 2:
        raise ValueError("item 2 is bad")
    return x


def test_a_worker_error_reaches_the_job():
    with pytest.raises(ValueError, match="item 2 is bad"):
        map_processes(_fail, range(4), 2)


def test_blas_pin_refused_after_numpy():
    import numpy  # noqa: F401

    with pytest.raises(RuntimeError, match="before numpy"):
        single_blas_thread()


def test_blas_pin_reaches_numpy_and_children():
    code = (
        "import os; from dmfcflow.parallel import single_blas_thread; single_blas_thread();"
        "import numpy;"
        "from dmfcflow.parallel import map_processes;"
        "print(map_processes(lambda v: os.environ[v], "
        f"{list(BLAS_THREAD_VARIABLES)!r}, 2))"
    )
    env = {**os.environ, **{v: "2" for v in BLAS_THREAD_VARIABLES}}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == str(["1"] * len(BLAS_THREAD_VARIABLES))


def test_without_a_safe_fork_the_work_runs_here(monkeypatch):
    import dmfcflow.parallel as parallel

    monkeypatch.setattr(parallel, "FORK_SAFE", False)
    results = parallel.map_processes(_square_and_pid, range(3), 2)
    assert results == [(x * x, os.getpid()) for x in range(3)]

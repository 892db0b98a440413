"""castline.threads: one pool for the process, chunks that write their own rows, no deadlock when nested."""

import subprocess
import sys
import threading

import numpy as np
import pytest

from castline.threads import run_chunks, run_rows


def _squares(lo, hi, values, out, where):
    out[lo:hi] = values[lo:hi] ** 2
    where.append((lo, hi, threading.get_ident()))


def test_01_rows_give_the_same_result_whatever_the_threads_and_chunk_sizes():
    values = np.arange(10_000, dtype=np.float64)
    results = []
    for threads, min_rows in ((1, 1), (2, 1), (2, 300), (2, 10_000)):
        out, where = np.full_like(values, np.nan), []
        run_rows(_squares, len(values), values, out, where, threads=threads, min_rows=min_rows)
        results.append(out)
        covered = sorted((lo, hi) for lo, hi, _ in where)
        assert covered[0][0] == 0 and covered[-1][1] == len(values)
        assert all(a[1] == b[0] for a, b in zip(covered, covered[1:]))  # each row once
        assert all(hi - lo >= min(min_rows, len(values)) or hi == len(values) for lo, hi in covered)
    for out in results:
        np.testing.assert_array_equal(out, values ** 2)


def test_02_fewer_rows_than_min_rows_run_on_the_calling_thread():
    where = []
    run_rows(_squares, 500, np.ones(500), np.empty(500), where, threads=2, min_rows=8192)
    assert [(lo, hi) for lo, hi, _ in where] == [(0, 500)]
    assert where[0][2] == threading.get_ident()


KEPT = """
import threading
import time
from castline.threads import run_chunks


def chunk(seen):
    seen.append(threading.get_ident())
    time.sleep(0.002)  # without the GIL, as a core call: the worker gets chunks too


def idents():
    seen = []
    run_chunks(lambda lo, hi: chunk(seen), 64, threads=2, chunk=1)
    return set(seen) - {threading.get_ident()}


count = threading.active_count()
calls = [idents() for _ in range(8)]
workers = set().union(*calls)
print(len(workers), max(len(c) for c in calls), idents() <= workers, threading.active_count() == count,
      any(t.ident in workers for t in threading.enumerate()))
"""


def test_03_the_pool_is_kept_between_calls():
    # in a child process, whose pool is fresh: the caller works on its chunks too, beside threads - 1 = 1
    # worker of the core's pool, started once for the process; no call starts a Python thread
    done = subprocess.run([sys.executable, "-c", KEPT], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr[-2000:]
    workers, most_in_a_call, kept, same_python_threads, python_thread = done.stdout.split()
    assert (workers, most_in_a_call, kept, same_python_threads, python_thread) == ("1", "1", "True", "True", "False")


def test_05_an_exception_in_a_chunk_is_raised_by_run_chunks_after_the_others_end():
    done = []

    def task(lo, hi):
        if lo == 8:
            raise ValueError("chunk 8")
        done.append(lo)

    with pytest.raises(ValueError, match="chunk 8"):
        run_chunks(task, 64, threads=2, chunk=1)
    assert 8 not in done
    run_chunks(lambda lo, hi: done.append(-1), 4, threads=2, chunk=1)  # the pool still works afterwards
    assert done.count(-1) == 4


NESTED = """
import threading
import time
from castline.threads import run_chunks

inner = []


def chunk(here):
    inner.append(threading.get_ident() == here)
    time.sleep(0.001)  # without the GIL, as a core call: a free thread could take the next chunk


def outer(lo, hi):
    # the caller takes the long first chunk, the worker the short second one and is then free: it must not
    # take any of the caller's inner chunks
    here = threading.get_ident()
    run_chunks(lambda a, b: chunk(here), 40 if lo == 0 else 4, threads=2, chunk=1)


run_chunks(outer, 2, threads=2, chunk=1)
print(len(inner), all(inner))
"""


def test_04_work_started_on_a_pool_thread_runs_there_serially_instead_of_waiting_on_its_own_pool():
    # in a child process: a pool that waits on itself hangs, and its threads would keep pytest from exiting
    try:
        done = subprocess.run([sys.executable, "-c", NESTED], capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("nested run_chunks waited on its own pool")
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["44", "True"]  # every inner chunk ran on its outer chunk's thread


def test_06_run_tasks_calls_each_task_once_and_raises_the_first_failure():
    from castline.threads import run_tasks

    calls = []
    run_tasks([lambda k=k: calls.append(k) for k in range(7)], threads=2)
    assert sorted(calls) == list(range(7))

    def fails():
        raise ValueError("the second task")

    with pytest.raises(ValueError, match="the second task"):
        run_tasks([lambda: None, fails, lambda: None], threads=2)

"""Running a study's tasks: here, on ``--jobs N`` local processes, or on a Dask cluster (``--scheduler``).

Every task runs through :func:`_call` in the process that executes it: with
``cores / N`` threads (cores: ``CASTLINE_THREADS`` where it is set) for
castline's loops (N: the tasks that run at once on its machine), so
timings are not taken on an oversubscribed machine, and its row gets
``threads``, ``host`` and ``cpu``.  A task that raises is reported
with its error and the others go on.  Dask is used as it is: a
``dask.distributed`` ``LocalCluster`` (``--scheduler dask``) or the cluster at
``tcp://HOST:PORT``, futures and ``as_completed``.
"""

import contextlib
import logging
import multiprocessing
import os
import sys
from concurrent import futures as local_futures

from castline.errors import CastlineError
from castline.records import record
from castline.study.machine import cpu_model, host
from castline.threads import set_default_threads, thread_count


@record
class ExecutorSpec:
    """How a study runs: ``jobs`` tasks at once; ``scheduler`` None (local), ``"dask"`` or ``"tcp://HOST:PORT"``."""

    jobs: int = 1
    scheduler: str = None


def executor_spec(jobs, scheduler):
    """The :class:`ExecutorSpec` of ``--jobs`` and ``--scheduler``, checked (a :class:`CastlineError` names a flag)."""
    if jobs is None:
        jobs = 1
    if jobs < 1:
        raise CastlineError(f"--jobs {jobs}: give a positive number of processes")
    if scheduler is not None and scheduler != "dask":
        address = scheduler.removeprefix("tcp://")
        name, _, port = address.rpartition(":")
        if not scheduler.startswith("tcp://") or not name or not port.isdigit():
            raise CastlineError(f"--scheduler {scheduler}: use dask (a local cluster) or tcp://HOST:PORT")
    return ExecutorSpec(jobs, scheduler)


@record(frozen=False)
class TaskResult:
    """A finished task: its row (None when it failed), the error's one line, and the worker that ran it."""

    task: object
    row: dict = None
    error: str = None
    worker: str = None


def _call(function, payload, slots):
    """Run ``function(payload)`` with ``cores // slots`` threads; the row with threads, host and cpu, and who ran it.

    ``cores``: :func:`castline.threads.thread_count`'s default (``CASTLINE_THREADS``, else one per core).
    """
    threads = max(1, thread_count() // max(1, slots))
    previous = set_default_threads(threads)
    try:
        row = function(payload)
    finally:
        set_default_threads(previous)
    return {**row, "threads": threads, "host": host(), "cpu": cpu_model()}, f"{host()}:{os.getpid()}"


def _dask_call(function, payload, slots):
    """:func:`_call` on a Dask worker: its slots are the worker threads of its machine."""
    from distributed import get_worker

    worker = get_worker()
    return _call(function, payload, slots.get(worker.address, worker.state.nthreads))


def _error_line(error):
    text = " ".join(str(error).splitlines()) or "(no message)"
    return text if isinstance(error, CastlineError) else f"{type(error).__name__}: {text}"


class Executor:
    """Runs tasks as :func:`open_executor` set it up; :meth:`run` yields an :class:`TaskResult` as each finishes."""

    def __init__(self, spec, pool=None, client=None):
        self.spec, self._pool, self._client = spec, pool, client

    def run(self, function, tasks):
        """Run ``function(task.payload)`` for every task; yield :class:`TaskResult` in the order they finish."""
        if self._client is not None:
            yield from self._run_dask(function, tasks)
        elif self._pool is not None:
            submitted = {self._pool.submit(_call, function, t.payload, self.spec.jobs): t for t in tasks}
            for future in local_futures.as_completed(submitted):
                yield self._outcome(submitted[future], future.result)
        else:
            for task in tasks:
                yield self._outcome(task, lambda: _call(function, task.payload, 1))

    def _run_dask(self, function, tasks):
        from distributed import as_completed

        workers = self._client.scheduler_info()["workers"]
        per_host = {}
        for info in workers.values():
            per_host[info["host"]] = per_host.get(info["host"], 0) + info["nthreads"]
        slots = {address: per_host[info["host"]] for address, info in workers.items()}
        submitted = {self._client.submit(_dask_call, function, t.payload, slots, pure=False): t for t in tasks}
        for future in as_completed(submitted):
            yield self._outcome(submitted[future], future.result)
            future.release()

    @staticmethod
    def _outcome(task, result):
        try:
            row, worker = result()
        except Exception as error:  # noqa: BLE001 -- any task's failure is reported, the others go on
            return TaskResult(task, error=_error_line(error))
        return TaskResult(task, row=row, worker=worker)


@contextlib.contextmanager
def open_executor(spec):
    """An :class:`Executor` for ``spec``: local processes or a Dask client live for the block."""
    if spec.scheduler is None:
        if spec.jobs == 1:
            yield Executor(spec)
            return
        context = multiprocessing.get_context("spawn")  # the parent's threads (tqdm, pools) are not forked
        with local_futures.ProcessPoolExecutor(spec.jobs, mp_context=context) as pool:
            yield Executor(spec, pool=pool)
        return
    with _dask_client(spec) as client:
        yield Executor(spec, client=client)


@contextlib.contextmanager
def _dask_client(spec):
    from distributed import Client, LocalCluster

    quiet = logging.ERROR
    if spec.scheduler == "dask":
        # no dashboard; the scheduler's own HTTP server on a free port (its default, 8787, may be taken)
        with LocalCluster(n_workers=spec.jobs, threads_per_worker=1, processes=True, dashboard_address=None,
                          scheduler_kwargs={"dashboard_address": ":0"}, silence_logs=quiet) as cluster, \
                Client(cluster) as client:
            yield client
        return
    try:
        client = Client(spec.scheduler, timeout="20s")
    except (OSError, TimeoutError) as error:
        raise CastlineError(f"--scheduler {spec.scheduler}: cannot reach the Dask scheduler ({_error_line(error)})") \
            from None
    with client:
        if not client.scheduler_info()["workers"]:
            client.wait_for_workers(1, timeout=60)
        yield client


def progress_bar(total, *, enabled, description):
    """One bar over the whole study; :func:`advance` moves it and names the failures and the workers."""
    from tqdm import tqdm

    bar = tqdm(total=total, unit="task", desc=description, leave=False, disable=not enabled or None,
               mininterval=0.25, file=sys.stderr)
    bar.workers, bar.failed = set(), 0
    return bar


def advance(bar, outcome):
    """Count ``outcome`` on ``bar``: which task finished, how many failed, and on which workers."""
    if outcome.worker:
        bar.workers.add(outcome.worker)
    bar.failed += outcome.row is None
    bar.set_postfix_str(f"{outcome.task.label}; failed {bar.failed}; on {len(bar.workers)} worker(s): "
                        f"{', '.join(sorted(bar.workers))}", refresh=False)
    bar.update(1)

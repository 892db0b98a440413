"""How many threads castline's parallel loops get, and work split into chunks on the core's pool.

Every parallel loop runs on one pool for the process, the compiled core's
(``src/core/threads.h``), with the count :func:`thread_count` gives: the
core's own loops, and the loops that stream samples through Python (ray
casting, then shading, chunk by chunk), whose chunks are Python calls the
pool's threads take turns to start (each then calls into the core with the
GIL released).  Results never depend on the count: the work is cut into
fixed tiles and chunks.
"""

import os

from castline import _core

CHUNKS_PER_THREAD = 4  # run_rows' split: enough chunks for threads that free up early to take more
FACE_ROWS = 8192
"""``min_rows`` of the per-face and per-vertex kernels: a chunk of them is tens of microseconds of work,
about what handing it to a thread costs (a 5k-triangle frame spent 5 ms of 36 in four such kernels)."""

THREADS_VARIABLE = "CASTLINE_THREADS"
"""The environment variable that sets the thread count of every loop without one of its own (default: one per
core)."""


def _default_from_environment():
    value = os.environ.get(THREADS_VARIABLE, "")
    return int(value) if value.isdigit() and int(value) > 0 else os.cpu_count() or 1


_default = [_default_from_environment()]


def thread_count(threads=0):
    """The number of threads a request of ``threads`` gets: itself, or (0) the default.

    The default is ``CASTLINE_THREADS`` where that is a positive integer, else
    one per core; :func:`set_default_threads` changes it for the process.
    """
    return threads or _default[0]


def set_default_threads(threads):
    """Make ``threads`` (> 0) the count of every loop without one of its own; returns the previous default."""
    previous, _default[0] = _default[0], int(threads)
    return previous


def run_chunks(task, n, *, threads=0, chunk=1 << 16, progress=None):
    """Call ``task(lo, hi)`` over ``[0, n)`` in chunks on ``threads`` threads of the core's pool.

    Embree and castline's kernels release the GIL, so chunks run in
    parallel.  Each chunk writes only its own slice: results do not depend on
    the thread count.  ``progress(count)`` is called as chunks finish.  Work
    started inside a chunk runs serially on its thread (a pool thread waiting
    on its own pool could wait forever); the first exception a task raises is
    raised here.
    """
    threads = thread_count(threads)
    if threads == 1 or n <= chunk:
        for lo in range(0, n, chunk):
            hi = min(lo + chunk, n)
            task(lo, hi)
            progress and progress(hi - lo)
        return
    _core.run_chunks(task, n, chunk, threads, progress)


def run_rows(kernel, n, *args, threads=0, min_rows=1):
    """Call the serial kernel ``kernel(lo, hi, *args)`` over rows ``[0, n)`` (``CHUNKS_PER_THREAD`` a thread).

    Chunks hold at least ``min_rows`` rows (fewer rows run on the calling
    thread).  The kernel writes only rows ``lo..hi - 1`` of its outputs, so
    the result does not depend on the thread count.
    """
    threads = thread_count(threads)
    chunk = max(min_rows, -(-n // (CHUNKS_PER_THREAD * threads)))
    run_chunks(lambda lo, hi: kernel(lo, hi, *args), n, threads=threads, chunk=chunk)


def run_tasks(tasks, *, threads=0):
    """Call each of ``tasks`` (callables without arguments) once, in parallel on the core's pool.

    Tasks are taken in the order given, so put the longest first.  Meant for
    work that releases the GIL for most of its time, such as encoding image
    files; the first exception a task raises is raised here.
    """
    tasks = list(tasks)
    run_chunks(lambda lo, hi: [task() for task in tasks[lo:hi]], len(tasks), threads=threads, chunk=1)

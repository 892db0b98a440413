"""Work split into chunks over Python threads: castline's nogil kernels and Embree run in parallel.

Every parallel loop of castline is a serial nogil kernel over a range of
rows, run on Python threads, rather than a numba ``parallel=True`` kernel:
each of those costs 1-2.5 s of compile on first use (parfor analysis and a
gufunc of its own), and it compiles its callees again.
"""

import threading
from concurrent.futures import ThreadPoolExecutor

import numba

CHUNKS_PER_THREAD = 4  # run_rows' split: enough chunks for threads that free up early to take more
FACE_ROWS = 8192
"""``min_rows`` of the per-face and per-vertex kernels: a chunk of them is tens of microseconds of work,
about what handing it to a thread costs (a 5k-triangle frame spent 5 ms of 36 in four such kernels)."""

_pools = {}  # thread count -> a ThreadPoolExecutor kept for the process (a new one per call cost 0.1-0.3 ms)
_pools_lock = threading.Lock()
_worker = threading.local()  # set on castline's pool threads: work started there runs serially


def thread_count(threads=0):
    """The number of threads a request of ``threads`` gets: itself, or (0) numba's ``NUMBA_NUM_THREADS``.

    That environment variable (default: one per core) sets every parallel
    loop of castline that has no thread count of its own.
    """
    return threads or numba.config.NUMBA_NUM_THREADS


def run_chunks(task, n, *, threads=0, chunk=1 << 16, progress=None):
    """Call ``task(lo, hi)`` over ``[0, n)`` in chunks on ``threads`` Python threads.

    Embree and castline's nogil kernels release the GIL, so chunks run in
    parallel.  Each chunk writes only its own slice: results do not depend on
    the thread count.  ``progress(count)`` is called as chunks finish.
    """
    threads = thread_count(threads)
    starts = range(0, n, chunk)

    def run(lo):
        hi = min(lo + chunk, n)
        task(lo, hi)
        return hi - lo

    # on a pool thread, run serially: a pool thread waiting on its own pool could wait forever
    if threads == 1 or n <= chunk or getattr(_worker, "busy", False):
        for count in map(run, starts):
            progress and progress(count)
        return
    for count in _pool(threads).map(run, starts):
        progress and progress(count)


def run_rows(kernel, n, *args, threads=0, min_rows=1):
    """Call the serial kernel ``kernel(lo, hi, *args)`` over rows ``[0, n)`` (``CHUNKS_PER_THREAD`` a thread).

    Chunks hold at least ``min_rows`` rows (fewer rows run on the calling
    thread).  The kernel writes only rows ``lo..hi - 1`` of its outputs, so
    the result does not depend on the thread count.
    """
    threads = thread_count(threads)
    chunk = max(min_rows, -(-n // (CHUNKS_PER_THREAD * threads)))
    run_chunks(lambda lo, hi: kernel(lo, hi, *args), n, threads=threads, chunk=chunk)


def _pool(threads):
    """The process's pool of ``threads`` worker threads, started on first use."""
    with _pools_lock:
        if threads not in _pools:
            _pools[threads] = ThreadPoolExecutor(threads, thread_name_prefix="castline",
                                                 initializer=setattr, initargs=(_worker, "busy", True))
        return _pools[threads]

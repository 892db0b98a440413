"""Work split into chunks over Python threads: castline's nogil kernels and Embree run in parallel.

Every parallel loop of castline is a serial nogil kernel over a range of
rows, run on Python threads, rather than a numba ``parallel=True`` kernel:
each of those costs 1-2.5 s of compile on first use (parfor analysis and a
gufunc of its own), and it compiles its callees again.
"""

from concurrent.futures import ThreadPoolExecutor

import numba


CHUNKS_PER_THREAD = 4  # run_rows' split: enough chunks for threads that free up early to take more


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

    if threads == 1 or n <= chunk:
        for count in map(run, starts):
            progress and progress(count)
        return
    with ThreadPoolExecutor(threads) as pool:
        for count in pool.map(run, starts):
            progress and progress(count)


def run_rows(kernel, n, *args, threads=0):
    """Call the serial kernel ``kernel(lo, hi, *args)`` over rows ``[0, n)`` (``CHUNKS_PER_THREAD`` a thread).

    The kernel writes only rows ``lo..hi - 1`` of its outputs, so the result
    does not depend on the thread count.
    """
    threads = thread_count(threads)
    chunk = max(1, -(-n // (CHUNKS_PER_THREAD * threads)))
    run_chunks(lambda lo, hi: kernel(lo, hi, *args), n, threads=threads, chunk=chunk)

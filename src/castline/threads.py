"""Work split into chunks over Python threads: castline's nogil kernels and Embree run in parallel.

Serial nogil kernels on Python threads, rather than numba ``parallel=True``
kernels, where a kernel calls much code (the shading models): a parallel
kernel compiles its callees again, which multiplies the first-run compile time.
"""

import os
from concurrent.futures import ThreadPoolExecutor


def run_chunks(task, n, *, threads=0, chunk=1 << 16, progress=None):
    """Call ``task(lo, hi)`` over ``[0, n)`` in chunks on ``threads`` Python threads.

    Embree and castline's nogil kernels release the GIL, so chunks run in
    parallel.  Each chunk writes only its own slice: results do not depend on
    the thread count.  ``progress(count)`` is called as chunks finish.
    """
    threads = threads or os.cpu_count() or 1
    starts = range(0, n, chunk)

    def run(lo):
        hi = min(lo + chunk, n)
        task(lo, hi)
        return hi - lo

    if threads == 1:
        for count in map(run, starts):
            progress and progress(count)
        return
    with ThreadPoolExecutor(threads) as pool:
        for count in pool.map(run, starts):
            progress and progress(count)

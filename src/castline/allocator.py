"""The C allocator of a castline command's process: freed arrays are kept for the next ones.

A render makes and frees many arrays of a few megabytes.  glibc's malloc
maps each of those from the kernel and returns it when freed, so every new
array starts on fresh pages, each touched for the first time: a fault per
page (a sheet's heat map took 9 ms instead of 3).  The console script, which
owns its process, raises the size below which malloc serves arrays from its
heap and the amount of free heap it keeps; a library import leaves the host
process alone.
"""

import ctypes

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters (malloc.h)
HEAP_ARRAYS = 256 << 20
"""Arrays up to this many bytes come from malloc's heap (glibc's default: 128 KiB, rising to 32 MiB)."""
KEPT_FREE = 1 << 30
"""Free heap kept for reuse rather than returned to the kernel (glibc's default: twice the mapping threshold)."""


def keep_freed_memory():
    """Tell glibc's malloc to serve arrays up to HEAP_ARRAYS from its heap and keep KEPT_FREE of it free.

    Returns whether it could: False where the C library has no ``mallopt``
    (not glibc), which changes nothing but speed.
    """
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    return bool(mallopt(M_MMAP_THRESHOLD, HEAP_ARRAYS)) and bool(mallopt(M_TRIM_THRESHOLD, KEPT_FREE))

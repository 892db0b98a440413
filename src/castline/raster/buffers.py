"""The rasterizer's per-frame buffers, reused from frame to frame once nothing holds them any more.

A fresh array of megabytes costs its page faults and the kernel's zeroing at the first touch, and on
the 2-core machine that is more than the kernels that then write it: the sample rebuild of a
1024 x 1024 frame spent 19 ms of CPU with fresh outputs and 8 ms with reused ones.  The id and depth
buffers (each tile clears its own) and the rebuilt samples (every row written) are written in full,
so a buffer of an earlier frame serves as ``np.empty`` would, once no array, view or record of it is
left outside this module (CPython's reference count says so).  Up to ``KEPT_BYTES`` of idle buffers
are kept; larger ones are never kept.
"""

import sys
import threading

import numpy as np

KEPT_BYTES = 256 << 20
"""The most bytes of buffers held for reuse."""

_kept = []  # the buffers handed out, oldest first
_lock = threading.Lock()


def _references(items, index):
    """sys.getrefcount of items[index], always taken this one way, so that the count of a buffer only
    ``_kept`` holds is measured by the same path (``_IDLE``) on every Python."""
    return sys.getrefcount(items[index])


_IDLE = _references([np.empty(0)], 0)


def empty(shape, dtype):
    """An uninitialised array like ``np.empty(shape, dtype)``: a kept buffer of that shape and dtype that
    nothing outside this module holds, else a new one.

    A new one is kept if it fits under ``KEPT_BYTES``; the idle buffers of other shapes are then let go
    (a frame of another size or sample count no longer needs them).
    """
    dtype = np.dtype(dtype)
    shape = tuple(int(n) for n in np.atleast_1d(shape))
    with _lock:
        for index in range(len(_kept)):
            if _kept[index].shape == shape and _kept[index].dtype == dtype and _references(_kept, index) <= _IDLE:
                _kept.append(_kept.pop(index))  # the most recently used last
                return _kept[-1]
        idle = {index for index in range(len(_kept)) if _references(_kept, index) <= _IDLE}
        _kept[:] = [_kept[index] for index in range(len(_kept)) if index not in idle]
        array = np.empty(shape, dtype)
        if array.nbytes <= KEPT_BYTES:
            _kept.append(array)
            while sum(b.nbytes for b in _kept) > KEPT_BYTES:  # held ones stay with their holders
                _kept.pop(0)
        return array

"""The one place that sets numba's compile policy for castline's kernels.

``cache=True`` (the cache does not see edits in other files: kernels take
their constants as arguments), fastmath off (ray and shading code rely on inf
and NaN semantics), ``nogil`` so kernels can run beside Embree threads.
"""

import numba

KERNEL = dict(cache=True, nogil=True, fastmath=False)


def kernel(function):
    """Compile a serial kernel."""
    return numba.njit(**KERNEL)(function)


def inline_kernel(function):
    """Compile a small helper that numba inlines into its callers (no call overhead)."""
    return numba.njit(inline="always", **KERNEL)(function)


def parallel_kernel(function):
    """Compile a kernel whose ``prange`` loops run on numba's thread pool."""
    return numba.njit(parallel=True, **KERNEL)(function)

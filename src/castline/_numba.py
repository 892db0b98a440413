"""The one place that sets numba's compile policy for castline's kernels.

``cache=True`` (the cache does not see edits in other files: kernels take
their constants as arguments, and a kernel's cached code holds the njit
functions it calls from other modules, such as the shading models, so after
editing one of those delete the ``*.nbi`` / ``*.nbc`` files under
``src/castline``), fastmath off (ray and shading code rely on inf
and NaN semantics), numpy's error model (a float division by zero gives inf
or NaN as IEEE 754 says, where Python's model would raise ZeroDivisionError
from inside a kernel; the callers guard every division whose inf would
matter), ``nogil`` so kernels can run beside Embree threads.
"""

import numba

KERNEL = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")


def kernel(function):
    """Compile a serial kernel."""
    return numba.njit(**KERNEL)(function)


def inline_kernel(function):
    """Compile a small helper that numba inlines into its callers (no call overhead)."""
    return numba.njit(inline="always", **KERNEL)(function)


def parallel_kernel(function):
    """Compile a kernel whose ``prange`` loops run on numba's thread pool."""
    return numba.njit(parallel=True, **KERNEL)(function)

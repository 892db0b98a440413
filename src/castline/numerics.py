"""Named numerical guards: each stiff spot of castline's arithmetic goes through one of these.

``castline stress`` drives them to their edges (its cases name the guard they lean on); the kernels
of both pipelines call them, inlined, so a guard is written once.
"""

import numpy as np

from castline._numba import inline_kernel

# Integer exponents up to this are raised by repeated squaring; each squaring doubles the relative
# rounding error, so the result is within about n eps (<= 1.5e-11 here) of the exact power.
MAX_SQUARING_EXPONENT = 2.0**16


@inline_kernel
def safe_sqrt(x):
    """sqrt(max(x, 0)): a difference such as 1 - cos^2 that rounding leaves at -1e-17 is 0, not NaN."""
    return np.sqrt(max(x, 0.0))


@inline_kernel
def safe_acos(x):
    """acos of x clamped to [-1, 1]: a unit vector's component may round a hair past 1 (the lat-long poles)."""
    return np.arccos(min(max(x, -1.0), 1.0))


@inline_kernel
def safe_normalize(x, y, z, shortest):
    """(x, y, z) / |(x, y, z)| and True, or (0, 0, 0) and False when the length is not above ``shortest``.

    The caller decides what a vector with no direction means (an interpolated normal that cancels
    takes the face's; a degenerate face gets the ambient term only).
    """
    length = np.sqrt(x * x + y * y + z * z)
    if length > shortest:
        return x / length, y / length, z / length, True
    return 0.0, 0.0, 0.0, False


@inline_kernel
def guarded_pow(base, n):
    """base^n for base in [0, 1] (clamped), n >= 0: 1 at n = 0 (also at base 0), 0 at base 0.

    Integer n up to :data:`MAX_SQUARING_EXPONENT` by repeated squaring (a few multiplies, within n eps);
    other n by pow.
    """
    if n == 0.0:
        return 1.0
    if base <= 0.0:
        return 0.0
    x = min(base, 1.0)
    if n != np.floor(n) or n > MAX_SQUARING_EXPONENT:
        return x ** n
    k = int(n)
    result = 1.0
    while k > 0:
        if k & 1:
            result *= x
        x *= x
        k >>= 1
    return result

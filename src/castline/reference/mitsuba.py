"""Loading Mitsuba 3 with the fastest usable variant.

``llvm_ad_rgb`` needs a libLLVM that Dr.Jit accepts; Debian 12's default
LLVM 15 crashes it, Debian's ``libllvm19`` works.  ``DRJIT_LIBLLVM_PATH`` must
be set before mitsuba is imported.  Without a usable LLVM, ``scalar_rgb``.
"""

import glob
import os

LLVM_CANDIDATES = ("/usr/lib/x86_64-linux-gnu/libLLVM-19.so", "/usr/lib/aarch64-linux-gnu/libLLVM-19.so",
                   "/usr/lib/llvm-19/lib/libLLVM-19.so")


def find_libllvm():
    """Path of a libLLVM-19 shared library, or None."""
    for path in LLVM_CANDIDATES + tuple(sorted(glob.glob("/usr/lib/*/libLLVM-19.so*"))):
        if os.path.isfile(path):
            return path
    return None


def load_mitsuba(prefer="llvm_ad_rgb"):
    """Import mitsuba and set a variant.

    Returns
    -------
    mitsuba module, variant name : (module, str)
        The variant actually set: ``prefer`` when usable, else ``scalar_rgb``.
    """
    if prefer.startswith("llvm") and "DRJIT_LIBLLVM_PATH" not in os.environ:
        path = find_libllvm()
        if path:
            os.environ["DRJIT_LIBLLVM_PATH"] = path
    import mitsuba as mi

    if prefer in mi.variants():
        try:
            mi.set_variant(prefer)
            return mi, prefer
        except (ImportError, RuntimeError):
            pass
    mi.set_variant("scalar_rgb")
    return mi, "scalar_rgb"

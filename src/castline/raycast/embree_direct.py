"""Embree 4's C API from numba kernels: the library the embreex wheel ships, bound by ctypes and by symbol name.

embreex exposes a Python-level ``run`` only; the ``libembree4`` it ships has
the whole C API.  Scenes are built here with ctypes (device, scene with the
robust flag, shared vertex and index buffers, commit: the same settings as
embreex's), and kernels call ``rtcIntersect1`` by its symbol name, which
numba resolves against the library loaded with ``load_library_permanently``
-- so the kernels can be cached on disk (a ctypes function pointer would
be a per-process address).  Where the library cannot be found or loaded,
:data:`UNAVAILABLE` says why and castline falls back to embreex's ``run``.

The ray-hit record is ``RTCRayHit`` (Embree 4.4, ``rtcore_ray.h``): the
ray's org, tnear, dir, time, tfar, mask, id, flags (12 x 4 bytes), then the
hit's Ng (3 floats), u, v, primID, geomID, instID[1] (and instPrimID[1]
where the library has instance arrays), 16-byte aligned: at most 96 bytes.
"""

import ctypes
import glob
import os

import numpy as np

from castline._numba import inline_kernel

INVALID_ID = 0xFFFFFFFF
SCENE_FLAG_ROBUST = 1 << 2
GEOMETRY_TYPE_TRIANGLE = 0
BUFFER_TYPE_INDEX, BUFFER_TYPE_VERTEX = 0, 1
FORMAT_UINT3, FORMAT_FLOAT3 = 0x5003, 0x9003
NO_HIT_DISTANCE = 1e37  # embreex's initial tfar
# Offsets of RTCRayHit's fields, in 4-byte words.
RAY_WORDS = 24  # 96 bytes, the largest layout
SCRATCH_WORDS = RAY_WORDS + 4  # room to align the record to 16 bytes inside any scratch array
ORG, TNEAR, DIR, TIME, TFAR, MASK, ID, FLAGS = 0, 3, 4, 7, 8, 9, 10, 11
HIT_U, HIT_V, PRIM_ID, GEOM_ID, INST_ID = 15, 16, 17, 18, 19


def library_path():
    """The ``libembree4`` shipped in the embreex wheel, or None."""
    try:
        import embreex
    except ImportError:
        return None
    site = os.path.dirname(os.path.dirname(embreex.__file__))
    found = sorted(glob.glob(os.path.join(site, "embreex.libs", "libembree4*.so*"))
                   + glob.glob(os.path.join(os.path.dirname(embreex.__file__), ".dylibs", "libembree4*.dylib")))
    return found[0] if found else None


def _load():
    """(ctypes library, None), or (None, why not)."""
    path = library_path()
    if path is None:
        return None, "no libembree4 in the embreex wheel (embreex.libs)"
    try:
        library = ctypes.CDLL(path)
        from llvmlite import binding

        binding.load_library_permanently(path)
    except OSError as error:
        return None, f"cannot load {path}: {error}"
    void = ctypes.c_void_p
    signatures = {"rtcNewDevice": (void, [ctypes.c_char_p]), "rtcReleaseDevice": (None, [void]),
                  "rtcNewScene": (void, [void]), "rtcReleaseScene": (None, [void]),
                  "rtcSetSceneFlags": (None, [void, ctypes.c_int]), "rtcCommitScene": (None, [void]),
                  "rtcNewGeometry": (void, [void, ctypes.c_int]), "rtcCommitGeometry": (None, [void]),
                  "rtcSetSharedGeometryBuffer": (None, [void, ctypes.c_int, ctypes.c_uint, ctypes.c_int, void,
                                                        ctypes.c_size_t, ctypes.c_size_t, ctypes.c_size_t]),
                  "rtcAttachGeometry": (ctypes.c_uint, [void, void]), "rtcReleaseGeometry": (None, [void]),
                  "rtcGetDeviceError": (ctypes.c_int, [void]), "rtcIntersect1": (None, [void, void, void])}
    for name, (restype, argtypes) in signatures.items():
        function = getattr(library, name, None)
        if function is None:
            return None, f"{path} has no {name}"
        function.restype, function.argtypes = restype, argtypes
    return library, None


LIBRARY, UNAVAILABLE = _load()


def describe():
    """One line for the plan: which Embree path the ray caster takes, and why."""
    if LIBRARY is None:
        return f"embreex run (the direct Embree path is unavailable: {UNAVAILABLE})"
    return "Embree 4 C API called from numba kernels"


class DirectScene:
    """One committed Embree scene of ``(vertices, faces)`` per object, float32 vertices given relative to ``origin``.

    Geometry ids are the object indices, primitive ids the face indices (the
    contract of :class:`castline.raycast.embree.EmbreeWorld`).  ``handle`` is
    the ``RTCScene`` pointer as an unsigned integer for the kernels.

    Parameters
    ----------
    meshes : list of ((n, 3) float32, (m, 3) int32)
    origin : (3,) float64
    robust : bool
        Embree's robust (watertight) triangle test; castline always sets it
        (``comparisons/embree_robust.py`` measures what it costs and buys).
    """

    def __init__(self, meshes, origin, *, robust=True):
        lib = self._library = LIBRARY  # kept: module globals may be gone when the scene is released at exit
        self.origin = origin
        self.device = lib.rtcNewDevice(None)
        self.scene = lib.rtcNewScene(self.device)
        lib.rtcSetSceneFlags(self.scene, SCENE_FLAG_ROBUST if robust else 0)
        self._buffers = []  # shared buffers: Embree reads these arrays, they must outlive the scene
        for vertices, faces in meshes:
            padded = np.zeros((len(vertices), 4), np.float32)  # 16-byte stride, as embreex
            padded[:, :3] = vertices
            indices = np.ascontiguousarray(faces, np.uint32)
            geometry = lib.rtcNewGeometry(self.device, GEOMETRY_TYPE_TRIANGLE)
            lib.rtcSetSharedGeometryBuffer(geometry, BUFFER_TYPE_VERTEX, 0, FORMAT_FLOAT3, padded.ctypes.data, 0, 16,
                                           len(padded))
            lib.rtcSetSharedGeometryBuffer(geometry, BUFFER_TYPE_INDEX, 0, FORMAT_UINT3, indices.ctypes.data, 0, 12,
                                           len(indices))
            lib.rtcCommitGeometry(geometry)
            lib.rtcAttachGeometry(self.scene, geometry)
            lib.rtcReleaseGeometry(geometry)
            self._buffers += [padded, indices]
        lib.rtcCommitScene(self.scene)
        error = lib.rtcGetDeviceError(self.device)
        if error:
            raise RuntimeError(f"Embree reported error {error} while building the scene")
        self.handle = np.uint64(self.scene)

    def __del__(self):
        if getattr(self, "scene", None):
            self._library.rtcReleaseScene(self.scene)
            self._library.rtcReleaseDevice(self.device)


if LIBRARY is not None:
    from numba import types
    from numba.core import cgutils
    from numba.extending import intrinsic

    _intersect1 = types.ExternalFunction("rtcIntersect1", types.void(types.voidptr, types.voidptr, types.voidptr))

    @intrinsic
    def _pointer(typingctx, address):
        """An integer address as a ``void *``."""
        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], cgutils.voidptr_t)
        return types.voidptr(address), codegen

    @inline_kernel
    def intersect_one(scene, scratch, ox, oy, oz, dx, dy, dz):
        """The first hit of one float32 ray: (geomID, primID, u, v); -1, -1, 0, 0 on a miss.

        ``scratch`` is a (SCRATCH_WORDS,) uint32 array (one per thread); the
        record sits at its first 16-byte boundary (RTCRayHit is 16-byte aligned).
        """
        address = scratch.ctypes.data
        k = ((-address) % 16) // 4
        ray = scratch.view(np.float32)
        ray[k + ORG], ray[k + ORG + 1], ray[k + ORG + 2], ray[k + TNEAR] = ox, oy, oz, 0.0
        ray[k + DIR], ray[k + DIR + 1], ray[k + DIR + 2], ray[k + TIME] = dx, dy, dz, 0.0
        ray[k + TFAR] = NO_HIT_DISTANCE
        scratch[k + MASK], scratch[k + ID], scratch[k + FLAGS] = INVALID_ID, 0, 0
        scratch[k + PRIM_ID], scratch[k + GEOM_ID], scratch[k + INST_ID] = INVALID_ID, INVALID_ID, INVALID_ID
        _intersect1(_pointer(scene), _pointer(address + 4 * k), _pointer(np.uint64(0)))
        if scratch[k + GEOM_ID] == INVALID_ID:
            return np.int32(-1), np.int32(-1), np.float32(0.0), np.float32(0.0)
        return np.int32(scratch[k + GEOM_ID]), np.int32(scratch[k + PRIM_ID]), ray[k + HIT_U], ray[k + HIT_V]

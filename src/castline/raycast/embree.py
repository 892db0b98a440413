"""Building and querying an Embree scene through embreex (the only embreex importer)."""

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from embreex import mesh_construction, rtcore_scene


class EmbreeWorld:
    """One Embree scene holding every object of a :class:`~castline.world.WorldMesh`.

    Geometry ids equal object indices (added in order).  The scene is
    committed on the main thread at construction, so worker threads only read.
    """

    def __init__(self, world):
        self.scene = rtcore_scene.EmbreeScene(robust=True)
        for k in range(len(world.face_offset) - 1):
            vertices = np.ascontiguousarray(world.object_positions(k), dtype=np.float32)
            indices = np.ascontiguousarray(world.object_faces(k), dtype=np.int32)
            mesh_construction.TriangleMesh(self.scene, vertices, indices)
        # Commit now (embreex commits lazily on the first run).
        self.scene.run(np.zeros((1, 3), np.float32), np.array([[0, 0, 1]], np.float32), output=1)

    def intersect(self, origins, directions):
        """First hits of (n, 3) float32 rays on the calling thread.

        Returns
        -------
        geom_id, prim_id : (n,) int32
            -1 on a miss.
        u, v : (n,) float32
            Embree's barycentrics: ``p = (1 - u - v) v0 + u v1 + v v2``.
        """
        out = self.scene.run(origins, directions, output=1)
        return out["geomID"], out["primID"], out["u"], out["v"]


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

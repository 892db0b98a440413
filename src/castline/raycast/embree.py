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

    def intersect(self, origins, directions, *, threads=0, chunk=1 << 17, progress=None):
        """First hits of rays, split over ``threads`` Python threads (Embree drops the GIL).

        Parameters
        ----------
        origins, directions : (n, 3) float32
        threads : int
            0 means one per core.
        chunk : int
            Rays per task (also the progress granularity).
        progress : callable(int) or None
            Called with the number of rays finished by each task.

        Returns
        -------
        geom_id, prim_id : (n,) int32
            -1 on a miss.
        u, v : (n,) float32
            Embree's barycentrics: ``p = (1 - u - v) v0 + u v1 + v v2``.
        """
        n = len(origins)
        geom_id = np.empty(n, np.int32)
        prim_id = np.empty(n, np.int32)
        u = np.empty(n, np.float32)
        v = np.empty(n, np.float32)
        threads = threads or os.cpu_count() or 1

        def run(lo):
            hi = min(lo + chunk, n)
            out = self.scene.run(origins[lo:hi], directions[lo:hi], output=1)
            geom_id[lo:hi], prim_id[lo:hi] = out["geomID"], out["primID"]
            u[lo:hi], v[lo:hi] = out["u"], out["v"]
            return hi - lo

        starts = range(0, n, chunk)
        if threads == 1:
            done = map(run, starts)
            for count in done:
                progress and progress(count)
        else:
            with ThreadPoolExecutor(threads) as pool:
                for count in pool.map(run, starts):
                    progress and progress(count)
        return geom_id, prim_id, u, v

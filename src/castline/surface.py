"""The SurfaceSamples record: what visibility hands to shading, from either pipeline.

Everything after this record (shading, film, output) is shared, so a difference
between the two pipelines' images is a difference in these arrays.
"""

from dataclasses import field

import numpy as np

from castline.records import record


@record(frozen=False)
class SurfaceSamples:
    """Per-sample visibility results for ``n = k * height * width`` samples.

    Samples are ordered ``(k, row, col)`` and flattened.

    Attributes
    ----------
    shape : tuple (k, height, width)
    hit : (n,) bool
    object_id : (n,) int32
        Index into ``Scene.objects``; -1 where nothing was hit.
    prim_id : (n,) int32
        Triangle index within the object's mesh; -1 where nothing was hit.
    bary : (n, 3) float64
        Perspective-correct barycentrics of the hit point with respect to the
        triangle's vertices (``p = b0 v0 + b1 v1 + b2 v2``); 0 on a miss.
    screen_z : (n,) int32 or float32
        Screen-space depth in the camera's ``depth`` format (int32 in
        [0, MAXINT] or float32 of the same value); MAXINT on a miss.
    world_position : (n, 3) float64
        Hit point rebuilt from the barycentrics and the world-space vertices.
    bary_derivatives : (n, 4) float64 or (0, 4)
        Screen derivatives of the barycentrics (db1/dx, db2/dx, db1/dy, db2/dy
        per pixel) for texture footprints, where the scene's filters need
        them: analytic per triangle in the rasterizer, ray differentials in
        the ray caster.  (0, 4) otherwise.
    """

    shape: tuple
    hit: np.ndarray
    object_id: np.ndarray
    prim_id: np.ndarray
    bary: np.ndarray
    screen_z: np.ndarray
    world_position: np.ndarray
    bary_derivatives: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))

    @property
    def count(self):
        return int(np.prod(self.shape))


@record
class SampleTally:
    """What a render drawn in bands (:mod:`castline.bands`) keeps of its samples: their shape and hits.

    Attributes
    ----------
    shape : tuple (k, height, width)
    hit_count : int
        Samples that hit a surface.
    """

    shape: tuple
    hit_count: int

    @property
    def count(self):
        return int(np.prod(self.shape))

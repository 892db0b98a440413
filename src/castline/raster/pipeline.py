"""The rasterizer front end: vertex stage -> visibility (tile bins, fixed-point traversal) -> samples."""

import numpy as np

from castline import _core
from castline.raster import buffers
from castline.raster.clip import vertex_stage
from castline.raster.visibility import resolve_visibility
from castline.surface import SurfaceSamples
from castline.threads import run_chunks, thread_count


def rasterize(world, camera, pattern, closed, *, algorithm="lee", triangles=None, fill_rule="top-left",
              derivatives=False, visibility="zbuffer", bsp=None, on_chunk=None, depth_ties="first", coverage="fixed"):
    """Visibility by rasterization: the :class:`SurfaceSamples` of every sample.

    Parameters
    ----------
    world : WorldMesh
    camera : CameraModel
    pattern : SamplePattern
    closed : (O,) bool
        Objects whose back faces are culled.
    algorithm : {"lee", "scanline"}
    triangles : ScreenTriangles, optional
        A vertex-stage result to reuse.
    fill_rule : {"top-left", "none"}
    derivatives : bool
        Also fill ``bary_derivatives``, analytic per triangle.
    visibility : {"zbuffer", "painter", "warnock", "bsp"}
        The hidden-surface algorithm (:mod:`castline.raster.visibility`).
    bsp : BSPFrame, optional
        The BSP tree's fragments for this camera (``visibility`` "bsp").
    on_chunk : callable(SurfaceSamples, lo, hi), optional
        Called on the worker thread that rebuilt samples ``lo:hi`` (see :func:`surface_samples`).
    depth_ties : {"first", "last"}
        The z-buffer's equal depths (``render.depth_ties``).
    coverage : {"fixed", "float"}
        The traversal's edge test (``render.coverage``).

    Returns
    -------
    samples : SurfaceSamples
    visible : Visibility
        The algorithm's statistics and (painter) report.
    """
    tris = triangles if triangles is not None else vertex_stage(world, camera, closed)
    visible = resolve_visibility(visibility, tris, camera, pattern, algorithm=algorithm, fill_rule=fill_rule, bsp=bsp,
                                 depth_ties=depth_ties, coverage=coverage)
    return surface_samples(visible.tri_buf, visible.zbuf, visible.triangles, world, camera, pattern,
                           derivatives=derivatives, on_chunk=on_chunk), visible


SAMPLES_PER_CHUNK = 1 << 16
"""Samples a worker rebuilds (and, streamed, shades) at a time: its records stay in cache for the shading."""


def surface_samples(tri_buf, zbuf, tris, world, camera, pattern, *, derivatives=False, on_chunk=None):
    """The :class:`SurfaceSamples` of a resolved id buffer: source face, barycentrics, world point per sample.

    Parameters
    ----------
    tri_buf : (k, height, width) int32
        Index into ``tris`` per sample (-1: none).
    zbuf : (k, height, width) int32 or float32
    tris : ScreenTriangles
    world : WorldMesh
    camera : CameraModel
    pattern : SamplePattern
    derivatives : bool
        Also fill ``bary_derivatives`` (after every sample is rebuilt; not with ``on_chunk``).
    on_chunk : callable(SurfaceSamples, lo, hi), optional
        Called with each range of samples as soon as its rows are rebuilt, on
        the same worker thread (streamed shading); it must touch only that range.

    Returns
    -------
    SurfaceSamples
    """
    if derivatives and on_chunk is not None:
        raise ValueError("derivatives need every sample first: they cannot be streamed")
    k, height, width = tri_buf.shape
    n = k * height * width
    # every row is written: buffers of an earlier frame that nothing holds serve (castline.raster.buffers)
    object_id = buffers.empty(n, np.int32)
    prim_id = buffers.empty(n, np.int32)
    bary = buffers.empty((n, 3), np.float64)
    world_position = buffers.empty((n, 3), np.float64)
    samples = SurfaceSamples(
        shape=(k, height, width), hit=buffers.empty(n, np.bool_), object_id=object_id, prim_id=prim_id, bary=bary,
        screen_z=zbuf.reshape(-1), world_position=world_position)
    arguments = (tri_buf, tris.xy, tris.inv_w, tris.clip_slot, tris.clip_bary, tris.face, world.face_object,
                 world.face_offset, *pattern.kernel_arguments(camera.pixel_center), world.faces, world.positions,
                 object_id, prim_id, bary, world_position)

    def rows(lo, hi):  # sample rows lo..hi - 1 of the (k height) rows
        _core.rebuild_samples(lo, hi, *arguments)
        np.greater_equal(object_id[lo * width:hi * width], 0, out=samples.hit[lo * width:hi * width])
        if on_chunk is not None:
            on_chunk(samples, lo * width, hi * width)

    run_chunks(rows, k * height, chunk=max(1, SAMPLES_PER_CHUNK // width))
    if derivatives:
        samples.bary_derivatives = screen_bary_derivatives(samples, world, camera, pattern)
    return samples


def screen_bary_derivatives(samples, world, camera, pattern, *, threads=0):
    """(n, 4) float64 d(b1, b2)/dx, d(b1, b2)/dy of every sample (0 on misses), analytic per triangle.

    The rasterizer's texture footprints: the quotient rule on the corners' homogeneous screen
    coordinates (``src/core/raster/derivatives.h``), valid for corners behind the camera too.

    Parameters
    ----------
    samples : SurfaceSamples
    world : WorldMesh
    camera : CameraModel
    pattern : SamplePattern
    threads : int
        Threads of the core's pool (0: :func:`castline.threads.thread_count`); the result does not depend on it.
    """
    out = np.empty((samples.count, 4))
    _core.bary_derivatives(samples.object_id, samples.prim_id, camera.width, camera.height, world.face_offset,
                           world.faces, world.positions, camera.screen_from_world.matrix,
                           *pattern.kernel_arguments(camera.pixel_center), out, thread_count(threads))
    return out

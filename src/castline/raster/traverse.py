"""Coverage: screen triangles binned to tiles, then traversed in fixed point with a z-buffer.

:func:`traverse` covers the samples (LEE edge equations or scan-line spans, both
with the same fill rule), depth testing, counting, overwriting (painter) or
peeling layers; :func:`tile_bins` bins the triangles once for several traversals.
"""

import numpy as np

from castline import _core
from castline.records import record
from castline.sampling import POSITION_STEPS
from castline.threads import thread_count

TILE = 64
# What the traversal does at a covered sample (src/core/raster/depth.h): the z-buffer's depth test, count the
# covering triangles, overwrite (painter's algorithm: the last drawn wins), or keep the ``layer``-th drawn.
DEPTH_TEST, COUNT, OVERWRITE, LAYER = _core.DEPTH_TEST, _core.COUNT, _core.OVERWRITE, _core.LAYER
DEPTH_TEST_LAST = _core.DEPTH_TEST_LAST


@record
class TileBins:
    """Triangles binned to the screen's ``TILE`` px tiles, in submission order within each tile.

    Attributes
    ----------
    arguments : tuple
        The pattern's :meth:`SamplePattern.kernel_arguments`.
    start : (tiles + 1,) int64
        Tile b holds ``items[start[b]:start[b + 1]]``.
    items : (start[-1],) int64
        Triangle indices.
    tiles_x : int
    order : (tiles,) int64
        The order the core's threads take the tiles in, one at a time: busiest first.
    """

    arguments: tuple
    start: np.ndarray
    items: np.ndarray
    tiles_x: int
    order: np.ndarray


def tile_bins(tris, camera, pattern, *, threads=0):
    """Bin ``tris`` (ScreenTriangles) to tiles, each triangle to every tile its widened box touches.

    The core counts and fills the bins in chunks of ``_core.BIN_CHUNK`` triangles on ``threads`` threads
    (0: :func:`castline.threads.thread_count`), each chunk into its own slots: the bins are the same,
    in the same order, for any thread count.
    """
    arguments = pattern.kernel_arguments(camera.pixel_center)
    offsets, first, steps = arguments[:3]
    # the extreme offsets of the samples from their grid points
    extremes = np.concatenate([first, first + steps - 1]) / POSITION_STEPS if pattern.jittered else offsets
    height, width = camera.height, camera.width
    tiles_x, tiles_y = -(-width // TILE), -(-height // TILE)
    chunk_counts = np.empty((-(-len(tris.xy) // _core.BIN_CHUNK), tiles_x * tiles_y), np.int64)
    lo, hi = extremes.min(axis=0), extremes.max(axis=0)
    reach = (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))  # the offsets' range in x, then in y
    threads = thread_count(threads)
    _core.count_bins(tris.xy, *reach, width, height, TILE, tiles_x, chunk_counts, threads)
    counts = chunk_counts.sum(axis=0)
    start = np.concatenate([[0], np.cumsum(counts)])
    items = np.empty(start[-1], np.int64)
    _core.fill_bins(tris.xy, *reach, width, height, TILE, tiles_x, start, chunk_counts, items, threads)
    # the threads take one tile at a time as they free up: the busiest first, so none is left with a big one last
    order = np.argsort(-counts, kind="stable").astype(np.int64)
    return TileBins(arguments, start, items, tiles_x, order)


def depth_buffers(camera, k):
    """Uninitialised (k, height, width) buffers: int depth, float depth (one of them (1, 1, 1)), triangle ids.

    The tile kernels clear their own tiles, so nothing is filled here.
    """
    int_depth = camera.depth == "int"
    shape = (k, camera.height, camera.width)
    zbuf_i = np.empty(shape if int_depth else (1, 1, 1), np.int32)
    zbuf_f = np.empty((1, 1, 1) if int_depth else shape, np.float32)
    return zbuf_i, zbuf_f, np.empty(shape, np.int32)


def traverse(tris, camera, pattern, *, algorithm="lee", count=False, fill_rule="top-left", overwrite=False,
             layer=None, bins=None, threads=0, depth_ties="first", coverage="fixed"):
    """Cover the samples with screen triangles: fixed point, tile bins, z-buffered traversal.

    Parameters
    ----------
    tris : ScreenTriangles
    camera : CameraModel
    pattern : SamplePattern
    algorithm : {"lee", "scanline"}
        Linear edge equations over the bounding box, or spans between the
        long and short edges; both cover exactly the same samples.
    count : bool
        Count the triangles covering each sample instead of depth testing
        (for coverage checks).
    fill_rule : {"top-left", "none"}
        ``"none"``: every edge is inclusive, so samples exactly on a shared
        edge belong to both triangles (the classic mistake; for validation).
    overwrite : bool
        No depth test: the last triangle drawn at a sample wins (painter's algorithm).
    layer : int, optional
        No depth test: the ``layer``-th triangle drawn at a sample (from 0) wins, -1 where fewer cover it
        (depth peeling of triangles submitted front to back).
    coverage : {"fixed", "float"}
        Fixed-point edges on corners snapped to 1/256 px, or float64 edge functions at the exact sample
        positions (no snapping); the top-left rule decides exact zeros under both.
    depth_ties : {"first", "last"}
        Equal stored depths: the first drawn keeps the sample (``z < stored``), or the last drawn
        takes it (``z <= stored``, below MAXINT).
    bins : TileBins, optional
        ``tile_bins(tris, camera, pattern)``, to reuse over several traversals of the same triangles.
    threads : int
        Threads of the core's pool (0: :func:`castline.threads.thread_count`); the result does not depend on it.

    Returns
    -------
    tri_buf : (k, height, width) int32
        Winning triangle index (-1: none), or the coverage count.
    zbuf : (k, height, width) int32 or float32
        Depth buffer in the camera's format (MAXINT where nothing was drawn).
    """
    bins = bins if bins is not None else tile_bins(tris, camera, pattern)
    k, height, width = pattern.count, camera.height, camera.width
    int_depth = camera.depth == "int"
    zbuf_i, zbuf_f, tri_buf = depth_buffers(camera, k)
    depth_test = DEPTH_TEST_LAST if depth_ties == "last" else DEPTH_TEST
    mode = COUNT if count else OVERWRITE if overwrite else depth_test if layer is None else LAYER
    seen = np.empty((k, height, width) if mode == LAYER else (1, 1, 1), np.int32)
    _core.traverse_tiles(bins.order, tris.xy, tris.z, *bins.arguments, bins.start, bins.items, bins.tiles_x, TILE,
                         algorithm == "scanline", int_depth, mode, -1 if layer is None else layer, fill_rule == "none",
                         coverage == "float", zbuf_i, zbuf_f, seen, tri_buf, thread_count(threads))
    return tri_buf, (zbuf_i if int_depth else zbuf_f)

"""numba kernels of Warnock's area subdivision, on the z-buffer's fixed-point coverage and depth rule.

Each 64 px tile (with the triangles binned to it) is subdivided as a quad
tree, one tree per sample of the pattern, until a region is

* empty (no triangle can cover its samples: each is off the region's box,
  or has the whole box outside one of its edges),
* covered by one front-most triangle (every sample of the region inside it,
  and its depth there below every other triangle's depth anywhere in the
  region, after the z-buffer's rounding, ties to the first drawn),
* left with a single triangle (drawn by its edge functions alone), or
* one pixel: its sample resolved by the z-buffer's own test.

Coverage (snapped corners, top-left rule) and depth (the float plane of the
unsnapped corners) are the tile kernel's, so the result equals the
z-buffer's id buffer exactly.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.raster._kernels import (DEPTH_TEST, SUBPIXEL, _covers, _depth_test, _edge, _snap_origin,
                                     _snapped_corners, depth_plane)
from castline.sampling import jitter_steps

LEVELS = 16  # 64 px tiles need 7 levels; the stack has room for any tile size up to 2**15
# Per-tile statistics columns: regions visited, deepest level (tile = 1), and the leaves of each kind.
REGIONS, DEEPEST, EMPTY, COVERED, SINGLE, PIXEL = range(6)
STATS = 6
# A plane evaluated at a sample instead of a region corner may differ by rounding: this many ulps of its terms.
PLANE_ULPS = 8.0


@inline_kernel
def _quantized(z, int_depth):
    """The z-buffer's stored value of depth z (floor to int32, or float32), as float64."""
    if int_depth:
        return np.floor(z) if z < 2147483647.0 else 2147483647.0
    return np.float64(np.float32(z))


@inline_kernel
def _plane_range(plane, t, x_lo, x_hi, y_lo, y_hi):
    """Lowest and highest depth of triangle t's plane over a box of sample positions (pixels), widened by rounding."""
    z0, gx, gy, x0, y0 = plane[t, 0], plane[t, 1], plane[t, 2], plane[t, 3], plane[t, 4]
    a, b = gx * (x_lo - x0), gx * (x_hi - x0)
    c, d = gy * (y_lo - y0), gy * (y_hi - y0)
    low = z0 + min(a, b) + min(c, d)
    high = z0 + max(a, b) + max(c, d)
    slack = PLANE_ULPS * 2.0**-52 * (abs(z0) + max(abs(a), abs(b)) + max(abs(c), abs(d)))
    return low - slack, high + slack


@inline_kernel
def _sample_depth(plane, t, x, y):
    """The tile kernel's depth of triangle t at sample position (x, y) in pixels (same operation order)."""
    return plane[t, 0] + plane[t, 1] * (x - plane[t, 3]) + plane[t, 2] * (y - plane[t, 4])


@kernel
def warnock_tiles(lo, hi, tile_order, xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                  tiles_x, tile, width, height, int_depth, inclusive, zbuf_i, zbuf_f, tri_buf, stats):
    """Warnock's subdivision of tiles ``tile_order[lo:hi]``: ``tri_buf``, the depth buffer and ``stats`` rows.

    The arguments are those of :func:`castline.raster._kernels.raster_tiles`
    (z-buffer mode); ``stats[b]`` receives tile b's counts (columns
    ``REGIONS .. PIXEL``).  Each tile owns its pixels: no races.
    """
    for q in range(lo, hi):
        _warnock_tile(tile_order[q], xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                      tiles_x, tile, width, height, int_depth, inclusive, zbuf_i, zbuf_f, tri_buf, stats)


@kernel
def _warnock_tile(b, xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items, tiles_x, tile,
                  width, height, int_depth, inclusive, zbuf_i, zbuf_f, tri_buf, stats):
    jittered = jitter_first.shape[0] > 0
    tx0, ty0 = (b % tiles_x) * tile, (b // tiles_x) * tile
    tx1, ty1 = min(tx0 + tile, width) - 1, min(ty0 + tile, height) - 1
    for s in range(tri_buf.shape[0]):
        for j in range(ty0, ty1 + 1):
            for i in range(tx0, tx1 + 1):
                tri_buf[s, j, i] = -1
                if int_depth:
                    zbuf_i[s, j, i] = 2147483647
                else:
                    zbuf_f[s, j, i] = np.float32(2147483647.0)
    for c in range(STATS):
        stats[b, c] = 0
    m = bin_start[b + 1] - bin_start[b]
    if m == 0:
        stats[b, REGIONS] = stats[b, EMPTY] = tri_buf.shape[0]
        stats[b, DEEPEST] = 1
        return
    edges = np.empty((m, 12), np.int64)  # a, b, c, bias of the three edges, in fixed point
    box = np.empty((m, 4), np.int64)  # fixed-point bounds of the snapped corners: x lo, x hi, y lo, y hi
    plane = np.empty((m, 5))  # depth plane z0, gx, gy, x0, y0 of the unsnapped corners
    draws = np.empty(m, np.bool_)  # whether the triangle can cover anything
    lists = np.empty(m * (LEVELS + 2), np.int64)  # the regions' triangle lists, a stack: one per level
    regions = np.empty((4 * (LEVELS + 1), 7), np.int64)  # i0, j0, i1, j1, list start, list length, level
    for s in range(offsets.shape[0]):
        cx, cy = _snap_origin(offsets, jitter_first, s)
        qx_lo = qx_hi = qy_lo = qy_hi = 0
        if jittered:
            qx_lo, qy_lo = jitter_first[s, 0], jitter_first[s, 1]
            qx_hi, qy_hi = qx_lo + jitter_count[s, 0] - 1, qy_lo + jitter_count[s, 1] - 1
        for r in range(m):
            t = bin_items[bin_start[b] + r]
            det, gx, gy, x0, y0 = depth_plane(xy, zcorner, t)  # the tile kernel's own plane
            area, X0, Y0, X1, Y1, X2, Y2 = _snapped_corners(xy, t, cx, cy)
            draws[r] = det != 0.0 and area != 0
            if not draws[r]:
                continue
            plane[r, 0], plane[r, 1], plane[r, 2], plane[r, 3], plane[r, 4] = zcorner[t, 0], gx, gy, x0, y0
            a0, b0, c0, k0 = _edge(X1, Y1, X2, Y2)
            a1, b1, c1, k1 = _edge(X2, Y2, X0, Y0)
            a2, b2, c2, k2 = _edge(X0, Y0, X1, Y1)
            if inclusive:
                k0 = k1 = k2 = 0
            edges[r, 0], edges[r, 1], edges[r, 2], edges[r, 3] = a0, b0, c0, k0
            edges[r, 4], edges[r, 5], edges[r, 6], edges[r, 7] = a1, b1, c1, k1
            edges[r, 8], edges[r, 9], edges[r, 10], edges[r, 11] = a2, b2, c2, k2
            box[r, 0], box[r, 1] = min(X0, X1, X2), max(X0, X1, X2)
            box[r, 2], box[r, 3] = min(Y0, Y1, Y2), max(Y0, Y1, Y2)
        top = 0
        for r in range(m):  # the tile's list: bin order is submission order
            if draws[r]:
                lists[top] = r
                top += 1
        regions[0, 0], regions[0, 1], regions[0, 2], regions[0, 3] = tx0, ty0, tx1, ty1
        regions[0, 4], regions[0, 5], regions[0, 6] = 0, top, 1
        pending = 1
        while pending > 0:
            pending -= 1
            i0, j0, i1, j1 = regions[pending, 0], regions[pending, 1], regions[pending, 2], regions[pending, 3]
            start, count, level = regions[pending, 4], regions[pending, 5], regions[pending, 6]
            top = start + count  # this region's list is the top of the stack: its children's go after it
            stats[b, REGIONS] += 1
            stats[b, DEEPEST] = max(stats[b, DEEPEST], level)
            # the fixed-point box of every sample position of the region
            X_lo, X_hi = SUBPIXEL * i0 + qx_lo, SUBPIXEL * i1 + qx_hi
            Y_lo, Y_hi = SUBPIXEL * j0 + qy_lo, SUBPIXEL * j1 + qy_hi
            kept = top
            for e in range(start, start + count):
                r = lists[e]
                if (box[r, 1] >= X_lo and box[r, 0] <= X_hi and box[r, 3] >= Y_lo and box[r, 2] <= Y_hi
                        and not _outside(edges, r, X_lo, X_hi, Y_lo, Y_hi)):
                    lists[kept] = r
                    kept += 1
            n = kept - top
            if n == 0:
                stats[b, EMPTY] += 1
                continue
            if i0 == i1 and j0 == j1:
                stats[b, PIXEL] += 1
                _resolve(s, i0, j0, lists, top, kept, edges, plane, bin_items, bin_start[b], cx, cy, jittered,
                         jitter_first, jitter_count, seed, width, int_depth, zbuf_i, zbuf_f, tri_buf)
                continue
            if n == 1:
                stats[b, SINGLE] += 1
                _resolve_region(s, i0, j0, i1, j1, lists, top, kept, edges, plane, bin_items, bin_start[b], cx, cy,
                                jittered, jitter_first, jitter_count, seed, width, int_depth, zbuf_i, zbuf_f, tri_buf)
                continue
            # the box of sample positions in pixels, relative to the snapping origin's grid
            x_lo, x_hi = i0 + cx + qx_lo / SUBPIXEL, i1 + cx + qx_hi / SUBPIXEL
            y_lo, y_hi = j0 + cy + qy_lo / SUBPIXEL, j1 + cy + qy_hi / SUBPIXEL
            front = _front_cover(lists, top, kept, edges, plane, bin_items, bin_start[b], X_lo, X_hi, Y_lo, Y_hi,
                                 x_lo, x_hi, y_lo, y_hi, int_depth)
            if front >= 0:
                stats[b, COVERED] += 1
                lists[top] = front
                _resolve_region(s, i0, j0, i1, j1, lists, top, top + 1, edges, plane, bin_items, bin_start[b], cx,
                                cy, jittered, jitter_first, jitter_count, seed, width, int_depth, zbuf_i, zbuf_f,
                                tri_buf)
                continue
            # four quadrants (two halves for a one-pixel-wide region), all sharing the filtered list
            im, jm = (i0 + i1) // 2, (j0 + j1) // 2
            for quadrant in range(4):
                a_lo, a_hi = (i0, im) if quadrant % 2 == 0 else (im + 1, i1)
                c_lo, c_hi = (j0, jm) if quadrant // 2 == 0 else (jm + 1, j1)
                if a_lo > a_hi or c_lo > c_hi:
                    continue
                regions[pending, 0], regions[pending, 1], regions[pending, 2] = a_lo, c_lo, a_hi
                regions[pending, 3], regions[pending, 4], regions[pending, 5] = c_hi, top, n
                regions[pending, 6] = level + 1
                pending += 1


@inline_kernel
def _outside(edges, r, X_lo, X_hi, Y_lo, Y_hi):
    """Whether one of triangle r's edges has the whole fixed-point box on its outer side (it covers no sample there).

    An edge function is linear, so its largest value over the box is at the corner its gradient points to.
    """
    for e in range(3):
        a, b = edges[r, 4 * e], edges[r, 4 * e + 1]
        largest = (a * (X_hi if a > 0 else X_lo) + b * (Y_hi if b > 0 else Y_lo) + edges[r, 4 * e + 2]
                   + edges[r, 4 * e + 3])
        if largest < 0:
            return True
    return False


@inline_kernel
def _inside(edges, r, px, py):
    """Whether fixed-point point (px, py) passes triangle r's three biased edge functions."""
    return _covers(edges[r, 0], edges[r, 1], edges[r, 2], edges[r, 3], edges[r, 4], edges[r, 5], edges[r, 6],
                   edges[r, 7], edges[r, 8], edges[r, 9], edges[r, 10], edges[r, 11], px, py)


@kernel
def _front_cover(lists, lo, hi, edges, plane, bin_items, first, X_lo, X_hi, Y_lo, Y_hi, x_lo, x_hi, y_lo, y_hi,
                 int_depth):
    """The triangle of ``lists[lo:hi]`` that wins every sample of the region, or -1.

    It must contain the four corners of the region's sample box (so, being
    convex, every sample), and its highest depth there must beat every other
    triangle's lowest depth in the region after the z-buffer's rounding
    (equal stored values go to the triangle drawn first).
    """
    best, best_high = -1, np.inf
    for e in range(lo, hi):
        r = lists[e]
        if (_inside(edges, r, X_lo, Y_lo) and _inside(edges, r, X_hi, Y_lo) and _inside(edges, r, X_lo, Y_hi)
                and _inside(edges, r, X_hi, Y_hi)):
            high = _plane_range(plane, r, x_lo, x_hi, y_lo, y_hi)[1]
            if high < best_high:
                best, best_high = r, high
    if best < 0:
        return -1
    mine = _quantized(best_high, int_depth)
    for e in range(lo, hi):
        r = lists[e]
        if r == best:
            continue
        low = _plane_range(plane, r, x_lo, x_hi, y_lo, y_hi)[0]
        if not best_high < low:
            return -1
        # same stored depth: the z-buffer keeps the first drawn (bins hold submission order)
        if bin_items[first + r] < bin_items[first + best] and not mine < _quantized(low, int_depth):
            return -1
    return best


@kernel
def _resolve_region(s, i0, j0, i1, j1, lists, lo, hi, edges, plane, bin_items, first, cx, cy, jittered, jitter_first,
                    jitter_count, seed, width, int_depth, zbuf_i, zbuf_f, tri_buf):
    """Every pixel of the region resolved against the triangles ``lists[lo:hi]``."""
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            _resolve(s, i, j, lists, lo, hi, edges, plane, bin_items, first, cx, cy, jittered, jitter_first,
                     jitter_count, seed, width, int_depth, zbuf_i, zbuf_f, tri_buf)


@inline_kernel
def _resolve(s, i, j, lists, lo, hi, edges, plane, bin_items, first, cx, cy, jittered, jitter_first, jitter_count,
             seed, width, int_depth, zbuf_i, zbuf_f, tri_buf):
    """Sample s of pixel (i, j): the z-buffer's test over the triangles ``lists[lo:hi]`` in submission order."""
    qx = qy = 0
    if jittered:
        qx, qy = jitter_steps(jitter_first, jitter_count, seed, s, i, j, width)
    px, py = SUBPIXEL * i + qx, SUBPIXEL * j + qy
    x, y = i + cx + qx / SUBPIXEL, j + cy + qy / SUBPIXEL
    for e in range(lo, hi):
        r = lists[e]
        if not _inside(edges, r, px, py):
            continue
        z = _sample_depth(plane, r, x, y)
        # the z-buffer's own test (mode DEPTH_TEST never touches its last argument, the LAYER counter)
        _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, bin_items[first + r], DEPTH_TEST, -1, zbuf_i)

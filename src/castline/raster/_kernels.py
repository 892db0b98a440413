"""numba kernels of the rasterizer: binning, tile traversal (LEE or scan-line), sample rebuild.

Coverage uses fixed-point screen coordinates (8 sub-pixel bits) and exact
int64 edge functions ``E(P) = A Px + B Py + C`` with the top-left rule as a
bias (0 on top/left edges, -1 elsewhere; inside when ``E + bias >= 0``).
For a fixed pattern, geometry is shifted by each sample offset so samples
sit on the integer grid; for a jittered pattern, corners are snapped on the
integer grid and each pixel's sample sits its own number of 1/256 steps from
its grid point.
Depth and barycentrics come from float64 plane equations of the unsnapped
corners, evaluated per sample (never accumulated).
"""

import numpy as np

from castline._numba import inline_kernel, kernel, loop_kernel
from castline.sampling import POSITION_STEPS, jitter_steps, sample_offset

SUBPIXEL = POSITION_STEPS  # 8 sub-pixel bits, the grid jittered sample positions lie on


@inline_kernel
def _ceil_div(p, q):
    """ceil(p / q) for int64 with q > 0."""
    return -((-p) // q)


@inline_kernel
def _snap(value, centre):
    """Fixed-point coordinate (1/256 pixel, round to nearest even) of ``value`` shifted by ``-centre``."""
    return np.int64(round((value - centre) * SUBPIXEL))


@inline_kernel
def _snapped_corners(xy, t, cx, cy):
    """Triangle ``t`` in fixed point for the samples at offset (cx, cy), counter-clockwise on screen.

    Returns ``area, X0, Y0, X1, Y1, X2, Y2``: twice the signed area before the
    reordering (0: covers nothing; < 0: it was screen-clockwise, seen from the
    back, and corners 1 and 2 are swapped), then the corners.
    """
    # shifting the geometry by -centre puts this offset's samples on the integer grid
    X0, Y0 = _snap(xy[t, 0, 0], cx), _snap(xy[t, 0, 1], cy)
    X1, Y1 = _snap(xy[t, 1, 0], cx), _snap(xy[t, 1, 1], cy)
    X2, Y2 = _snap(xy[t, 2, 0], cx), _snap(xy[t, 2, 1], cy)
    area = (X1 - X0) * (Y2 - Y0) - (Y1 - Y0) * (X2 - X0)
    if area < 0:
        return area, X0, Y0, X2, Y2, X1, Y1
    return area, X0, Y0, X1, Y1, X2, Y2


@kernel
def bin_triangles(xy, c_lo_x, c_hi_x, c_lo_y, c_hi_y, width, height, tile, tiles_x, counts, items, fill):
    """Count (``fill`` False) or list (``fill`` True) triangles per tile in submission order.

    ``c_lo_x .. c_hi_y`` bound the sample offsets from the integer grid.
    A triangle goes into every tile that its bounding box, widened by the
    sample offsets and one pixel, touches (clamped to the viewport); the tile
    kernel then tests exact fixed-point bounds, so a spare tile costs only time.
    """
    cursor = counts.copy() if fill else counts
    for t in range(xy.shape[0]):
        x_lo = min(xy[t, 0, 0], xy[t, 1, 0], xy[t, 2, 0]) - c_hi_x - 1.0
        x_hi = max(xy[t, 0, 0], xy[t, 1, 0], xy[t, 2, 0]) - c_lo_x + 1.0
        y_lo = min(xy[t, 0, 1], xy[t, 1, 1], xy[t, 2, 1]) - c_hi_y - 1.0
        y_hi = max(xy[t, 0, 1], xy[t, 1, 1], xy[t, 2, 1]) - c_lo_y + 1.0
        if x_hi < 0.0 or y_hi < 0.0 or x_lo > width - 1.0 or y_lo > height - 1.0:
            continue
        i0, i1 = max(int(np.floor(x_lo)), 0), min(int(np.ceil(x_hi)), width - 1)
        j0, j1 = max(int(np.floor(y_lo)), 0), min(int(np.ceil(y_hi)), height - 1)
        for ty in range(j0 // tile, j1 // tile + 1):
            for tx in range(i0 // tile, i1 // tile + 1):
                b = ty * tiles_x + tx
                if fill:
                    items[cursor[b]] = t
                    cursor[b] += 1
                else:
                    counts[b] += 1


@inline_kernel
def _edge(xa, ya, xb, yb):
    """Coefficients and top-left bias of the oriented edge a -> b (interior: E >= 0)."""
    a = ya - yb
    b = xb - xa
    c = -(a * xa + b * ya)
    top_left = (yb < ya) or (yb == ya and xb > xa)  # left: going up; top: horizontal, going right
    return a, b, c, 0 if top_left else -1


# What the tile kernel does at a covered sample (``mode``): the z-buffer's depth test, count the covering
# triangles, overwrite (painter's algorithm: the last drawn wins), or keep the ``layer``-th drawn (depth peeling
# of triangles submitted in a depth order).
DEPTH_TEST, COUNT, OVERWRITE, LAYER = 0, 1, 2, 3


@inline_kernel
def _stored_int_depth(z):
    """The int z-buffer's value of screen depth z: its floor, MAXINT at or beyond MAXINT."""
    return np.int32(np.floor(z)) if z < 2147483647.0 else np.int32(2147483647)


@inline_kernel
def _write_depth(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t):
    """Store triangle t and its depth z (in the camera's format) at the sample, if it is below MAXINT.

    Returns whether it was stored: at or beyond MAXINT (past a pinhole's far plane) nothing is visible.
    """
    if int_depth:
        zi = _stored_int_depth(z)
        if zi == 2147483647:
            return False
        zbuf_i[s, j, i] = zi
    else:
        zf = np.float32(z)
        if not zf < np.float32(2147483647.0):
            return False
        zbuf_f[s, j, i] = zf
    tri_buf[s, j, i] = t
    return True


@loop_kernel
def _draw_in_order(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen):
    """Modes OVERWRITE (the last drawn wins) and LAYER (the ``layer``-th visible one drawn wins) at a sample."""
    if mode == OVERWRITE:
        _write_depth(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t)
    elif seen[s, j, i] == layer:
        seen[s, j, i] += _write_depth(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t)
    elif z < 2147483647.0 and (int_depth or np.float32(z) < np.float32(2147483647.0)):
        seen[s, j, i] += 1


@inline_kernel
def _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen):
    """The note's rule: write only if the new z is less (ties keep the first); or another ``mode``.

    ``seen`` counts the visible triangles drawn at each sample so far (mode LAYER only).
    """
    if mode == COUNT:
        tri_buf[s, j, i] += 1
    elif mode != DEPTH_TEST:  # one call, not inlined: the z-buffer's kernel compiles these modes once
        _draw_in_order(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen)
    elif int_depth:
        zi = _stored_int_depth(z)
        if zi < zbuf_i[s, j, i]:
            zbuf_i[s, j, i] = zi
            tri_buf[s, j, i] = t
    else:
        zf = np.float32(z)
        if zf < zbuf_f[s, j, i]:
            zbuf_f[s, j, i] = zf
            tri_buf[s, j, i] = t


@inline_kernel
def _covers(a0, b0, c0, k0, a1, b1, c1, k1, a2, b2, c2, k2, px, py):
    """Whether the fixed-point point (px, py) is inside all three biased edges."""
    return a0 * px + b0 * py + c0 + k0 >= 0 and a1 * px + b1 * py + c1 + k1 >= 0 and a2 * px + b2 * py + c2 + k2 >= 0


@inline_kernel
def depth_plane(xy, zcorner, t):
    """Triangle t's screen-depth plane ``z = z0 + gx (x - x0) + gy (y - y0)`` from its unsnapped corners.

    Every kernel that evaluates a triangle's depth takes the plane from here, so the z-buffer, Warnock's
    regions and the painter's pair check compute bit-identical depths.

    Returns
    -------
    det, gx, gy, x0, y0
        ``det``: twice the signed screen area (not nonzero: no plane, and gx = gy = 0).
    """
    x0, y0 = xy[t, 0, 0], xy[t, 0, 1]
    dx1, dy1 = xy[t, 1, 0] - x0, xy[t, 1, 1] - y0
    dx2, dy2 = xy[t, 2, 0] - x0, xy[t, 2, 1] - y0
    det = dx1 * dy2 - dy1 * dx2
    if not det != 0.0:
        return det, 0.0, 0.0, x0, y0
    dz1, dz2 = zcorner[t, 1] - zcorner[t, 0], zcorner[t, 2] - zcorner[t, 0]
    return det, (dz1 * dy2 - dz2 * dy1) / det, (dx1 * dz2 - dx2 * dz1) / det, x0, y0


@inline_kernel
def _snap_origin(offsets, jitter_first, s):
    """Offset the corners are snapped relative to for sample s: its fixed offset, or the grid point (jittered).

    Jittered samples lie on the fixed-point grid already, q / 256 from their grid point.
    """
    if jitter_first.shape[0] == 0:
        return offsets[s, 0], offsets[s, 1]
    return 0.0, 0.0


@loop_kernel
def raster_tile(b, xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items, tiles_x, tile, width,
                height, scanline, int_depth, mode, layer, inclusive, zbuf_i, zbuf_f, seen, tri_buf):
    """Tile b of :func:`raster_tiles`."""
    jittered = jitter_first.shape[0] > 0
    tx0 = (b % tiles_x) * tile
    ty0 = (b // tiles_x) * tile
    tx1 = min(tx0 + tile, width) - 1
    ty1 = min(ty0 + tile, height) - 1
    for s in range(tri_buf.shape[0]):
        for j in range(ty0, ty1 + 1):
            for i in range(tx0, tx1 + 1):
                tri_buf[s, j, i] = 0 if mode == COUNT else -1
                if mode == LAYER:
                    seen[s, j, i] = 0
                if int_depth:
                    zbuf_i[s, j, i] = 2147483647  # MAXINT
                else:
                    zbuf_f[s, j, i] = np.float32(2147483647.0)
    for item in range(bin_start[b], bin_start[b + 1]):
        t = bin_items[item]
        # float depth plane of the unsnapped corners: z = z0 + gx (x - x0) + gy (y - y0)
        det, gx, gy, x0, y0 = depth_plane(xy, zcorner, t)
        if not det != 0.0:
            continue  # no area on screen (edge-on, or collapsed by float rounding): covers nothing
        for s in range(offsets.shape[0]):
            cx, cy = _snap_origin(offsets, jitter_first, s)
            # the range of the sample's steps from its grid point: one value for a fixed pattern
            qx_lo = qx_hi = qy_lo = qy_hi = 0
            if jittered:
                qx_lo, qy_lo = jitter_first[s, 0], jitter_first[s, 1]
                qx_hi, qy_hi = qx_lo + jitter_count[s, 0] - 1, qy_lo + jitter_count[s, 1] - 1
            # culled back faces never get here: a clockwise triangle is drawn reordered
            area, X0, Y0, X1, Y1, X2, Y2 = _snapped_corners(xy, t, cx, cy)
            if area == 0:
                continue  # degenerate after snapping: covers nothing
            i0 = max(_ceil_div(min(X0, X1, X2) - qx_hi, SUBPIXEL), tx0)
            i1 = min((max(X0, X1, X2) - qx_lo) // SUBPIXEL, tx1)
            j0 = max(_ceil_div(min(Y0, Y1, Y2) - qy_hi, SUBPIXEL), ty0)
            j1 = min((max(Y0, Y1, Y2) - qy_lo) // SUBPIXEL, ty1)
            if i0 > i1 or j0 > j1:
                continue
            # Edge k is opposite corner k.
            a0, b0, c0, k0 = _edge(X1, Y1, X2, Y2)
            a1, b1, c1, k1 = _edge(X2, Y2, X0, Y0)
            a2, b2, c2, k2 = _edge(X0, Y0, X1, Y1)
            if inclusive:
                k0 = k1 = k2 = 0
            if scanline:
                # Corners sorted by y; the long edge joins top and bottom (opposite the middle
                # corner); the short edge switches at the middle corner's row.
                ys = (Y0, Y1, Y2)
                top, mid, bottom = 0, 1, 2
                if ys[mid] < ys[top]:
                    top, mid = mid, top
                if ys[bottom] < ys[mid]:
                    mid, bottom = bottom, mid
                if ys[mid] < ys[top]:
                    top, mid = mid, top
                y_mid = ys[mid]
            for j in range(j0, j1 + 1):
                py = SUBPIXEL * j
                if scanline:
                    lo, hi = i0, i1
                    for e in range(3):
                        # upper half: long edge + edge opposite the bottom corner; lower half:
                        # long edge + edge opposite the top corner; at the middle row: all three.
                        # Jittered, the span holds every step the row's samples can take (a superset)
                        # and each sample is tested on its own.
                        if (py + qy_hi < y_mid and e == top) or (py + qy_lo > y_mid and e == bottom):
                            continue
                        ea, eb, ec, ek = (a0, b0, c0, k0) if e == 0 else ((a1, b1, c1, k1) if e == 1
                                                                           else (a2, b2, c2, k2))
                        rest = eb * py + ec + ek + max(eb * qy_lo, eb * qy_hi) + max(ea * qx_lo, ea * qx_hi)
                        if ea > 0:
                            lo = max(lo, _ceil_div(-rest, SUBPIXEL * ea))
                        elif ea < 0:
                            hi = min(hi, rest // (-SUBPIXEL * ea))
                        elif rest < 0:
                            hi = lo - 1
                    for i in range(lo, hi + 1):
                        qx = qy = 0
                        if jittered:
                            qx, qy = jitter_steps(jitter_first, jitter_count, seed, s, i, j, width)
                            if not _covers(a0, b0, c0, k0, a1, b1, c1, k1, a2, b2, c2, k2,
                                           SUBPIXEL * i + qx, py + qy):
                                continue
                        z = (zcorner[t, 0] + gx * (i + cx + qx / SUBPIXEL - x0)
                             + gy * (j + cy + qy / SUBPIXEL - y0))
                        _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen)
                elif jittered:  # each sample at its own step: the edge functions evaluated directly
                    for i in range(i0, i1 + 1):
                        qx, qy = jitter_steps(jitter_first, jitter_count, seed, s, i, j, width)
                        if _covers(a0, b0, c0, k0, a1, b1, c1, k1, a2, b2, c2, k2, SUBPIXEL * i + qx, py + qy):
                            z = (zcorner[t, 0] + gx * (i + cx + qx / SUBPIXEL - x0)
                                 + gy * (j + cy + qy / SUBPIXEL - y0))
                            _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen)
                else:
                    e0 = a0 * SUBPIXEL * i0 + b0 * py + c0 + k0
                    e1 = a1 * SUBPIXEL * i0 + b1 * py + c1 + k1
                    e2 = a2 * SUBPIXEL * i0 + b2 * py + c2 + k2
                    for i in range(i0, i1 + 1):
                        if e0 >= 0 and e1 >= 0 and e2 >= 0:
                            z = zcorner[t, 0] + gx * (i + cx - x0) + gy * (j + cy - y0)
                            _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, mode, layer, seen)
                        e0 += SUBPIXEL * a0
                        e1 += SUBPIXEL * a1
                        e2 += SUBPIXEL * a2


@loop_kernel
def raster_tiles(lo, hi, tile_order, xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                 tiles_x, tile, width, height, scanline, int_depth, mode, layer, inclusive, zbuf_i, zbuf_f, seen,
                 tri_buf):
    """Traverse the triangles of tiles ``tile_order[lo:hi]`` in submission order; ranges run in parallel.

    Each tile owns its pixels, so the z-buffer has no races and the result is
    independent of the thread count.  Each tile first clears its own part of
    the buffers (z to MAXINT; ``tri_buf`` to -1, or 0 in mode COUNT), then
    ``tri_buf`` receives the winning triangle per sample, or (``mode`` COUNT) the
    number of triangles covering it; OVERWRITE keeps the last drawn, LAYER the
    ``layer``-th drawn (from 0; ``seen`` counts them, ``tri_buf`` is -1 where fewer cover it); like the
    depth test, those two draw nothing at or beyond MAXINT.  ``inclusive`` drops the top-left rule
    (render.fill_rule = "none"): a sample exactly on an edge is inside both
    triangles that share it, and the depth test keeps the first drawn.
    The pattern arguments are :meth:`SamplePattern.kernel_arguments`.
    """
    for q in range(lo, hi):
        raster_tile(tile_order[q], xy, zcorner, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                    tiles_x, tile, width, height, scanline, int_depth, mode, layer, inclusive, zbuf_i, zbuf_f, seen,
                    tri_buf)


@loop_kernel
def rebuild_samples(lo, hi, tri_buf, xy, inv_w, clip_slot, clip_bary, face, face_object, face_offset, offsets,
                    jitter_first, jitter_count, seed, faces, positions, object_id, prim_id, bary, world_position):
    """Per sample: object, primitive, perspective-correct source barycentrics, world point.

    Screen-linear weights l come from the float corners; ``b ~ l_i / w_i``
    normalised gives the perspective-correct blend of the corners'
    source barycentrics.  A covered sample lies inside the *snapped* corners,
    so it may sit up to 1/512 pixel outside the float triangle; its
    screen-linear weights are clamped to [0, 1] and renormalised (Embree's
    hits have weights in [0, 1] too), so a sliver never extrapolates.
    The clamped weights sum to at least 1, so the normalisation is finite.
    Where rounding at the sample cancels a sliver's area exactly, the corners
    get equal screen weights.  The pattern arguments are
    :meth:`SamplePattern.kernel_arguments`.  Rows ``lo..hi - 1`` of the (k height) sample rows.
    """
    k, height, width = tri_buf.shape
    fixed = jitter_first.shape[0] == 0  # no jitter: one offset per sample index, read once a row
    ox = oy = 0.0
    for r in range(lo, hi):
        s = r // height
        j = r % height
        if fixed:
            ox, oy = offsets[s, 0], offsets[s, 1]
        for i in range(width):
            n = r * width + i
            t = tri_buf[s, j, i]
            if t < 0:
                object_id[n] = -1
                prim_id[n] = -1
                bary[n, 0] = bary[n, 1] = bary[n, 2] = 0.0
                world_position[n, 0] = world_position[n, 1] = world_position[n, 2] = 0.0
                continue
            if not fixed:
                ox, oy = sample_offset(offsets, jitter_first, jitter_count, seed, s, i, j, width)
            px, py = i + ox, j + oy
            xa, ya = xy[t, 0, 0] - px, xy[t, 0, 1] - py
            xb, yb = xy[t, 1, 0] - px, xy[t, 1, 1] - py
            xc, yc = xy[t, 2, 0] - px, xy[t, 2, 1] - py
            e0, e1, e2 = xb * yc - yb * xc, xc * ya - yc * xa, xa * yb - ya * xb
            area = e0 + e1 + e2  # the float area (the tile kernel draws no triangle without one)
            if not area != 0.0:  # rounding at this sample cancelled a sliver's area: equal weights
                e0 = e1 = e2 = area = 1.0
            l0 = min(max(e0 / area, 0.0), 1.0) * inv_w[t, 0]
            l1 = min(max(e1 / area, 0.0), 1.0) * inv_w[t, 1]
            l2 = min(max(e2 / area, 0.0), 1.0) * inv_w[t, 2]
            inv_total = 1.0 / (l0 + l1 + l2)
            b0, b1, b2 = l0 * inv_total, l1 * inv_total, l2 * inv_total
            f = face[t]
            q = clip_slot[t]
            if q >= 0:  # clipped: blend the piece's corners' source barycentrics
                b0, b1, b2 = (b0 * clip_bary[q, 0, 0] + b1 * clip_bary[q, 1, 0] + b2 * clip_bary[q, 2, 0],
                              b0 * clip_bary[q, 0, 1] + b1 * clip_bary[q, 1, 1] + b2 * clip_bary[q, 2, 1],
                              b0 * clip_bary[q, 0, 2] + b1 * clip_bary[q, 1, 2] + b2 * clip_bary[q, 2, 2])
            bary[n, 0], bary[n, 1], bary[n, 2] = b0, b1, b2
            v0, v1, v2 = faces[f, 0], faces[f, 1], faces[f, 2]
            for c in range(3):
                world_position[n, c] = b0 * positions[v0, c] + b1 * positions[v1, c] + b2 * positions[v2, c]
            o = face_object[f]
            object_id[n] = o
            prim_id[n] = f - face_offset[o]


@inline_kernel
def screen_point(screen, x, y, zc, w):
    """X_sp after the divide: clip (x, y, z, w) with w > 0 -> screen (x, y, z)."""
    return (screen[0, 0] * (x / w) + screen[0, 3], screen[1, 1] * (y / w) + screen[1, 3],
            screen[2, 2] * (zc / w) + screen[2, 3])


@kernel
def project_clip_points(clip, screen, xy, z, inv_w):
    """Screen position, z and 1/w of (n, 4) clip points (w > 0), into (n, 2), (n,), (n,)."""
    for v in range(clip.shape[0]):
        xy[v, 0], xy[v, 1], z[v] = screen_point(screen, clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3])
        inv_w[v] = 1.0 / clip[v, 3]


# Outcodes of a vertex: beyond a frustum plane (sides, near z < 0, far z > w), or beyond the guard band.
OUT_RIGHT, OUT_LEFT, OUT_UP, OUT_DOWN, OUT_NEAR, OUT_FAR, OUT_GUARD = 1, 2, 4, 8, 16, 32, 64
OUT_FRUSTUM = OUT_RIGHT | OUT_LEFT | OUT_UP | OUT_DOWN | OUT_NEAR | OUT_FAR


@kernel
def project_vertices(lo, hi, positions, ndc_from_world, screen, side_x, side_y, guard_x, guard_y, has_far,
                     clip, xy, z, outcode):
    """Clip coordinates, outcodes and (in front of the near plane) screen position of vertices ``lo..hi - 1``."""
    m = ndc_from_world
    for v in range(lo, hi):
        px, py, pz = positions[v, 0], positions[v, 1], positions[v, 2]
        x = m[0, 0] * px + m[0, 1] * py + m[0, 2] * pz + m[0, 3]
        y = m[1, 0] * px + m[1, 1] * py + m[1, 2] * pz + m[1, 3]
        zc = m[2, 0] * px + m[2, 1] * py + m[2, 2] * pz + m[2, 3]
        w = m[3, 0] * px + m[3, 1] * py + m[3, 2] * pz + m[3, 3]
        clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3] = x, y, zc, w
        code = 0
        if x > side_x * w:
            code |= OUT_RIGHT
        if x < -side_x * w:
            code |= OUT_LEFT
        if y > side_y * w:
            code |= OUT_UP
        if y < -side_y * w:
            code |= OUT_DOWN
        if zc < 0.0:
            code |= OUT_NEAR
        if has_far and zc > w:
            code |= OUT_FAR
        if abs(x) > guard_x * w or abs(y) > guard_y * w:
            code |= OUT_GUARD
        outcode[v] = code
        if zc >= 0.0:  # w > 0 here: safe to divide
            xy[v, 0], xy[v, 1], z[v] = screen_point(screen, x, y, zc, w)
        else:
            xy[v, 0] = xy[v, 1] = z[v] = np.nan  # never read: such faces are clipped first


@kernel
def classify_faces(lo, hi, faces, outcode, dropped, status):
    """Vertex stage, per face of ``lo..hi - 1``: 0 dropped, 1 drawn as is, -1 needs homogeneous clipping.

    Dropped: faces of ``world.dropped_faces`` (no area, or culled back faces),
    and faces with all corners beyond one frustum plane (the AND of their outcodes).
    """
    for f in range(lo, hi):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        if dropped[f] or outcode[a] & outcode[b] & outcode[c] & OUT_FRUSTUM:
            status[f] = 0
        elif (outcode[a] | outcode[b] | outcode[c]) & (OUT_NEAR | OUT_GUARD):
            status[f] = -1
        else:
            status[f] = 1


@kernel
def emit_faces(lo, hi, faces, clip, vertex_xy, vertex_z, status, slot, xy, z, inv_w, face, clip_slot):
    """Write every face of ``lo..hi - 1`` with status 1 into its output slot (projected, unclipped)."""
    for f in range(lo, hi):
        if status[f] != 1:
            continue
        t = slot[f]
        face[t] = f
        clip_slot[t] = -1
        for k in range(3):
            v = faces[f, k]
            inv_w[t, k] = 1.0 / clip[v, 3]
            xy[t, k, 0], xy[t, k, 1] = vertex_xy[v, 0], vertex_xy[v, 1]
            z[t, k] = vertex_z[v]


@kernel
def sample_edge_tests(xy, zcorner, offsets, jitter_first, jitter_count, seed, width, tri, sample, col, row,
                      inside_snapped, on_snapped_edge, inside_exact, edge_gap, plane_z):
    """Why a triangle covers a sample or not: the tile kernel's fixed-point test beside the exact one.

    For each (triangle ``tri[q]``, sample ``sample[q]`` of pixel (``col[q]``, ``row[q]``)):
    ``inside_snapped`` is the tile kernel's coverage (snapped corners, top-left
    rule); ``on_snapped_edge`` marks a sample exactly on a snapped edge (the
    fill rule decided); ``inside_exact`` is coverage by the unsnapped float64
    corners; ``edge_gap`` the distance in pixels to the nearest unsnapped edge segment;
    ``plane_z`` the screen z of the triangle's plane there (inf without area).
    The pattern arguments are :meth:`SamplePattern.kernel_arguments`.
    """
    for q in range(tri.shape[0]):
        t, s, i, j = tri[q], sample[q], col[q], row[q]
        cx, cy = _snap_origin(offsets, jitter_first, s)
        area, X0, Y0, X1, Y1, X2, Y2 = _snapped_corners(xy, t, cx, cy)
        a0, b0, c0, k0 = _edge(X1, Y1, X2, Y2)
        a1, b1, c1, k1 = _edge(X2, Y2, X0, Y0)
        a2, b2, c2, k2 = _edge(X0, Y0, X1, Y1)
        qx = qy = 0
        if jitter_first.shape[0] > 0:
            qx, qy = jitter_steps(jitter_first, jitter_count, seed, s, i, j, width)
        px, py = SUBPIXEL * i + qx, SUBPIXEL * j + qy
        e0, e1, e2 = a0 * px + b0 * py + c0, a1 * px + b1 * py + c1, a2 * px + b2 * py + c2
        inside_snapped[q] = area != 0 and e0 + k0 >= 0 and e1 + k1 >= 0 and e2 + k2 >= 0
        on_snapped_edge[q] = area != 0 and min(e0, e1, e2) == 0
        # the same sample against the float corners
        ox, oy = sample_offset(offsets, jitter_first, jitter_count, seed, s, i, j, width)
        x, y = i + ox, j + oy
        det = (xy[t, 1, 0] - xy[t, 0, 0]) * (xy[t, 2, 1] - xy[t, 0, 1]) - \
              (xy[t, 1, 1] - xy[t, 0, 1]) * (xy[t, 2, 0] - xy[t, 0, 0])
        sign = 1.0 if det >= 0.0 else -1.0
        inside = det != 0.0
        gap = np.inf
        for e in range(3):
            ax, ay = xy[t, (e + 1) % 3, 0], xy[t, (e + 1) % 3, 1]
            bx, by = xy[t, (e + 2) % 3, 0], xy[t, (e + 2) % 3, 1]
            value = sign * ((bx - ax) * (y - ay) - (by - ay) * (x - ax))
            inside = inside and value >= 0.0
            # distance to the edge segment (not its line): the nearest point clamped to the segment
            ex, ey = bx - ax, by - ay
            squared = ex * ex + ey * ey
            u = min(max(((x - ax) * ex + (y - ay) * ey) / squared, 0.0), 1.0) if squared > 0.0 else 0.0
            gap = min(gap, np.sqrt((x - ax - u * ex) ** 2 + (y - ay - u * ey) ** 2))
        inside_exact[q] = inside
        edge_gap[q] = gap
        if det != 0.0:
            _, gx, gy, x0, y0 = depth_plane(xy, zcorner, t)
            plane_z[q] = zcorner[t, 0] + gx * (x - x0) + gy * (y - y0)
        else:
            plane_z[q] = np.inf

"""numba kernels of the rasterizer: binning, tile traversal (LEE or scan-line), sample rebuild.

Coverage uses fixed-point screen coordinates (8 sub-pixel bits) and exact
int64 edge functions ``E(P) = A Px + B Py + C`` with the top-left rule as a
bias (0 on top/left edges, -1 elsewhere; inside when ``E + bias >= 0``).
Geometry is shifted by each sample offset so samples sit on the integer grid.
Depth and barycentrics come from float64 plane equations of the unsnapped
corners, evaluated per sample (never accumulated).
"""

import numpy as np
from numba import prange

from castline._numba import inline_kernel, kernel, parallel_kernel

SUBPIXEL = 256  # 8 sub-pixel bits


@inline_kernel
def _ceil_div(p, q):
    """ceil(p / q) for int64 with q > 0."""
    return -((-p) // q)


@kernel
def bin_triangles(fixed, width, height, tile, tiles_x, tiles_y, counts, items, fill):
    """Count (``fill`` False) or list (``fill`` True) triangles per tile in submission order.

    ``fixed`` is (T, k, 3, 2) int64; a triangle goes into every tile its
    bounding box (over all sample offsets, clamped to the viewport) touches.
    """
    cursor = counts.copy() if fill else counts
    for t in range(fixed.shape[0]):
        xmin = ymin = np.int64(1) << 62
        xmax = ymax = -(np.int64(1) << 62)
        for s in range(fixed.shape[1]):
            for v in range(3):
                xmin = min(xmin, fixed[t, s, v, 0])
                xmax = max(xmax, fixed[t, s, v, 0])
                ymin = min(ymin, fixed[t, s, v, 1])
                ymax = max(ymax, fixed[t, s, v, 1])
        i0 = max(_ceil_div(xmin, SUBPIXEL), 0)
        i1 = min(xmax // SUBPIXEL, width - 1)
        j0 = max(_ceil_div(ymin, SUBPIXEL), 0)
        j1 = min(ymax // SUBPIXEL, height - 1)
        if i0 > i1 or j0 > j1:
            continue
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


@inline_kernel
def _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, count):
    """The note's rule: write only if the new z is less (ties keep the first).

    With ``count`` the sample's coverage count is incremented instead.
    """
    if count:
        tri_buf[s, j, i] += 1
    elif int_depth:
        zi = np.int32(np.floor(z)) if z < 2147483647.0 else np.int32(2147483647)
        if zi < zbuf_i[s, j, i]:
            zbuf_i[s, j, i] = zi
            tri_buf[s, j, i] = t
    else:
        zf = np.float32(z)
        if zf < zbuf_f[s, j, i]:
            zbuf_f[s, j, i] = zf
            tri_buf[s, j, i] = t


@parallel_kernel
def raster_tiles(fixed, cull, xy, zcorner, centres, tile_order, bin_start, bin_items, tiles_x, tile,
                 width, height, scanline, int_depth, count, zbuf_i, zbuf_f, tri_buf):
    """Traverse every tile's triangles in submission order; tiles run in parallel.

    Each tile owns its pixels, so the z-buffer has no races and the result is
    independent of the thread count.  ``tri_buf`` receives the winning
    triangle per sample, or (``count``) the number of triangles covering it.
    """
    for q in prange(tile_order.shape[0]):
        b = tile_order[q]
        tx0 = (b % tiles_x) * tile
        ty0 = (b // tiles_x) * tile
        tx1 = min(tx0 + tile, width) - 1
        ty1 = min(ty0 + tile, height) - 1
        for item in range(bin_start[b], bin_start[b + 1]):
            t = bin_items[item]
            # float depth plane of the unsnapped corners: z = z0 + gx (x - x0) + gy (y - y0)
            x0, y0 = xy[t, 0, 0], xy[t, 0, 1]
            dx1, dy1 = xy[t, 1, 0] - x0, xy[t, 1, 1] - y0
            dx2, dy2 = xy[t, 2, 0] - x0, xy[t, 2, 1] - y0
            det = dx1 * dy2 - dy1 * dx2
            dz1, dz2 = zcorner[t, 1] - zcorner[t, 0], zcorner[t, 2] - zcorner[t, 0]
            gx = (dz1 * dy2 - dz2 * dy1) / det if det != 0.0 else 0.0
            gy = (dx1 * dz2 - dx2 * dz1) / det if det != 0.0 else 0.0
            for s in range(fixed.shape[1]):
                X0, Y0 = fixed[t, s, 0, 0], fixed[t, s, 0, 1]
                X1, Y1 = fixed[t, s, 1, 0], fixed[t, s, 1, 1]
                X2, Y2 = fixed[t, s, 2, 0], fixed[t, s, 2, 1]
                area = (X1 - X0) * (Y2 - Y0) - (Y1 - Y0) * (X2 - X0)
                if area == 0:
                    continue  # degenerate after snapping: covers nothing
                if area < 0:  # screen-clockwise = back-facing (see clip.py)
                    if cull[t]:
                        continue
                    X1, Y1, X2, Y2 = X2, Y2, X1, Y1
                i0 = max(_ceil_div(min(X0, X1, X2), SUBPIXEL), tx0)
                i1 = min(max(X0, X1, X2) // SUBPIXEL, tx1)
                j0 = max(_ceil_div(min(Y0, Y1, Y2), SUBPIXEL), ty0)
                j1 = min(max(Y0, Y1, Y2) // SUBPIXEL, ty1)
                if i0 > i1 or j0 > j1:
                    continue
                # Edge k is opposite corner k.
                a0, b0, c0, k0 = _edge(X1, Y1, X2, Y2)
                a1, b1, c1, k1 = _edge(X2, Y2, X0, Y0)
                a2, b2, c2, k2 = _edge(X0, Y0, X1, Y1)
                cx, cy = centres[s, 0], centres[s, 1]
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
                            # long edge + edge opposite the top corner; at the middle row: all three
                            if (py < y_mid and e == top) or (py > y_mid and e == bottom):
                                continue
                            ea, eb, ec, ek = (a0, b0, c0, k0) if e == 0 else ((a1, b1, c1, k1) if e == 1
                                                                               else (a2, b2, c2, k2))
                            rest = eb * py + ec + ek
                            if ea > 0:
                                lo = max(lo, _ceil_div(-rest, SUBPIXEL * ea))
                            elif ea < 0:
                                hi = min(hi, rest // (-SUBPIXEL * ea))
                            elif rest < 0:
                                hi = lo - 1
                        for i in range(lo, hi + 1):
                            z = zcorner[t, 0] + gx * (i + cx - x0) + gy * (j + cy - y0)
                            _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, count)
                    else:
                        e0 = a0 * SUBPIXEL * i0 + b0 * py + c0 + k0
                        e1 = a1 * SUBPIXEL * i0 + b1 * py + c1 + k1
                        e2 = a2 * SUBPIXEL * i0 + b2 * py + c2 + k2
                        for i in range(i0, i1 + 1):
                            if e0 >= 0 and e1 >= 0 and e2 >= 0:
                                z = zcorner[t, 0] + gx * (i + cx - x0) + gy * (j + cy - y0)
                                _depth_test(s, j, i, z, int_depth, zbuf_i, zbuf_f, tri_buf, t, count)
                            e0 += SUBPIXEL * a0
                            e1 += SUBPIXEL * a1
                            e2 += SUBPIXEL * a2


@parallel_kernel
def rebuild_samples(tri_buf, xy, inv_w, corner_bary, face, face_object, face_offset, centres,
                    faces, positions, object_id, prim_id, bary, world_position):
    """Per sample: object, primitive, perspective-correct source barycentrics, world point.

    Screen-linear weights l come from the float corners; ``b ~ l_i / w_i``
    normalised gives the perspective-correct blend of the corners'
    source barycentrics.
    """
    k, height, width = tri_buf.shape
    for r in prange(k * height):
        s = r // height
        j = r % height
        py = j + centres[s, 1]
        for i in range(width):
            n = r * width + i
            t = tri_buf[s, j, i]
            if t < 0:
                object_id[n] = -1
                prim_id[n] = -1
                bary[n, 0] = bary[n, 1] = bary[n, 2] = 0.0
                world_position[n, 0] = world_position[n, 1] = world_position[n, 2] = 0.0
                continue
            px = i + centres[s, 0]
            xa, ya = xy[t, 0, 0] - px, xy[t, 0, 1] - py
            xb, yb = xy[t, 1, 0] - px, xy[t, 1, 1] - py
            xc, yc = xy[t, 2, 0] - px, xy[t, 2, 1] - py
            l0 = (xb * yc - yb * xc) * inv_w[t, 0]
            l1 = (xc * ya - yc * xa) * inv_w[t, 1]
            l2 = (xa * yb - ya * xb) * inv_w[t, 2]
            total = l0 + l1 + l2
            l0, l1, l2 = l0 / total, l1 / total, l2 / total
            f = face[t]
            for c in range(3):
                bary[n, c] = l0 * corner_bary[t, 0, c] + l1 * corner_bary[t, 1, c] + l2 * corner_bary[t, 2, c]
            for c in range(3):
                world_position[n, c] = (bary[n, 0] * positions[faces[f, 0], c] + bary[n, 1] * positions[faces[f, 1], c]
                                        + bary[n, 2] * positions[faces[f, 2], c])
            o = face_object[f]
            object_id[n] = o
            prim_id[n] = f - face_offset[o]


@parallel_kernel
def classify_faces(clip, faces, screen, guard_x, guard_y, side_x, side_y, has_far, cull_face, status):
    """Vertex stage, per face: 0 dropped, 1 drawn as is, -1 needs homogeneous clipping.

    Dropped: all corners beyond one frustum plane (sides at ``side_x/side_y``
    times w, near ``z < 0``, far ``z > w`` when ``has_far``), or clearly
    back-facing on a closed object (screen area below minus the largest
    change 1/256-pixel snapping could make; the tile kernel culls the rest
    exactly).
    """
    for f in prange(faces.shape[0]):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        out = 0
        clip_needed = False
        for plane in range(6):
            beyond = 0
            for v in (a, b, c):
                x, y, z, w = clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3]
                if plane == 0:
                    hit = x > side_x * w
                elif plane == 1:
                    hit = x < -side_x * w
                elif plane == 2:
                    hit = y > side_y * w
                elif plane == 3:
                    hit = y < -side_y * w
                elif plane == 4:
                    hit = z < 0.0
                    clip_needed |= hit or abs(x) > guard_x * w or abs(y) > guard_y * w
                else:
                    hit = has_far and z > w
                beyond += hit
            if beyond == 3:
                out = 1
        if out:
            status[f] = 0
            continue
        if clip_needed:
            status[f] = -1
            continue
        if cull_face[f]:
            x0 = screen[0, 0] * clip[a, 0] / clip[a, 3] + screen[0, 3]
            y0 = screen[1, 1] * clip[a, 1] / clip[a, 3] + screen[1, 3]
            x1 = screen[0, 0] * clip[b, 0] / clip[b, 3] + screen[0, 3]
            y1 = screen[1, 1] * clip[b, 1] / clip[b, 3] + screen[1, 3]
            x2 = screen[0, 0] * clip[c, 0] / clip[c, 3] + screen[0, 3]
            y2 = screen[1, 1] * clip[c, 1] / clip[c, 3] + screen[1, 3]
            area = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
            perimeter = (abs(x1 - x0) + abs(y1 - y0) + abs(x2 - x1) + abs(y2 - y1)
                         + abs(x0 - x2) + abs(y0 - y2))
            if area < -(perimeter / 64.0 + 1e-3):  # screen-clockwise = back-facing (see clip.py)
                status[f] = 0
                continue
        status[f] = 1


@parallel_kernel
def emit_faces(clip, faces, screen, status, slot, xy, z, inv_w, corner_bary, face):
    """Write every face with status 1 into its output slot (projected, unclipped)."""
    for f in prange(faces.shape[0]):
        if status[f] != 1:
            continue
        t = slot[f]
        face[t] = f
        for k in range(3):
            v = faces[f, k]
            iw = 1.0 / clip[v, 3]
            inv_w[t, k] = iw
            xy[t, k, 0] = screen[0, 0] * clip[v, 0] * iw + screen[0, 3]
            xy[t, k, 1] = screen[1, 1] * clip[v, 1] * iw + screen[1, 3]
            z[t, k] = screen[2, 2] * clip[v, 2] * iw
            for c in range(3):
                corner_bary[t, k, c] = 1.0 if c == k else 0.0

"""numba kernels of the painter's algorithm's ambiguity check: overlapping pairs and their depth relation."""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.raster._kernels import depth_plane

# Two footprints overlap when their intersection has more than this area (pixels squared): touching along a
# shared edge or at a corner is not an overlap.
OVERLAP_AREA = 1e-9
# Depth difference below which two planes are tied: this fraction of 1 + the largest |screen z| of the pair.
DEPTH_TIE = 1e-9
# Relation of a pair (a, b), a < b: which one is in front over the whole overlap, both in turn, or neither
# (coplanar: a depth tie, which the z-buffer gives to the first drawn and the painter to the last).
A_FRONT, B_FRONT, CROSSING, TIED = 0, 1, 2, 3


@kernel
def candidate_pairs(tile_start, tile_items, tiles_x, tile, width, height, xy, z, fill, pairs):
    """Pairs of triangles whose screen boxes and depth ranges overlap, each counted in one tile.

    A pair is counted in the tile holding the low corner of its boxes'
    intersection (clamped into the viewport), so it is found once; pairs
    whose intersection lies outside the viewport are left out.  With
    ``fill`` False returns the count; else writes (count, 2) rows into ``pairs``.
    """
    count = 0
    for b in range(tile_start.shape[0] - 1):
        items = tile_items[tile_start[b]:tile_start[b + 1]]
        m = items.shape[0]
        x_lo = np.empty(m)
        for r in range(m):
            t = items[r]
            x_lo[r] = min(xy[t, 0, 0], xy[t, 1, 0], xy[t, 2, 0])
        by_x = np.argsort(x_lo)
        for u in range(m):
            a = items[by_x[u]]
            ax_hi = max(xy[a, 0, 0], xy[a, 1, 0], xy[a, 2, 0])
            ay_lo, ay_hi = min(xy[a, 0, 1], xy[a, 1, 1], xy[a, 2, 1]), max(xy[a, 0, 1], xy[a, 1, 1], xy[a, 2, 1])
            az_lo, az_hi = min(z[a, 0], z[a, 1], z[a, 2]), max(z[a, 0], z[a, 1], z[a, 2])
            for v in range(u + 1, m):
                if x_lo[by_x[v]] > ax_hi:
                    break  # sorted by low x: no later box reaches back to a
                c = items[by_x[v]]
                cy_lo, cy_hi = min(xy[c, 0, 1], xy[c, 1, 1], xy[c, 2, 1]), max(xy[c, 0, 1], xy[c, 1, 1], xy[c, 2, 1])
                if cy_lo > ay_hi or ay_lo > cy_hi:
                    continue
                # the boxes' intersection, which must reach into the viewport
                ix_lo, ix_hi = max(x_lo[by_x[u]], x_lo[by_x[v]]), min(ax_hi, max(xy[c, 0, 0], xy[c, 1, 0], xy[c, 2, 0]))
                iy_lo, iy_hi = max(ay_lo, cy_lo), min(ay_hi, cy_hi)
                if ix_hi < 0.0 or iy_hi < 0.0 or ix_lo > width - 1.0 or iy_lo > height - 1.0:
                    continue
                if min(z[c, 0], z[c, 1], z[c, 2]) > az_hi or az_lo > max(z[c, 0], z[c, 1], z[c, 2]):
                    continue  # depth ranges apart: the sort orders them right
                # the tile of the intersection's low corner, clamped into the viewport
                px = min(max(ix_lo, 0.0), width - 1.0)
                py = min(max(iy_lo, 0.0), height - 1.0)
                if int(px) // tile + (int(py) // tile) * tiles_x != b:
                    continue
                if fill:
                    pairs[count, 0], pairs[count, 1] = min(a, c), max(a, c)
                count += 1
    return count


@inline_kernel
def _signed_area(px, py, n):
    area = 0.0
    for k in range(n):
        area += px[k] * py[(k + 1) % n] - px[(k + 1) % n] * py[k]
    return 0.5 * area


@kernel
def pair_relations(pairs, xy, z, relation, overlap, polygons, sizes):
    """Per candidate pair: the footprints' intersection (a convex polygon) and the pair's depth relation.

    ``overlap[q]`` is the intersection's area in pixels squared (0: the
    footprints only touch, or are apart); ``polygons[q, :sizes[q]]`` its
    corners; ``relation[q]`` A_FRONT, B_FRONT, CROSSING or TIED from the two
    depth planes compared at those corners (planes are affine: the sign of
    their difference over the polygon is decided at its corners).
    """
    px, py = np.empty(9), np.empty(9)
    qx, qy = np.empty(9), np.empty(9)
    for q in range(pairs.shape[0]):
        a, c = pairs[q, 0], pairs[q, 1]
        n = 3
        for k in range(3):
            px[k], py[k] = xy[a, k, 0], xy[a, k, 1]
        # clip a's footprint by c's three edges, oriented counter-clockwise (Sutherland-Hodgman)
        orient = 1.0 if ((xy[c, 1, 0] - xy[c, 0, 0]) * (xy[c, 2, 1] - xy[c, 0, 1])
                         - (xy[c, 1, 1] - xy[c, 0, 1]) * (xy[c, 2, 0] - xy[c, 0, 0])) >= 0.0 else -1.0
        for e in range(3):
            ex, ey = xy[c, e, 0], xy[c, e, 1]
            fx, fy = xy[c, (e + 1) % 3, 0], xy[c, (e + 1) % 3, 1]
            m = 0
            for k in range(n):
                k1 = (k + 1) % n
                da = orient * ((fx - ex) * (py[k] - ey) - (fy - ey) * (px[k] - ex))
                db = orient * ((fx - ex) * (py[k1] - ey) - (fy - ey) * (px[k1] - ex))
                if da >= 0.0:
                    qx[m], qy[m] = px[k], py[k]
                    m += 1
                if (da >= 0.0) != (db >= 0.0):
                    s = da / (da - db)
                    qx[m], qy[m] = px[k] + s * (px[k1] - px[k]), py[k] + s * (py[k1] - py[k])
                    m += 1
            n = m
            for k in range(n):
                px[k], py[k] = qx[k], qy[k]
            if n == 0:
                break
        area = abs(_signed_area(px, py, n)) if n >= 3 else 0.0
        overlap[q] = area if area > OVERLAP_AREA else 0.0
        sizes[q] = n
        for k in range(n):
            polygons[q, k, 0], polygons[q, k, 1] = px[k], py[k]
        relation[q] = _relation(xy, z, a, c, px, py, n)


@inline_kernel
def _plane_depth(xy, z, t, x, y):
    """Screen z of triangle t's plane at (x, y) (inf when the triangle has no area on screen)."""
    det, gx, gy, x0, y0 = depth_plane(xy, z, t)
    if not det != 0.0:
        return np.inf
    return z[t, 0] + gx * (x - x0) + gy * (y - y0)


@inline_kernel
def _relation(xy, z, a, c, px, py, n):
    """A_FRONT, B_FRONT, CROSSING or TIED over the polygon ``px, py[:n]``, ties within DEPTH_TIE of the depth range."""
    tie = DEPTH_TIE * (1.0 + max(abs(z[a, 0]), abs(z[a, 1]), abs(z[a, 2]), abs(z[c, 0]), abs(z[c, 1]), abs(z[c, 2])))
    nearer_a = nearer_c = False
    for k in range(n):
        d = _plane_depth(xy, z, a, px[k], py[k]) - _plane_depth(xy, z, c, px[k], py[k])
        if d < -tie:
            nearer_a = True
        elif d > tie:
            nearer_c = True
    if nearer_a and nearer_c:
        return CROSSING
    if not (nearer_a or nearer_c):
        return TIED
    return A_FRONT if nearer_a else B_FRONT

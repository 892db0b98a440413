"""Ray differentials (Igehy 1999): the ray caster's screen derivatives of the barycentrics.

A ray through screen (x, y) runs from O (its preimage on the near plane)
along D (towards its preimage at the aim depth), both rational in (x, y);
dO/dx, dD/dx come from the same inverted matrix.  The hit P = O + t D on the
triangle's plane (normal n) moves by dP = dO + t dD - ((dO + t dD).n / D.n) D,
and the barycentrics by db1 = (dP x e2).n / |n|^2, db2 = (e1 x dP).n / |n|^2
with e1, e2 the triangle's edges from corner 0.  Mathematically the same
numbers as the rasterizer's screen-space derivatives.
"""

from castline._numba import inline_kernel, kernel
from castline.sampling import sample_position


@inline_kernel
def _unproject(m, x, y, z):
    """The world point of screen (x, y, z) and its derivatives in x and in y: 9 floats."""
    w = m[3, 0] * x + m[3, 1] * y + m[3, 2] * z + m[3, 3]
    px = (m[0, 0] * x + m[0, 1] * y + m[0, 2] * z + m[0, 3]) / w
    py = (m[1, 0] * x + m[1, 1] * y + m[1, 2] * z + m[1, 3]) / w
    pz = (m[2, 0] * x + m[2, 1] * y + m[2, 2] * z + m[2, 3]) / w
    return (px, py, pz, (m[0, 0] - px * m[3, 0]) / w, (m[1, 0] - py * m[3, 0]) / w, (m[2, 0] - pz * m[3, 0]) / w,
            (m[0, 1] - px * m[3, 1]) / w, (m[1, 1] - py * m[3, 1]) / w, (m[2, 1] - pz * m[3, 1]) / w)


@kernel
def ray_bary_derivatives(lo, width, height, offsets, jitter_first, jitter_count, seed, world_from_screen, z_far,
                         object_id, prim_id, world_position, face_offset, faces, positions, out):
    """d(b1, b2)/dx, d(b1, b2)/dy of samples ``lo, lo + 1, ...`` (ordered (k, row, col)) into (n, 4) ``out``."""
    for r in range(object_id.shape[0]):
        obj = object_id[r]
        if obj < 0:
            out[r, 0] = out[r, 1] = out[r, 2] = out[r, 3] = 0.0
            continue
        x, y = sample_position(lo + r, width, height, offsets, jitter_first, jitter_count, seed)
        o = _unproject(world_from_screen, x, y, 0.0)
        a = _unproject(world_from_screen, x, y, z_far)
        dx, dy, dz = a[0] - o[0], a[1] - o[1], a[2] - o[2]
        f = face_offset[obj] + prim_id[r]
        p0, p1, p2 = positions[faces[f, 0]], positions[faces[f, 1]], positions[faces[f, 2]]
        e1x, e1y, e1z = p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]
        e2x, e2y, e2z = p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]
        nx, ny, nz = e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x
        nn = nx * nx + ny * ny + nz * nz
        dn = dx * nx + dy * ny + dz * nz
        if nn == 0.0 or dn == 0.0:
            out[r, 0] = out[r, 1] = out[r, 2] = out[r, 3] = 0.0
            continue
        p = world_position[r]
        t = ((p[0] - o[0]) * dx + (p[1] - o[1]) * dy + (p[2] - o[2]) * dz) / (dx * dx + dy * dy + dz * dz)
        for axis in range(2):
            k = 3 + 3 * axis
            # dO + t dD, then along D back onto the plane
            mx = o[k] + t * (a[k] - o[k])
            my = o[k + 1] + t * (a[k + 1] - o[k + 1])
            mz = o[k + 2] + t * (a[k + 2] - o[k + 2])
            back = (mx * nx + my * ny + mz * nz) / dn
            qx, qy, qz = mx - back * dx, my - back * dy, mz - back * dz
            # db1 = (dP x e2) . n / |n|^2, db2 = (e1 x dP) . n / |n|^2
            out[r, 2 * axis] = ((qy * e2z - qz * e2y) * nx + (qz * e2x - qx * e2z) * ny
                                + (qx * e2y - qy * e2x) * nz) / nn
            out[r, 2 * axis + 1] = ((e1y * qz - e1z * qy) * nx + (e1z * qx - e1x * qz) * ny
                                    + (e1x * qy - e1y * qx) * nz) / nn

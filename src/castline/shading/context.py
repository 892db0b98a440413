"""The shading context of a sample: its point, normal, eye vector and tangent in the lighting space.

Both pipelines fill it from the same :class:`SurfaceSamples` fields (world
point, interpolated or geometric normal, face tangent), so a difference in
shading between them is a difference in those fields.
"""

import numpy as np

from castline._numba import inline_kernel, kernel

# Columns of the per-object table: material index, eye point (3), constant eye vector (3),
# 1 when the lighting space is the world itself (no transform needed).
MATERIAL, EYE_POINT, EYE_DIRECTION, IN_WORLD = 0, 1, 4, 7


@inline_kernel
def surface_in_lighting_space(px, py, pz, nx, ny, nz, obj, constant_eye, objects, space_from_world, normal_matrix):
    """The shading context of a world point and normal in its object's lighting space.

    Returns the unit normal (zero for a degenerate face, which has none) and
    the unit eye vector (the constant one for ``eye = "constant"``).
    """
    if objects[obj, IN_WORLD] != 0.0:
        x, y, z = px, py, pz
        ax, ay, az = nx, ny, nz
    else:
        m = space_from_world[obj]
        q = normal_matrix[obj]
        x = m[0, 0] * px + m[0, 1] * py + m[0, 2] * pz + m[0, 3]
        y = m[1, 0] * px + m[1, 1] * py + m[1, 2] * pz + m[1, 3]
        z = m[2, 0] * px + m[2, 1] * py + m[2, 2] * pz + m[2, 3]
        ax = q[0, 0] * nx + q[0, 1] * ny + q[0, 2] * nz
        ay = q[1, 0] * nx + q[1, 1] * ny + q[1, 2] * nz
        az = q[2, 0] * nx + q[2, 1] * ny + q[2, 2] * nz
    length = np.sqrt(ax * ax + ay * ay + az * az)
    if length > 0.0:  # a degenerate face has no normal: it gets the ambient term only
        length = 1.0 / length
    nx, ny, nz = ax * length, ay * length, az * length
    if constant_eye[int(objects[obj, MATERIAL])] != 0.0:
        ex, ey, ez = objects[obj, EYE_DIRECTION], objects[obj, EYE_DIRECTION + 1], objects[obj, EYE_DIRECTION + 2]
    else:
        ex = objects[obj, EYE_POINT] - x
        ey = objects[obj, EYE_POINT + 1] - y
        ez = objects[obj, EYE_POINT + 2] - z
        length = np.sqrt(ex * ex + ey * ey + ez * ez)
        if length > 0.0:
            ex, ey, ez = ex / length, ey / length, ez / length
    return nx, ny, nz, ex, ey, ez


@inline_kernel
def tangent_in_lighting_space(tx, ty, tz, obj, objects, space_from_world):
    """A world tangent direction moved into the lighting space (a similarity: angles are kept)."""
    if objects[obj, IN_WORLD] != 0.0:
        return tx, ty, tz
    m = space_from_world[obj]
    return (m[0, 0] * tx + m[0, 1] * ty + m[0, 2] * tz, m[1, 0] * tx + m[1, 1] * ty + m[1, 2] * tz,
            m[2, 0] * tx + m[2, 1] * ty + m[2, 2] * tz)

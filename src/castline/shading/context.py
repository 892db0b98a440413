"""The shading context of a sample: its point, normal, eye vector and tangent in the lighting space.

Both pipelines fill it from the same :class:`SurfaceSamples` fields (world
point, interpolated or geometric normal, face tangent), so a difference in
shading between them is a difference in those fields.
"""

from castline._numba import inline_kernel
from castline.numerics import safe_normalize

# Columns of the per-object table: material index, eye point (3), constant eye vector (3),
# 1 when the lighting space is the world itself (no transform needed).
MATERIAL, EYE_POINT, EYE_DIRECTION, IN_WORLD = 0, 1, 4, 7


@inline_kernel
def affine(matrices, obj, x, y, z, w):
    """The first three rows of ``matrices[obj]`` (3 x 3 or 4 x 4) times (x, y, z, w): a point (w = 1) or a
    direction (w = 0; a 3 x 3 matrix has no translation column to weigh).

    Indexed element by element: a view ``matrices[obj]`` per sample would cost two atomic reference-count
    updates, and threads sharing the array would contend for its counter.
    """
    t0 = t1 = t2 = 0.0
    if w != 0.0 and matrices.shape[2] == 4:
        t0, t1, t2 = w * matrices[obj, 0, 3], w * matrices[obj, 1, 3], w * matrices[obj, 2, 3]
    return (matrices[obj, 0, 0] * x + matrices[obj, 0, 1] * y + matrices[obj, 0, 2] * z + t0,
            matrices[obj, 1, 0] * x + matrices[obj, 1, 1] * y + matrices[obj, 1, 2] * z + t1,
            matrices[obj, 2, 0] * x + matrices[obj, 2, 1] * y + matrices[obj, 2, 2] * z + t2)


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
        x, y, z = affine(space_from_world, obj, px, py, pz, 1.0)
        ax, ay, az = affine(normal_matrix, obj, nx, ny, nz, 0.0)
    nx, ny, nz, _ = safe_normalize(ax, ay, az, 0.0)  # a degenerate face has none: the ambient term only
    if constant_eye[int(objects[obj, MATERIAL])] != 0.0:
        ex, ey, ez = objects[obj, EYE_DIRECTION], objects[obj, EYE_DIRECTION + 1], objects[obj, EYE_DIRECTION + 2]
    else:
        ex = objects[obj, EYE_POINT] - x
        ey = objects[obj, EYE_POINT + 1] - y
        ez = objects[obj, EYE_POINT + 2] - z
        ex, ey, ez, _ = safe_normalize(ex, ey, ez, 0.0)  # the eye on the surface sees no direction
    return nx, ny, nz, ex, ey, ez


@inline_kernel
def tangent_in_lighting_space(tx, ty, tz, obj, objects, space_from_world):
    """A world tangent direction moved into the lighting space (a similarity: angles are kept)."""
    if objects[obj, IN_WORLD] != 0.0:
        return tx, ty, tz
    return affine(space_from_world, obj, tx, ty, tz, 0.0)

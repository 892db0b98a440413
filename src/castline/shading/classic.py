"""The classic model of the note (HW4): ``Color = Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``.

Not a BRDF: no 1/pi, no cosine on the specular term, colours clamped to
[0, 1].  Its material row is ``ka (3), kd (3), ks (3), spec``.
"""

import numpy as np

from castline._numba import inline_kernel
from castline.numerics import guarded_pow
from castline.shading.context import surface_in_lighting_space
from castline.shading.parameters import ROW_WIDTH

# Columns of the classic model's row of the material table.
KA, KD, KS, SPEC = 0, 3, 6, 9


def row(material):
    """The (ROW_WIDTH,) material-table row of a ClassicMaterial in the columns above."""
    out = np.zeros(ROW_WIDTH)
    out[KA:KA + 3], out[KD:KD + 3], out[KS:KS + 3], out[SPEC] = material.ka, material.kd, material.ks, material.spec
    return out


def lobes(material, has_ambient):
    """(lobe, None or the reason it does not run), for the plan."""
    return (("ambient", None if has_ambient and (material.ka > 0).any() else
             ("no ambient light" if not has_ambient else "ka = 0")),
            ("diffuse", None if (material.kd > 0).any() else "kd = 0"),
            ("specular", None if (material.ks > 0).any() else "ks = 0"))


@inline_kernel
def shade(px, py, pz, nx, ny, nz, obj, mat, constant_eye, objects, space_from_world, normal_matrix,
          light_dirs, light_colors, ambient):
    """The note's HW4 model at one world point with a world normal and material row ``mat``: (r, g, b).

    ``Color = Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``, ``R = 2(N.L)N - L``.
    Per light: N.L and N.E both > 0 shade; both < 0 flip N and shade; else skip.
    Point and normal are first moved into the object's lighting space, where
    ``light_dirs[obj]`` and the eye are given.  Result clamped to [0, 1].
    """
    nx, ny, nz, ex, ey, ez = surface_in_lighting_space(px, py, pz, nx, ny, nz, obj, constant_eye, objects,
                                                       space_from_world, normal_matrix)
    ne = nx * ex + ny * ey + nz * ez
    s_r = s_g = s_b = 0.0
    d_r = d_g = d_b = 0.0
    for k in range(light_dirs.shape[1]):
        lx, ly, lz = light_dirs[obj, k, 0], light_dirs[obj, k, 1], light_dirs[obj, k, 2]
        nl = nx * lx + ny * ly + nz * lz
        if nl > 0.0 and ne > 0.0:
            sign = 1.0
        elif nl < 0.0 and ne < 0.0:
            sign = -1.0  # both on the back: flip N
            nl = -nl
        else:
            continue
        # R = 2 (N.L) N - L with the (possibly flipped) N, so R.E = 2 (N.L)(N.E) - L.E
        re = min(2.0 * nl * (sign * ne) - (lx * ex + ly * ey + lz * ez), 1.0)
        p = guarded_pow(re, mat[SPEC]) if re > 0.0 else 0.0
        s_r += light_colors[k, 0] * p
        s_g += light_colors[k, 1] * p
        s_b += light_colors[k, 2] * p
        d_r += light_colors[k, 0] * nl
        d_g += light_colors[k, 1] * nl
        d_b += light_colors[k, 2] * nl
    r = mat[KS] * s_r + mat[KD] * d_r
    g = mat[KS + 1] * s_g + mat[KD + 1] * d_g
    b = mat[KS + 2] * s_b + mat[KD + 2] * d_b
    if ambient.shape[0] == 3:  # empty when the scene has no ambient light
        r += mat[KA] * ambient[0]
        g += mat[KA + 1] * ambient[1]
        b += mat[KA + 2] * ambient[2]
    return min(max(r, 0.0), 1.0), min(max(g, 0.0), 1.0), min(max(b, 0.0), 1.0)

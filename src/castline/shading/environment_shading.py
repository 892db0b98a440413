"""The environment's share of a sample's colour: the background along its ray, and reflection and refraction maps.

Per sample, in world space whatever the lighting space:

* a miss shows env(d) along the sample's ray d (the ray from the inverted
  camera matrices, :func:`castline.rays.screen_ray`, in both pipelines);
* a hit of a material with a response adds ``reflect F env(R) + refract (1 - F)
  env(T) + irradiance E(N) / pi`` to the model's colour, with E = -d (the
  per-sample eye vector), N the sample's normal (the face normal under flat
  shading, the interpolated one otherwise) turned to E's side, R = 2 (N.E) N - E,
  T = Snell's refraction into the object (eta = 1 / ior per channel: three
  lookups when the indices differ) and F Schlick's Fresnel term with
  ``fresnel = true``, else 1 for reflection and 0 inside (1 - F)
  (:func:`interface_weights`).  Under total internal reflection (possible
  for ior < 1) T falls back to R: without ``fresnel`` the refract weight goes
  along R; with it F = 1, so the reflect weight carries it all.

Single lookups ignore the surface position (the note's rule): a sphere's
refraction map sees one interface, not the exit through its back.  The ray
caster's ``environment = "trace"`` mode traces both (:mod:`castline.raycast.secondary`);
there this pass adds only the background and the irradiance term.
"""

import numpy as np

from castline._numba import inline_kernel, loop_kernel
from castline.rays import screen_ray
from castline.sampling import sample_position
from castline.shading._kernels import sample_normal
from castline.shading.context import MATERIAL
from castline.shading.environment import reflect, refract
from castline.shading.environment_table import irradiance, radiance

# Columns of a material's response row.
REFLECT, REFRACT, IOR, BLUR, FRESNEL, IRRADIANCE = 0, 3, 6, 9, 10, 11
RESPONSE_WIDTH = 14


def response_rows(scene, *, traced=False):
    """(M, RESPONSE_WIDTH) float64: each material's response in the columns above, in ``scene.materials`` order.

    ``traced``: reflection and refraction weights zeroed (the ray caster traces them).
    """
    rows = np.zeros((len(scene.materials), RESPONSE_WIDTH))
    for row, material in zip(rows, scene.materials.values()):
        r = material.environment
        row[REFLECT:REFLECT + 3], row[REFRACT:REFRACT + 3], row[IOR:IOR + 3] = r.reflect, r.refract, r.ior
        row[BLUR], row[FRESNEL], row[IRRADIANCE:IRRADIANCE + 3] = r.blur, float(r.fresnel), r.irradiance
    if traced:
        rows[:, REFLECT:REFRACT + 3] = 0.0
    return rows


@inline_kernel
def schlick(cos_incident, n_from, n_to):
    """Schlick's Fresnel reflectance of a ray going from index ``n_from`` into ``n_to``; 1 under total reflection.

    Leaving the denser medium, the cosine is the transmitted ray's (the angle on the rarer side).
    """
    r0 = (n_from - n_to) / (n_from + n_to)
    r0 *= r0
    c = cos_incident
    if n_from > n_to:
        sin2 = (n_from / n_to) ** 2 * (1.0 - c * c)
        if sin2 >= 1.0:
            return 1.0
        c = np.sqrt(1.0 - sin2)
    return r0 + (1.0 - r0) * (1.0 - c) ** 5


@inline_kernel
def interface_weights(row, k, c, entering):
    """(reflected, transmitted) weights of channel k at an interface: reflect F and refract (1 - F) with Schlick's F.

    ``c`` is the cosine on the incident side; ``entering`` the object (n 1 -> ior) or leaving it (ior -> 1).
    Without ``fresnel`` they are reflect and refract.  Under total internal reflection F = 1.
    """
    if row[FRESNEL] == 0.0:
        return row[REFLECT + k], row[REFRACT + k]
    f = schlick(c, 1.0, row[IOR + k]) if entering else schlick(c, row[IOR + k], 1.0)
    return row[REFLECT + k] * f, row[REFRACT + k] * (1.0 - f)


@inline_kernel
def _refracted(env, ex, ey, ez, nx, ny, nz, ior, blur):
    """env(T) for T refracted into index ``ior`` (T = R under total internal reflection): rgb."""
    tx, ty, tz, _ = refract(ex, ey, ez, nx, ny, nz, 1.0 / ior)
    return radiance(env, tx, ty, tz, blur)


@inline_kernel
def surface_response(env, row, ex, ey, ez, nx, ny, nz):
    """The map lookups of a response ``row`` (RESPONSE_WIDTH,) seen along unit eye vector E at unit normal N: rgb.

    N is turned to E's side first; refraction enters the object (n_outside = 1),
    one lookup per distinct index.
    """
    c = nx * ex + ny * ey + nz * ez
    if c < 0.0:
        nx, ny, nz, c = -nx, -ny, -nz, -c
    blur = row[BLUR]
    r = g = b = 0.0
    if row[REFLECT] > 0.0 or row[REFLECT + 1] > 0.0 or row[REFLECT + 2] > 0.0:
        rx, ry, rz = reflect(ex, ey, ez, nx, ny, nz)
        mr, mg, mb = radiance(env, rx, ry, rz, blur)
        r += interface_weights(row, 0, c, True)[0] * mr
        g += interface_weights(row, 1, c, True)[0] * mg
        b += interface_weights(row, 2, c, True)[0] * mb
    if row[REFRACT] > 0.0 or row[REFRACT + 1] > 0.0 or row[REFRACT + 2] > 0.0:
        ior0, ior1, ior2 = row[IOR], row[IOR + 1], row[IOR + 2]
        seen0 = _refracted(env, ex, ey, ez, nx, ny, nz, ior0, blur)
        seen1 = seen0 if ior1 == ior0 else _refracted(env, ex, ey, ez, nx, ny, nz, ior1, blur)
        seen2 = seen1 if ior2 == ior1 else (seen0 if ior2 == ior0 else
                                            _refracted(env, ex, ey, ez, nx, ny, nz, ior2, blur))
        r += interface_weights(row, 0, c, True)[1] * seen0[0]
        g += interface_weights(row, 1, c, True)[1] * seen1[1]
        b += interface_weights(row, 2, c, True)[1] * seen2[2]
    if row[IRRADIANCE] > 0.0 or row[IRRADIANCE + 1] > 0.0 or row[IRRADIANCE + 2] > 0.0:
        lr, lg, lb = irradiance(env, nx, ny, nz)
        r, g, b = r + row[IRRADIANCE] * lr, g + row[IRRADIANCE + 1] * lg, b + row[IRRADIANCE + 2] * lb
    return r, g, b


@loop_kernel
def add_environment(lo, object_id, prim_id, bary, directions, object_mode, face_offset, faces, normals, face_normals,
                    w_vertex, screen, objects, responses, width, height, offsets, jitter_first,
                    jitter_count, seed, world_from_screen, z_far, env, out):
    """Background and environment terms of samples ``lo ..`` (rows of ``out``), after the model's colour.

    ``directions`` (n, 3) gives each sample's ray; (0, 3): the camera ray of
    sample ``lo + s`` through its pattern position.  ``responses`` is
    :func:`response_rows` (traced or not).
    """
    for s in range(object_id.shape[0]):
        if directions.shape[0] > 0:
            dx, dy, dz = directions[s, 0], directions[s, 1], directions[s, 2]
        else:
            x, y = sample_position(lo + s, width, height, offsets, jitter_first, jitter_count, seed)
            dx, dy, dz = screen_ray(x, y, world_from_screen, z_far)[3:]
        obj = object_id[s]
        if obj < 0:
            out[s, 0], out[s, 1], out[s, 2] = radiance(env, dx, dy, dz, 0.0)
            continue
        row = responses[int(objects[obj, MATERIAL])]
        if not row[REFLECT:IRRADIANCE + 3].any():
            continue
        f = face_offset[obj] + prim_id[s]
        nx, ny, nz = sample_normal(f, object_mode[obj] == 0, bary[s, 0], bary[s, 1], bary[s, 2], faces, normals,
                                   face_normals, w_vertex, screen)
        if nx == 0.0 and ny == 0.0 and nz == 0.0:  # a degenerate face has no normal to mirror in
            continue
        r, g, b = surface_response(env, row, -dx, -dy, -dz, nx, ny, nz)
        out[s, 0] += r
        out[s, 1] += g
        out[s, 2] += b


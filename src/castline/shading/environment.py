"""Environment directions: lat-long and cube-map coordinates, reflection and refraction.

Directions are world-space and need not be unit length unless stated.

* **Lat-long** (Mitsuba's ``envmap`` layout, +Y up): u = atan2(d.x, -d.z) / 2 pi
  wrapped to [0, 1), v = acos(d.y) / pi; column s = u W - 1/2 (periodic),
  row t = v (H - 1), so row 0 is exactly the +Y pole.
* **Cube maps** (the OpenGL convention, faces px, nx, py, ny, pz, nz = 0..5):
  the face is the axis of the largest-magnitude component m (ties go to x,
  then y, so an edge or corner belongs to one face); the other two,
  divided by |m|, give (sc, tc) in [-1, 1] and s = (sc + 1) / 2, t = (tc + 1) / 2
  with t = 0 the face image's top row:

  ====  =====  =====
  face   sc     tc
  ====  =====  =====
  +x    -z     -y
  -x    +z     -y
  +y    +x     +z
  -y    +x     -z
  +z    +x     -y
  -z    -x     -y
  ====  =====  =====

* **Reflection** (the note): R = 2 (N.E) N - E for the unit eye vector E
  (towards the eye) and unit normal N.
* **Refraction** (Snell): the ray -E enters across N with eta = n_outside /
  n_inside; cos t = sqrt(1 - eta^2 (1 - (N.E)^2)); where the root is
  imaginary the light is totally reflected and R is returned instead.
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.numerics import safe_acos

FACES = ("px", "nx", "py", "ny", "pz", "nz")


@inline_kernel
def latlong_uv(dx, dy, dz):
    """(u, v) in [0, 1) x [0, 1] of direction d (need not be unit): u = atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi."""
    length = np.sqrt(dx * dx + dy * dy + dz * dz)
    u = np.arctan2(dx, -dz) / (2.0 * np.pi)
    if u < 0.0:
        u += 1.0
    if u >= 1.0:  # a tiny negative u + 1 rounds to 1
        u = 0.0
    v = safe_acos(dy / length) / np.pi if length > 0.0 else 0.0
    return u, v


@inline_kernel
def latlong_coordinates(dx, dy, dz, width, height):
    """(s, t) texel coordinates of direction d in a W x H lat-long map (d need not be unit)."""
    u, v = latlong_uv(dx, dy, dz)
    return u * width - 0.5, v * (height - 1)


@inline_kernel
def cube_face(dx, dy, dz):
    """(face, s, t) of direction d on the cube map, s and t in [0, 1] (the table of the module docstring)."""
    ax, ay, az = abs(dx), abs(dy), abs(dz)
    if ax >= ay and ax >= az:
        if dx >= 0.0:
            return 0, (-dz / ax + 1.0) * 0.5, (-dy / ax + 1.0) * 0.5
        return 1, (dz / ax + 1.0) * 0.5, (-dy / ax + 1.0) * 0.5
    if ay >= az:
        if dy >= 0.0:
            return 2, (dx / ay + 1.0) * 0.5, (dz / ay + 1.0) * 0.5
        return 3, (dx / ay + 1.0) * 0.5, (-dz / ay + 1.0) * 0.5
    if dz >= 0.0:
        return 4, (dx / az + 1.0) * 0.5, (-dy / az + 1.0) * 0.5
    return 5, (-dx / az + 1.0) * 0.5, (-dy / az + 1.0) * 0.5


@inline_kernel
def cube_direction(face, s, t):
    """The unit direction through (s, t) of a cube face: the inverse of :func:`cube_face`."""
    sc, tc = 2.0 * s - 1.0, 2.0 * t - 1.0
    if face == 0:
        x, y, z = 1.0, -tc, -sc
    elif face == 1:
        x, y, z = -1.0, -tc, sc
    elif face == 2:
        x, y, z = sc, 1.0, tc
    elif face == 3:
        x, y, z = sc, -1.0, -tc
    elif face == 4:
        x, y, z = sc, -tc, 1.0
    else:
        x, y, z = -sc, -tc, -1.0
    length = np.sqrt(x * x + y * y + z * z)
    return x / length, y / length, z / length


@inline_kernel
def reflect(ex, ey, ez, nx, ny, nz):
    """R = 2 (N.E) N - E."""
    d = 2.0 * (nx * ex + ny * ey + nz * ez)
    return d * nx - ex, d * ny - ey, d * nz - ez


@inline_kernel
def refract(ex, ey, ez, nx, ny, nz, eta):
    """The transmitted direction of the ray -E across unit N (eta = n_outside / n_inside), and whether it was.

    Returns (tx, ty, tz, True), or R and False under total internal reflection.
    N is turned to E's side first, so a ray leaving a medium passes eta = n_inside / n_outside.
    """
    c = nx * ex + ny * ey + nz * ez
    if c < 0.0:
        nx, ny, nz, c = -nx, -ny, -nz, -c
    k = 1.0 - eta * eta * (1.0 - c * c)
    if k < 0.0:
        rx, ry, rz = reflect(ex, ey, ez, nx, ny, nz)
        return rx, ry, rz, False
    m = eta * c - np.sqrt(k)
    return m * nx - eta * ex, m * ny - eta * ey, m * nz - eta * ez, True


@kernel
def _face_rows(directions, out):
    for q in range(directions.shape[0]):
        face, s, t = cube_face(directions[q, 0], directions[q, 1], directions[q, 2])
        out[q, 0], out[q, 1], out[q, 2] = face, s, t


@kernel
def _direction_rows(face, st, out):
    for q in range(face.shape[0]):
        out[q, 0], out[q, 1], out[q, 2] = cube_direction(face[q], st[q, 0], st[q, 1])


@kernel
def _latlong_rows(directions, width, height, out):
    for q in range(directions.shape[0]):
        out[q, 0], out[q, 1] = latlong_coordinates(directions[q, 0], directions[q, 1], directions[q, 2], width,
                                                   height)


@kernel
def _refract_rows(e, n, eta, out, transmitted):
    for q in range(e.shape[0]):
        out[q, 0], out[q, 1], out[q, 2], transmitted[q] = refract(e[q, 0], e[q, 1], e[q, 2], n[q, 0], n[q, 1],
                                                                  n[q, 2], eta)


def cube_faces(directions):
    """Cube-map lookups of (n, 3) directions: (n,) int64 faces and (n, 2) float64 (s, t)."""
    out = np.empty((len(directions), 3))
    _face_rows(np.ascontiguousarray(directions, np.float64).reshape(-1, 3), out)
    return out[:, 0].astype(np.int64), out[:, 1:]


def cube_directions(face, st):
    """(n, 3) unit directions of (n,) faces and (n, 2) face coordinates."""
    out = np.empty((len(face), 3))
    _direction_rows(np.ascontiguousarray(face, np.int64), np.ascontiguousarray(st, np.float64).reshape(-1, 2), out)
    return out


def latlong_texel_coordinates(directions, width, height):
    """(n, 2) texel coordinates (s, t) of (n, 3) directions in a ``width`` x ``height`` lat-long map."""
    out = np.empty((len(directions), 2))
    _latlong_rows(np.ascontiguousarray(directions, np.float64).reshape(-1, 3), width, height, out)
    return out


def refract_rows(eye, normal, eta):
    """:func:`refract` for (n, 3) unit eye vectors and normals: (n, 3) directions and (n,) bool transmitted."""
    out = np.empty((len(eye), 3))
    transmitted = np.empty(len(eye), np.bool_)
    _refract_rows(np.ascontiguousarray(eye, np.float64), np.ascontiguousarray(normal, np.float64), float(eta), out,
                  transmitted)
    return out, transmitted

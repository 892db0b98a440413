"""The scene's environment as flat arrays, and the one lookup both pipelines call: :func:`radiance`.

A lat-long map is one image, a cube map six (the faces of
:data:`castline.shading.environment.FACES`), each with its mip pyramid when
``filter = "mip"`` (2 x 2 means, as :func:`castline.shading.textures.mip_pyramid`).
Texel rules:

* lat-long (Mitsuba's ``envmap``): column s = u W - 1/2, periodic; row
  t = v (H - 1), clamped; level k reads the same (u, v) with its own W, H;
* cube face: s N - 1/2 and t N - 1/2 (OpenGL texel centres), clamped at the face's edges.

``mip`` blends levels floor(lod) and floor(lod) + 1 with lod = log2(blur x
texels per radian of level 0): W / 2 pi for a lat-long map, N / 2 at a cube
face's centre.  Scenes without ``[environment]`` get a table of kind
``CONSTANT`` whose radiance is the background colour.  Negative texels
(compression noise in some HDR files) read as 0; non-finite ones, or
radiance beyond 1e12, are an error naming the file.

The irradiance map (built only when some material has ``irradiance``) is a
64 x 33 lat-long map of E(n) = integral of L(w) max(n.w, 0) dw, summed over a
128 x 64 grid of cell-centred directions (midpoint rule in theta and phi, the
source looked up with its mip pyramid at the cell's width).
"""

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.errors import CastlineError
from castline.shading.environment import cube_face, latlong_coordinates, latlong_uv
from castline.shading.textures import HEIGHT, WIDTH, blend_texels, flat_layout, load_texture, mip_pyramid, texel

CONSTANT, LATLONG, CUBE = 0, 1, 2
NEAREST, BILINEAR, MIP = 0, 1, 2
FILTER_IDS = {"nearest": NEAREST, "bilinear": BILINEAR, "mip": MIP}
# Columns of the info row.
KIND, FILTER, COUNT, INTENSITY, TEXELS_PER_RADIAN = 0, 1, 2, 3, 4
IRRADIANCE_SIZE = (33, 64)  # rows (poles included), columns
IRRADIANCE_SOURCE = (64, 128)
MAX_RADIANCE = 1e12  # as scene colours: products of two stay finite


@inline_kernel
def _latlong_read(texels, level, s, t, nearest):
    """Bilinear (or nearest) read at lat-long texel coordinates: columns periodic, rows clamped."""
    width, height = level[WIDTH], level[HEIGHT]
    if nearest:
        i, j = np.int64(np.floor(s + 0.5)) % width, min(max(np.int64(np.floor(t + 0.5)), 0), height - 1)
        return texel(texels, level, i, j, 0), texel(texels, level, i, j, 1), texel(texels, level, i, j, 2)
    x, y = np.floor(s), np.floor(t)
    a, b = s - x, t - y
    x0, x1 = np.int64(x) % width, (np.int64(x) + 1) % width
    y0, y1 = min(max(np.int64(y), 0), height - 1), min(max(np.int64(y) + 1, 0), height - 1)
    return blend_texels(texels, level, x0, x1, y0, y1, a, b)


@inline_kernel
def _face_read(texels, level, s, t, nearest):
    """Bilinear (or nearest) read of a cube face at (s, t) in [0, 1]: OpenGL texel centres, clamped to the face."""
    n = level[WIDTH]
    x, y = s * n - 0.5, t * n - 0.5
    if nearest:
        i, j = min(max(np.int64(np.floor(x + 0.5)), 0), n - 1), min(max(np.int64(np.floor(y + 0.5)), 0), n - 1)
        return texel(texels, level, i, j, 0), texel(texels, level, i, j, 1), texel(texels, level, i, j, 2)
    x0, y0 = np.floor(x), np.floor(y)
    a, b = x - x0, y - y0
    i0, j0 = np.int64(x0), np.int64(y0)
    return blend_texels(texels, level, min(max(i0, 0), n - 1), min(max(i0 + 1, 0), n - 1), min(max(j0, 0), n - 1),
                  min(max(j0 + 1, 0), n - 1), a, b)


@inline_kernel
def _read_level(kind, texels, levels, first, k, face, s, t, nearest):
    """Level k of the lat-long map or of cube face ``face`` at coordinates (u, v) / (s, t) in [0, 1].

    A lat-long level k > 0 holds means of 2^k x 2^k blocks: its row j is centred on level 0's row
    (j + 1/2) H_0 / H_k - 1/2, so level 0's row t_0 = v (H_0 - 1) is read at (t_0 + 1/2) H_k / H_0 - 1/2.
    """
    level = levels[first[face] + k]
    if kind == LATLONG:
        rows = levels[first[face], HEIGHT]
        t0 = t * (rows - 1)
        tk = t0 if k == 0 else (t0 + 0.5) * level[HEIGHT] / rows - 0.5
        return _latlong_read(texels, level, s * level[WIDTH] - 0.5, tk, nearest)
    return _face_read(texels, level, s, t, nearest)


@inline_kernel
def radiance(env, dx, dy, dz, blur):
    """The environment's radiance along world direction d (need not be unit), pre-filtered to width ``blur``: rgb.

    ``env`` is :meth:`EnvironmentTable.args`.
    """
    info, env_from_world, texels, levels, first, background = env[0], env[1], env[2], env[3], env[4], env[5]
    kind = int(info[KIND])
    if kind == CONSTANT:
        return background[0], background[1], background[2]
    m = env_from_world
    x = m[0, 0] * dx + m[0, 1] * dy + m[0, 2] * dz
    y = m[1, 0] * dx + m[1, 1] * dy + m[1, 2] * dz
    z = m[2, 0] * dx + m[2, 1] * dy + m[2, 2] * dz
    face = 0
    if kind == LATLONG:
        s, t = latlong_uv(x, y, z)
    else:
        face, s, t = cube_face(x, y, z)
    filter_id = int(info[FILTER])
    lod = 0.0
    if filter_id == MIP and blur > 0.0:
        lod = min(max(np.log2(max(blur * info[TEXELS_PER_RADIAN], 1.0)), 0.0), info[COUNT] - 1.0)
    k = int(np.floor(lod))
    f = lod - k
    r, g, b = _read_level(kind, texels, levels, first, k, face, s, t, filter_id == NEAREST)
    if f > 0.0:
        r1, g1, b1 = _read_level(kind, texels, levels, first, k + 1, face, s, t, False)
        r, g, b = r + f * (r1 - r), g + f * (g1 - g), b + f * (b1 - b)
    scale = info[INTENSITY]
    return scale * r, scale * g, scale * b


@inline_kernel
def irradiance(env, nx, ny, nz):
    """E(n) / pi of world normal n from the irradiance map (the radiance of a white Lambert surface): rgb."""
    info, m, background, table, level = env[0], env[1], env[5], env[6], env[7]
    if int(info[KIND]) == CONSTANT:
        return background[0], background[1], background[2]  # E = pi L for a constant environment
    x = m[0, 0] * nx + m[0, 1] * ny + m[0, 2] * nz
    y = m[1, 0] * nx + m[1, 1] * ny + m[1, 2] * nz
    z = m[2, 0] * nx + m[2, 1] * ny + m[2, 2] * nz
    s, t = latlong_coordinates(x, y, z, level[WIDTH], level[HEIGHT])
    r, g, b = _latlong_read(table, level, s, t, False)
    scale = info[INTENSITY] / np.pi
    return scale * r, scale * g, scale * b


class EnvironmentTable:
    """The environment of a scene (or the constant background) as the arrays :func:`radiance` reads.

    Parameters
    ----------
    environment : Environment or None
    background : (3,) float64
        The radiance of a missing environment.
    irradiance : bool
        Also build the irradiance map.
    images : list of (h, w, 3) float64, optional
        The linear texels of ``environment.files`` (default: :func:`environment_texels`).
    """

    def __init__(self, environment, background, *, irradiance=False, images=None):
        self.environment = environment
        self.background = np.asarray(background, np.float64)
        self.info = np.zeros(5)
        self.env_from_world = np.eye(3)
        levels = [np.zeros((1, 1, 3))]
        self.images = None
        self.first = np.zeros(6, np.int64)
        if environment is not None:
            mip = environment.filter == "mip"
            faces = images if images is not None else environment_texels(environment)
            self.images = faces
            pyramids = [mip_pyramid(face) if mip else [face] for face in faces]
            levels = [level for pyramid in pyramids for level in pyramid]
            count = len(pyramids[0])
            self.first = (np.arange(6) * count if environment.kind == "cube" else np.zeros(6)).astype(np.int64)
            width = faces[0].shape[1]
            self.info[:] = (LATLONG if environment.kind == "latlong" else CUBE, FILTER_IDS[environment.filter],
                            count, environment.intensity,
                            width / (2.0 * np.pi) if environment.kind == "latlong" else width / 2.0)
            self.env_from_world = np.ascontiguousarray(environment.world_from_environment.inverse[:3, :3])
        self.texels, self.levels = flat_layout(levels)
        self.irradiance_texels, self.irradiance_level = np.zeros(3), np.array([0, 1, 1], np.int64)
        if irradiance and environment is not None:
            table = irradiance_map(self.mip_table())
            self.irradiance_texels, rows = flat_layout([table])
            self.irradiance_level = rows[0]

    def mip_table(self):
        """This environment with a mip pyramid and intensity 1 (the source of the irradiance map)."""
        if self.environment is None:
            return self
        from dataclasses import replace

        return EnvironmentTable(replace(self.environment, filter="mip", intensity=1.0), self.background,
                                images=self.images)

    def args(self):
        """The tuple :func:`radiance` and :func:`irradiance` take."""
        return (self.info, self.env_from_world, self.texels, self.levels, self.first, self.background,
                self.irradiance_texels, self.irradiance_level)

    def lookup(self, directions, blur=0.0):
        """(n, 3) radiance along (n, 3) world directions at width ``blur`` (a number or (n,)): the renderers' kernel."""
        directions = np.ascontiguousarray(directions, np.float64).reshape(-1, 3)
        blur = np.ascontiguousarray(np.broadcast_to(np.asarray(blur, np.float64), (len(directions),)))
        out = np.empty((len(directions), 3))
        _radiance_rows(self.args(), directions, blur, out)
        return out

    def irradiance(self, normals):
        """(n, 3) E(n) / pi for (n, 3) world normals."""
        normals = np.ascontiguousarray(normals, np.float64).reshape(-1, 3)
        out = np.empty((len(normals), 3))
        _irradiance_rows(self.args(), normals, out)
        return out


def environment_texels(environment):
    """The linear texels of an :class:`Environment`'s files: those the scene reader checked, else read and checked."""
    if environment.texels is not None:
        return list(environment.texels)
    return [checked_texels(load_texture(path), path, environment.intensity) for path in environment.files]


def checked_texels(texels, path, intensity):
    """Texels with negatives (compression noise of some HDR files) set to 0; non-finite or huge ones are an error."""
    if not np.isfinite(texels).all():
        raise CastlineError(f"{path}: environment map has non-finite texels (inf or NaN)")
    if texels.max() * intensity > MAX_RADIANCE:
        raise CastlineError(f"{path}: environment texels up to {texels.max():.3g} x intensity {intensity:g} exceed "
                            f"{MAX_RADIANCE:g}")
    return np.maximum(texels, 0.0)


@kernel
def _radiance_rows(env, directions, blur, out):
    for q in range(directions.shape[0]):
        out[q, 0], out[q, 1], out[q, 2] = radiance(env, directions[q, 0], directions[q, 1], directions[q, 2],
                                                   blur[q])


@kernel
def _irradiance_rows(env, normals, out):
    for q in range(normals.shape[0]):
        out[q, 0], out[q, 1], out[q, 2] = irradiance(env, normals[q, 0], normals[q, 1], normals[q, 2])


def latlong_directions(height, width, *, centred_rows=False):
    """(height, width, 3) unit directions of a lat-long grid, environment space.

    Column i sits at u = (i + 1/2) / W; row j at v = j / (H - 1) (Mitsuba's rows,
    poles included) or, ``centred_rows``, v = (j + 1/2) / H.
    """
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height if centred_rows else np.arange(height) / max(height - 1, 1)
    phi, theta = 2.0 * np.pi * u[None, :], np.pi * v[:, None]
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta) * np.ones_like(phi),
                     -np.sin(theta) * np.cos(phi)], axis=-1)


def irradiance_map(source):
    """(33, 64, 3) E(n) over lat-long normals (intensity 1) of an :class:`EnvironmentTable` with a mip pyramid."""
    rows, cols = IRRADIANCE_SOURCE
    w = latlong_directions(rows, cols, centred_rows=True).reshape(-1, 3)
    # the cell's solid angle: dphi dtheta sin(theta), midpoint rule
    theta = np.pi * (np.arange(rows) + 0.5) / rows
    solid = np.repeat(np.sin(theta) * (np.pi / rows) * (2.0 * np.pi / cols), cols)
    radiance_grid = source.lookup(_world(source, w), blur=2.0 * np.pi / cols) * solid[:, None]
    normals = latlong_directions(*IRRADIANCE_SIZE).reshape(-1, 3)
    table = np.empty((len(normals), 3))
    for lo in range(0, len(normals), 256):  # 256 x 8192 cosines at a time (16 MB)
        table[lo:lo + 256] = np.maximum(normals[lo:lo + 256] @ w.T, 0.0) @ radiance_grid
    return table.reshape(*IRRADIANCE_SIZE, 3)


def _world(table, directions):
    """Environment-space directions moved to world space (the lookup applies env_from_world again)."""
    return directions @ np.linalg.inv(table.env_from_world).T

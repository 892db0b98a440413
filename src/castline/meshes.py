"""Triangle meshes: files through trimesh, trimesh primitives, GzRender ``.asc``.

A :class:`Mesh` is in model space; the scene places it with its transform stack.
Every unreadable, empty, truncated or non-finite file ends in a one-line
:class:`SceneError` naming the file and the field.
"""

import functools
from dataclasses import replace
from pathlib import Path

import numpy as np

from castline.errors import SceneError
from castline.records import record

MAX_COORDINATE = 1e12
"""Largest coordinate magnitude castline accepts (model and world space, camera vectors, sizes, scales).

Products of two coordinates stay far inside float32, the precision of Embree's geometry.
"""
MIN_SIZE, MAX_SIZE = 1e-12, 1e10
"""Primitive sizes (radius, extents, ...): trimesh's normalisations divide by them, and it merges
primitive vertices on an int64 grid of 1e-8 units, which overflows beyond 9.2e10."""



@record
class Mesh:
    """An indexed triangle mesh in model space.

    Attributes
    ----------
    positions : (n, 3) float64
    faces : (m, 3) int32
        Vertex indices; the front side is where ``cross(p1 - p0, p2 - p0)`` points
        (trimesh's outward normals, Mitsuba's front face).
    normals : (n, 3) float64 or None
        Unit vertex normals; None means flat (geometric normals).
    uvs : (n, 2) float64 or None
    source : str
        Where the mesh came from, for error messages.
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None
    uvs: np.ndarray | None
    source: str


def checked_mesh(positions, faces, normals, uvs, *, source, field):
    """Validate arrays and build a :class:`Mesh`; errors name ``source`` and ``field``."""
    positions = np.ascontiguousarray(positions, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    if positions.ndim != 2 or positions.shape[1] != 3 or len(positions) == 0:
        raise SceneError(source, field, f"mesh has no vertices (shape {positions.shape})")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise SceneError(source, field, f"mesh has no triangles (faces shape {faces.shape})")
    bad = ~np.isfinite(positions).all(axis=1)
    if bad.any():
        index = int(np.flatnonzero(bad)[0])
        raise SceneError(source, field, f"vertex {index} is not finite: {positions[index].tolist()}")
    bad = (np.abs(positions) > MAX_COORDINATE).any(axis=1)
    if bad.any():
        index = int(np.flatnonzero(bad)[0])
        raise SceneError(source, field, f"vertex {index} is beyond +-{MAX_COORDINATE:g}: {positions[index].tolist()}")
    bad = (faces < 0) | (faces >= len(positions))
    if bad.any():
        index = int(faces[bad][0])
        raise SceneError(source, field, f"face index {index} out of range for {len(positions)} vertices")
    if normals is not None:
        normals = np.ascontiguousarray(normals, dtype=np.float64)
        if not np.isfinite(normals).all():
            raise SceneError(source, field, "vertex normals contain non-finite values")
        normals = unit_rows(normals)
    if uvs is not None:
        uvs = np.ascontiguousarray(uvs, dtype=np.float64)
        if not np.isfinite(uvs).all():
            raise SceneError(source, field, "texture coordinates contain non-finite values")
    return Mesh(positions, faces.astype(np.int32), normals, uvs, str(source))


def unit_rows(vectors):
    """Each row of (n, 3) finite ``vectors`` scaled to unit length; zero rows stay zero.

    Rows are divided by their largest component first, so the length neither
    overflows nor underflows.
    """
    largest = np.abs(vectors).max(axis=1, keepdims=True)
    scaled = np.divide(vectors, largest, out=np.zeros_like(vectors), where=largest > 0)
    length = np.linalg.norm(scaled, axis=1, keepdims=True)
    return np.divide(scaled, length, out=np.zeros_like(scaled), where=length > 0)


def read_asc(path, *, field="mesh"):
    """Read the GzRender ``.asc`` format as GzRender's reader does.

    Each triangle is a header line of one whitespace-free word (GzRender reads
    it with ``fscanf("%s", dummy)`` and ignores it: ``triangle``,
    ``triangle1``, ``triangle----real_tepot_starts_here----`` alike) followed
    by three vertex lines ``x y z nx ny nz u v``.  Tokens are separated by
    spaces or tabs; LF, CRLF and bare CR (classic Mac) line ends are accepted;
    blank lines are skipped.  A header that is a number, a vertex line that is
    not eight numbers or a file that ends inside a triangle is a
    :class:`SceneError` naming the file and the line.
    """
    path = Path(path)
    text = path.read_bytes().decode("utf-8", errors="replace")
    lines = [(number, line.split()) for number, line in enumerate(_asc_lines(text), start=1)]
    lines = [(number, tokens) for number, tokens in lines if tokens]
    rows = []
    for k in range(0, len(lines), 4):
        number, header = lines[k]
        if len(header) != 1 or _is_number(header[0]):
            raise SceneError(path, field, f"line {number}: expected a triangle header (one word such as "
                                          f"'triangle'), found {_quote(header)}")
        vertices = lines[k + 1:k + 4]
        for vertex_number, vertex in vertices:
            rows.append(_asc_vertex(vertex, vertex_number, path, field))
        if len(vertices) != 3:
            raise SceneError(path, field, f"line {number}: file ends inside a triangle")
    data = np.array(rows, dtype=np.float64).reshape(-1, 8)
    faces = np.arange(len(data)).reshape(-1, 3)
    return checked_mesh(data[:, :3], faces, data[:, 3:6], data[:, 6:8], source=path, field=field)


def _asc_lines(text):
    """``text`` cut at LF, CRLF or bare CR only (not at the other breaks ``str.splitlines`` knows)."""
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


def _is_number(token):
    """Whether ``token`` reads as a float (a header that does is a miscounted vertex line)."""
    try:
        float(token)
    except ValueError:
        return False
    return True


def _asc_vertex(tokens, number, path, field):
    """The 8 floats of one ``.asc`` vertex line (line ``number``), or a SceneError naming it."""
    if len(tokens) != 8:
        raise SceneError(path, field, f"line {number}: vertex line {_quote(tokens)} needs 8 numbers "
                                      f"(x y z nx ny nz u v)")
    try:
        return [float(value) for value in tokens]
    except ValueError:
        raise SceneError(path, field, f"line {number}: vertex line {_quote(tokens)} is not 8 numbers") from None


def _quote(tokens, limit=60):
    """``repr`` of a line's tokens, cut to ``limit`` characters (garbage lines can be long)."""
    text = repr(" ".join(tokens))
    return text if len(text) <= limit else text[:limit] + "..."


def read_mesh_file(path, *, field="mesh"):
    """Read OBJ, PLY, STL, glTF/GLB (trimesh; from the user cache after the first read) or ``.asc`` (GzRender)."""
    from castline.mesh_cache import cached_file

    path = Path(path)
    if not path.is_file():
        raise SceneError(path, field, "mesh file not found")
    if path.suffix.lower() == ".asc":
        return read_asc(path, field=field)
    positions, faces, normals, uvs = cached_file(path, lambda: _trimesh_file(path, field=field))
    return checked_mesh(positions, faces, normals, uvs, source=path, field=field)


@functools.cache
def _trimesh():
    """trimesh, imported on a cache miss only (it takes about 1.4 s), with its log kept off the terminal.

    trimesh logs recoverable problems (a missing optional module, a fallback)
    with tracebacks through logging, from its import on; without a handler
    Python prints them on stderr.  castline reports problems as SceneErrors, so
    they stay silent unless the application configures logging itself.
    """
    import logging

    logging.getLogger("trimesh").addHandler(logging.NullHandler())
    import trimesh

    return trimesh


def _trimesh_file(path, *, field):
    """The mesh in ``path`` read by trimesh, as a checked :class:`Mesh` (uvs with v down)."""
    trimesh = _trimesh()

    try:
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as error:  # trimesh raises many types for unreadable files
        detail = " ".join(str(error).split())[:200]
        raise SceneError(path, field, f"cannot read mesh ({type(error).__name__}: {detail})") from None
    mesh = from_trimesh(loaded, source=path, field=field)
    if mesh.uvs is not None and path.suffix.lower() in V_UP_FORMATS:
        # castline's texture space has v = 0 at the image's first (top) row; OBJ and PLY put v = 0 at the bottom
        mesh = replace(mesh, uvs=np.column_stack([mesh.uvs[:, 0], 1.0 - mesh.uvs[:, 1]]))
    return mesh


V_UP_FORMATS = (".obj", ".ply")  # files whose uvs have v pointing up, flipped on load (glTF's are not)


def from_trimesh(mesh, *, source, field, smooth=True):
    """Convert a ``trimesh.Trimesh``; vertex normals kept only if ``smooth``."""
    uvs = getattr(mesh.visual, "uv", None)
    if uvs is not None and len(uvs) != len(mesh.vertices):
        uvs = None
    flat = checked_mesh(mesh.vertices, mesh.faces, None, uvs, source=source, field=field)
    if not smooth:
        return flat
    # Normals only once positions and face indices are checked: trimesh warns on non-finite
    # positions and raises IndexError on indices beyond the vertices.
    return checked_mesh(flat.positions, flat.faces, mesh.vertex_normals, flat.uvs, source=source, field=field)


PRIMITIVE_PARAMETERS = {
    "sphere": {"radius": 1.0, "subdivisions": 4},
    "box": {"extents": [1.0, 1.0, 1.0]},
    "cylinder": {"radius": 1.0, "height": 2.0, "sections": 64},
    "cone": {"radius": 1.0, "height": 2.0, "sections": 64},
    "capsule": {"radius": 1.0, "height": 1.0},
    "torus": {"major_radius": 1.0, "minor_radius": 0.3},
    "plane": {"size": [2.0, 2.0], "segments": 1},
    "quad": {"size": [2.0, 2.0], "segments": 1},
}

PRIMITIVE_LIMITS = {"subdivisions": (0, 8), "sections": (3, 65536), "segments": (1, 1024)}
"""Integer resolution parameters and their ranges: at most about 2 M triangles per primitive."""


def _grid(size, segments, *, normal_axis):
    """A ``segments`` x ``segments`` grid of quads, two triangles each, centred at 0."""
    n = segments + 1
    a, b = np.meshgrid(np.linspace(-0.5, 0.5, n) * size[0], np.linspace(-0.5, 0.5, n) * size[1])
    if normal_axis == "+y":  # floor in the xz-plane; counter-clockwise seen from +y
        positions = np.stack([a.ravel(), np.zeros(a.size), b.ravel()], axis=1)
        normal = [0.0, 1.0, 0.0]
    else:  # wall in the xy-plane facing -z (towards the default camera)
        positions = np.stack([a.ravel(), b.ravel(), np.zeros(a.size)], axis=1)
        normal = [0.0, 0.0, -1.0]
    idx = np.arange(n * n).reshape(n, n)
    v00, v01, v10, v11 = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]
    faces = np.concatenate([np.stack([v00, v10, v11], -1).reshape(-1, 3),
                            np.stack([v00, v11, v01], -1).reshape(-1, 3)])
    uvs = np.stack([(a.ravel() / size[0]) + 0.5, 0.5 - b.ravel() / size[1]], axis=1)
    normals = np.tile(normal, (n * n, 1))
    return positions, faces, normals, uvs


def make_primitive(name, parameters, *, source, field):
    """Build a primitive mesh; ``parameters`` override :data:`PRIMITIVE_PARAMETERS`.

    trimesh's primitives come from the user cache after their first build (:mod:`castline.mesh_cache`).
    """
    from castline.mesh_cache import cached_primitive

    p = {**PRIMITIVE_PARAMETERS[name], **parameters}
    if name in ("plane", "quad"):
        positions, faces, normals, uvs = _grid(p["size"], p["segments"],
                                               normal_axis="+y" if name == "plane" else "-z")
    else:
        positions, faces, normals, uvs = cached_primitive(
            name, p, lambda: _trimesh_primitive(name, p, source=source, field=field))
    return checked_mesh(positions, faces, normals, uvs, source=source, field=field)


def _trimesh_primitive(name, p, *, source, field):
    """trimesh's primitive ``name`` with parameters ``p``, as a checked :class:`Mesh`."""
    trimesh = _trimesh()
    if name == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=p["subdivisions"], radius=p["radius"])
        # Exact sphere normals, not face averages.
        return checked_mesh(mesh.vertices, mesh.faces, mesh.vertices / p["radius"], None,
                            source=source, field=field)
    if name == "box":
        mesh = trimesh.creation.box(extents=p["extents"])
        mesh.unmerge_vertices()  # one vertex per face corner: flat faces, sharp edges
        return checked_mesh(mesh.vertices, mesh.faces, mesh.vertex_normals, None, source=source, field=field)
    if name == "cylinder":
        mesh = trimesh.creation.cylinder(radius=p["radius"], height=p["height"], sections=p["sections"])
    elif name == "cone":
        mesh = trimesh.creation.cone(radius=p["radius"], height=p["height"], sections=p["sections"])
    elif name == "capsule":
        mesh = trimesh.creation.capsule(radius=p["radius"], height=p["height"])
    else:
        mesh = trimesh.creation.torus(major_radius=p["major_radius"], minor_radius=p["minor_radius"])
    return from_trimesh(mesh, source=source, field=field)

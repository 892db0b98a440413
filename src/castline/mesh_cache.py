"""Meshes that trimesh builds or reads, kept on disk, so a warm render does not import trimesh.

Importing trimesh (and the scipy modules it loads) takes about 1.4 s, more than
a warm render of the default scene.  A mesh's arrays are stored once in the
user cache folder (``meshes/`` under :func:`castline.user_cache.cache_dir`) as
an ``.arrays`` entry (:func:`castline.cache_files.write_arrays_entry`): a
primitive keyed by its name, its parameters and trimesh's version; a mesh file
by the SHA-256 of its bytes, its suffix and trimesh's version (an edited file
is a new key).  Both keys also hold the SHA-256 of the code that builds the
meshes (``castline/meshes.py``), so a castline whose mesh loading changed never
reads what an older one stored.  Entries are written and checked by
:mod:`castline.cache_files`: a cache file that cannot be read or does not match
its checksum is built again (one warning line); a folder that cannot be written
is one warning line, and the mesh is then built every time.  Only meshes that
were built without error are stored.
"""

import hashlib
import sys
from pathlib import Path

from castline.cache_files import ARRAYS_SUFFIX, ENTRY_FORMAT, cached_arrays
from castline.user_cache import cache_dir

FORMAT = ENTRY_FORMAT  # bump (at least to it) when the stored arrays change meaning
FIELDS = ("positions", "faces", "normals", "uvs")
# the code every cached mesh went through (read as bytes: importing it here would make an import circle)
BUILDER = hashlib.sha256((Path(__file__).with_name("meshes.py")).read_bytes()).hexdigest()


def version(distribution):
    """The installed version of ``distribution`` (``"trimesh"``), read from the name of its ``.dist-info``
    folder on ``sys.path``, as importlib.metadata finds it, without importing importlib.metadata (its email
    parser took 35 ms of a warm render); importlib.metadata where no such folder is found."""
    for folder in sys.path:
        for info in Path(folder or ".").glob(f"{distribution}-*.dist-info"):
            return info.name[len(distribution) + 1:-len(".dist-info")]
    from importlib.metadata import version as installed_version

    return installed_version(distribution)


def cached_primitive(name, parameters, build):
    """The arrays of a primitive, from the cache or from ``build()``.

    Parameters
    ----------
    name : str
    parameters : dict
        Every parameter (defaults filled in); JSON values.
    build : callable
        Called with no arguments on a miss; returns a mesh with ``positions`` (n, 3), ``faces`` (m, 3), ``normals``
        (n, 3) or None and ``uvs`` (n, 2) or None.

    Returns
    -------
    tuple of (positions, faces, normals, uvs); normals and uvs may be None.
    """
    return _cached(primitive_path(name, parameters), build)


def cached_file(path, build):
    """The arrays of the mesh file ``path`` (a Path), from the cache or from ``build()``; see
    :func:`cached_primitive`."""
    try:
        contents = path.read_bytes()
    except OSError:  # unreadable: the reader reports it
        return _arrays(build())
    key = repr([FORMAT, BUILDER, path.suffix.lower(), hashlib.sha256(contents).hexdigest(), version("trimesh")])
    stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in path.stem)[:40]
    return _cached(cache_dir() / "meshes" / f"{stem}-{_digest(key)}{ARRAYS_SUFFIX}", build)


def primitive_path(name, parameters):
    """The cache file of a primitive."""
    key = repr([FORMAT, BUILDER, name, sorted(parameters.items()), version("trimesh")])  # another spelling: a miss
    return cache_dir() / "meshes" / f"{name}-{_digest(key)}{ARRAYS_SUFFIX}"


def _digest(key):
    return hashlib.sha256(key.encode()).hexdigest()[:24]


def _cached(path, build):
    """The four arrays stored at ``path``, or built by ``build()`` and stored there (None where a mesh has none)."""
    def built():
        return {key: value for key, value in zip(FIELDS, _arrays(build())) if value is not None}

    stored = cached_arrays(path, built)
    return tuple(stored.get(key) for key in FIELDS)


def _arrays(mesh):
    """A mesh's (positions, faces, normals, uvs)."""
    return tuple(getattr(mesh, key) for key in FIELDS)


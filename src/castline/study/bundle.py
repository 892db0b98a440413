"""A scene file and every file it names, as bytes: what travels with a task to a worker with another file system.

The files a scene names are found in its TOML: every string value that names an
existing file relative to the scene's folder (meshes, textures, environment
maps).  A worker unpacks a bundle once per process into a temporary folder,
keeping the files' places relative to each other, and loads the scene there.
"""

import atexit
import hashlib
import os
import tempfile
import tomllib
from pathlib import Path

from castline.records import record


@record
class SceneBundle:
    """A scene and its files.

    Attributes
    ----------
    scene : str
        The scene file's path inside the bundle (POSIX, relative).
    files : tuple of (str, bytes)
        Every file, the scene's included, by its relative path.
    digest : str
        SHA-256 of the paths and bytes: the bundle's content hash.
    """

    scene: str
    files: tuple
    digest: str


def bundle_scene(path):
    """The :class:`SceneBundle` of the scene file ``path`` (read as it is now)."""
    path = Path(path).resolve()
    folder = path.parent
    named = {path} | {(folder / value).resolve() for value in _strings(tomllib.loads(path.read_text()))
                      if _is_file(folder / value)}
    root = Path(os.path.commonpath([str(p.parent) for p in named]))
    files = tuple(sorted((p.relative_to(root).as_posix(), p.read_bytes()) for p in named))
    h = hashlib.sha256()
    for name, contents in files:
        h.update(name.encode() + b"\0" + hashlib.sha256(contents).digest())
    return SceneBundle(path.relative_to(root).as_posix(), files, h.hexdigest())


def _is_file(path):
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def _strings(value):
    """Every string in a parsed TOML value."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _strings(item)
    elif isinstance(value, list):
        for item in value:
            yield from _strings(item)


_unpacked = {}  # digest -> the scene file's Path, in this process


def unpacked(bundle):
    """The scene file of ``bundle`` written out with its files (once per process and bundle): a Path."""
    if bundle.digest in _unpacked:
        return _unpacked[bundle.digest]
    folder = Path(tempfile.mkdtemp(prefix="castline-task-"))
    atexit.register(_remove, folder)
    for name, contents in bundle.files:
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(contents)
    _unpacked[bundle.digest] = folder / bundle.scene
    return _unpacked[bundle.digest]


def _remove(folder):
    import shutil

    shutil.rmtree(folder, ignore_errors=True)

"""The scenes shipped with castline, named without a path (``castline render mirror-sphere``).

The repository's ``scenes/`` is the source; a wheel holds a copy as package data,
``castline/scenes/`` beside the modules, and an editable install's finder
(scikit-build-core's) maps that name to the repository's ``scenes/``, beside
``src/castline/``, where a source tree imported through ``PYTHONPATH=src``
(tests/mutations.py's copies) finds it too.  :func:`folder` looks in those two
places on disk (``importlib.resources`` would find the same folder, and its import
took 10 ms of every start), so the meshes, textures and environment maps a scene
names relative to its own file are found.
"""

import re
from pathlib import Path

from castline.errors import CastlineError

DEFAULT = "default"  # the scene `castline render` draws when no scene is given


def folder():
    """The folder holding the shipped scenes.

    Returns
    -------
    Path

    Raises
    ------
    CastlineError
        When the installation holds no scenes (a broken install).
    """
    package = Path(__file__).resolve().parent
    wheel, source_tree = package / "scenes", package.parents[1] / "scenes"  # src/castline/ beside scenes/
    for root in (wheel, source_tree):
        if root.is_dir():
            return root
    raise CastlineError(f"castline's shipped scenes are missing ({wheel}): reinstall castline")


def names():
    """The shipped scenes' names (their file names without ``.toml``), sorted."""
    return sorted(path.stem for path in folder().glob("*.toml"))


def description(path):
    """The first sentence of the comment that opens the scene file ``path`` (its lines joined, ``#`` removed)."""
    words = []
    with open(path, encoding="utf-8") as file:
        for line in file:
            text = line.strip()
            if not text.startswith("#"):
                break
            words += text.lstrip("#").split()
    header = " ".join(words)
    end = re.search(r"[^\s.]\.(\s|$)", header)  # a full stop after a word (not "0 .. 1")
    return header if end is None else header[:end.start() + 2]


def listing():
    """One line per shipped scene: ``NAME  description``, the names padded to one width."""
    scenes = names()
    width = max(map(len, scenes), default=0)
    return [f"{name:<{width}}  {description(folder() / f'{name}.toml')}".rstrip() for name in scenes]


def resolve(scene):
    """The scene file a command reads.

    Parameters
    ----------
    scene : str or None
        What the user gave: a path, the name of a shipped scene (with or without
        ``.toml``), or None for the shipped default scene.  A path that exists
        wins over a shipped scene of the same name.

    Returns
    -------
    Path
        ``scene`` itself when it exists or names a folder (:func:`castline.load_scene`
        reports what is wrong with it); else the shipped scene's file, relative
        to the working directory where it lies below it.

    Raises
    ------
    CastlineError
        When ``scene`` is a bare name that is neither a file here nor a shipped scene.
    """
    if scene is None:
        return _shown(folder() / f"{DEFAULT}.toml")
    given = Path(scene)
    if given.exists() or len(given.parts) != 1:
        return given
    name = given.name.removesuffix(".toml")
    if name in names():
        return _shown(folder() / f"{name}.toml")
    import difflib  # only for a name that is not shipped

    close = difflib.get_close_matches(name, names(), n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise CastlineError(f"{scene}: scene file not found, and castline ships no scene '{name}' "
                        f"({hint}`castline scenes` lists them)")


def _shown(path):
    """``path`` relative to the working directory where it lies below it (titles stay short), else as is."""
    try:
        return path.relative_to(Path.cwd())
    except ValueError:
        return path

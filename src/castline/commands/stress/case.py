"""One stress case: what it renders or calls, the bound it must meet, and what it measured."""

from dataclasses import field
from pathlib import Path

from castline import load_scene
from castline.commands.stress.measure import measure_scene, scene_verdict
from castline.records import record


@record
class Case:
    """A catalogue entry.

    Attributes
    ----------
    name : str
    group : str
        "geometry", "depth", "shading", "brdf", "texture" or "raycast".
    bound : str
        One line: the bound the verdict checks and why it holds.
    run : callable(Path) -> Outcome
        Works in the given (empty) folder.
    slow : bool
        Left out of the fast test subset.
    """

    name: str
    group: str
    bound: str
    run: object
    slow: bool = False


@record(frozen=False)
class Outcome:
    """What a case measured: numbers, the failed conditions (empty: passed), images worth a look.

    ``worst`` orders the report's thumbnails: for scene cases the RMS error against float64, relative
    above 1; a case with its own images gives its own measure.  ``seconds``: how long the case took
    (set by :func:`castline.commands.stress.study.run_case`).
    """

    metrics: dict
    failed: list
    images: dict = field(default_factory=dict)
    worst: float = 0.0
    seconds: float = 0.0

    @property
    def passed(self):
        return not self.failed


def scene_outcome(folder, text, files=None, *, extra=None):
    """Write a scene (and its mesh files), measure it, apply the scene bounds and ``extra``.

    Parameters
    ----------
    folder : Path
    text : str
        The scene file.
    files : dict of str -> str, optional
        Mesh files beside it.
    extra : callable(scene, metrics, results) -> list of str, optional
        A case's own conditions; it may add metrics.
    """
    folder = Path(folder)
    for name, content in (files or {}).items():
        (folder / name).write_text(content)
    path = folder / "scene.toml"
    path.write_text(text)
    scene = load_scene(path)
    metrics, images, results = measure_scene(scene)
    failed = scene_verdict(metrics)
    if extra is not None:
        failed += extra(scene, metrics, results)
    worst = max(metrics["raycast_relative_rms_error"], metrics["scanline_relative_rms_error"])
    return Outcome(metrics, failed, images, worst)

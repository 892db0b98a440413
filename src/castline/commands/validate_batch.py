"""Batch ``castline validate``: many images against castline's renders, ``validate.csv`` and ``validate.md``.

``castline validate SCENE IMAGE_OR_DIR ...`` validates every image named (a
folder: every image file in it) against one scene; ``castline validate --batch
manifest.toml`` pairs scenes with images (``[[pair]]`` tables with ``scene``,
``image`` and an optional ``pipeline``, paths relative to the manifest).  Each
image is a task (its hash: the image's path and bytes, the scene and its
files, the pipeline) through the single-image entry point,
:func:`castline.commands.validate.validate`; the images of one scene and
pipeline run one after another and share castline's renders (each made once
per process).  Rows are appended to ``validate.csv`` as each task finishes;
``--resume`` keeps those of the batch's tasks and validates only the others.
An image or scene that cannot be read is a row with status ``unreadable`` and
one error line; the others are still validated.
"""

import hashlib
import sys
import tomllib
import uuid
from pathlib import Path

import numpy as np

from castline.errors import CastlineError
from castline.records import record
from castline.study.bundle import bundle_scene, unpacked
from castline.study.executors import advance, open_executor, progress_bar
from castline.study.table import CsvTable
from castline.study.tasks import Task, task_key

COLUMNS = ("image", "scene", "psnr", "flip", "diagnoses", "status")
IMAGE_SUFFIXES = (".png", ".ppm", ".pgm", ".pnm", ".exr", ".hdr", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp", ".tga")
PIPELINES = ("scanline", "raycast")
PAIR_KEYS = ("scene", "image", "pipeline")


@record
class Pair:
    """An image to validate: its path, the scene's path (as named), the pipeline."""

    image: Path
    scene: Path
    pipeline: str


def pairs_of_arguments(scene, images, pipeline):
    """The pairs of ``castline validate SCENE IMAGE_OR_DIR ...``: files as given, folders as their image files."""
    pairs = []
    for name in images:
        path = Path(name)
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES)
            if not found:
                raise CastlineError(f"{path}: no image files in this folder (looked for {', '.join(IMAGE_SUFFIXES)})")
            pairs += [Pair(p, Path(scene), pipeline) for p in found]
        else:
            pairs.append(Pair(path, Path(scene), pipeline))
    return pairs


def read_manifest(path):
    """The pairs of a manifest's ``[[pair]]`` tables; a malformed manifest is a :class:`CastlineError`."""
    path = Path(path)
    try:
        table = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise CastlineError(f"--batch {path}: manifest file not found") from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise CastlineError(f"{path}: cannot read the manifest: {error}") from None
    unknown = sorted(set(table) - {"pair"})
    if unknown:
        raise CastlineError(f"{path}: unknown key {unknown[0]!r} (a manifest holds [[pair]] tables)")
    entries = table.get("pair")
    if not isinstance(entries, list) or not entries:
        raise CastlineError(f"{path}: no [[pair]] tables (each with scene = \"...\" and image = \"...\")")
    pairs = []
    for k, entry in enumerate(entries):
        where = f"{path}: pair[{k}]"
        extra = sorted(set(entry) - set(PAIR_KEYS))
        if extra:
            raise CastlineError(f"{where}.{extra[0]}: unknown key (use {', '.join(PAIR_KEYS)})")
        for key in ("scene", "image"):
            if not isinstance(entry.get(key), str):
                raise CastlineError(f"{where}.{key}: give a path (a string), got {entry.get(key)!r}")
        pipeline = entry.get("pipeline", "scanline")
        if pipeline not in PIPELINES:
            raise CastlineError(f"{where}.pipeline: {pipeline!r} is not one of {', '.join(PIPELINES)}")
        scene = path.parent / entry["scene"]
        pairs.append(Pair(path.parent / entry["image"], scene if scene.is_file() else Path(entry["scene"]), pipeline))
    return pairs


def read_pairs(pairs):
    """Load each pair's scene and image: for each pair, ``(scene, pixels)`` or the one-line error.

    Returns
    -------
    loaded : list of (Scene, (h, w, 3) float64 array) or str
        In the order of ``pairs``; a string is the error of a scene or image that cannot be read, naming the file.
    """
    from castline.commands.validate import read_theirs
    from castline.scene import load_scene
    from castline.shipped_scenes import resolve

    scenes, loaded = {}, []
    for pair in pairs:
        try:
            if pair.scene not in scenes:
                scenes[pair.scene] = load_scene(resolve(str(pair.scene)))
            scene = scenes[pair.scene]
            pixels, _ = read_theirs(pair.image, scene)
        except CastlineError as error:
            loaded.append(" ".join(str(error).splitlines()))
            continue
        loaded.append((scene, pixels))
    return loaded


@record
class ImageJob:
    """What an image task gets: the scene's bundle, the pipeline, the image's (h, w, 3) pixels, and its batch."""

    bundle: object
    pipeline: str
    pixels: np.ndarray
    batch: str


_shared = {}  # (batch, bundle digest, pipeline) -> (scene, renders): the last scene's, in this process


def validate_image(job):
    """An image task: ``{"result": Validation}``; the images of one scene in one batch share castline's renders.

    Each process keeps the renders of the scene it validated last, so a batch's images of one scene and
    pipeline (its tasks are in that order) make each render once per process.
    """
    from castline.commands.validate import validate
    from castline.scene import load_scene

    key = (job.batch, job.bundle.digest, job.pipeline)
    if key not in _shared:
        _shared.clear()
        _shared[key] = load_scene(unpacked(job.bundle)), {}
    scene, renders = _shared[key]
    return {"result": validate(scene, job.pixels, pipeline=job.pipeline, renders=renders)}


def image_key(pair, bundle, copy):
    """The task hash of validating ``pair``: its path and bytes, the scene's bundle, the pipeline.

    ``copy`` counts the same pair named earlier in the batch (each is a row of its own).
    """
    image = hashlib.sha256(pair.image.read_bytes()).hexdigest()
    return task_key({"image": str(pair.image), "bytes": image, "scene": bundle.digest, "pipeline": pair.pipeline,
                     "copy": copy})


def row(pair, result, error=None, task=""):
    """The table row of a validated pair (``result``: a Validation, ``task`` its hash) or of an unreadable one."""
    if result is None:
        return {"image": str(pair.image), "scene": str(pair.scene), "psnr": "", "flip": "",
                "diagnoses": error, "status": "unreadable", "task": ""}
    m = result.metrics
    return {"image": str(pair.image), "scene": str(pair.scene), "psnr": f"{m['psnr']:.2f}",
            "flip": "n/a" if m["flip"] is None else f"{m['flip']:.4f}",
            "diagnoses": "; ".join(d.name for d in result.diagnoses),
            "status": "differs" if result.differs else "match", "task": task}


def parse_row(line):
    """A ``validate.csv`` line as a row to keep on ``--resume``: a validated image's (None: an unreadable one)."""
    return line if line["status"] in ("match", "differs") and line["task"] else None


def run_batch(pairs, folder, spec, *, resume=False, progress=True):
    """Validate ``pairs``; write the per-image sheets, ``validate.csv`` and ``validate.md`` into ``folder``.

    Every image is a task (:func:`validate_image`); its row is appended to ``validate.csv`` as it finishes.
    ``resume`` keeps the rows there whose task hash is one of the batch's and validates only the others.

    Returns
    -------
    rows : list of dict
        In the order of ``pairs``, with :data:`COLUMNS` and ``task``.
    status : int
        0 when every image matches, 1 when some differ, 2 when some could not be read.
    resumed : int
        The rows kept from ``folder``.
    """
    from castline.report.sheets import validation_sheet

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    loaded, sheets = read_pairs(pairs), _sheet_names(pairs)
    rows = {k: row(pair, None, item) for k, (pair, item) in enumerate(zip(pairs, loaded)) if isinstance(item, str)}
    for k in rows:
        print(f"castline: error: {loaded[k]}", file=sys.stderr)
    keys, jobs = _image_jobs(pairs, loaded)
    table = CsvTable(folder / "validate.csv", (*COLUMNS, "task"), parse_row)
    done = table.open(set(keys.values()), resume)
    rows.update({k: done[key] for k, key in keys.items() if key in done})
    groups = {}  # the images of one scene and pipeline run one after another (they share castline's renders)
    order = sorted((k for k in keys if k not in rows),
                   key=lambda k: (groups.setdefault((pairs[k].scene, pairs[k].pipeline), len(groups)), k))
    tasks = [Task(keys[k], str(pairs[k].image), jobs[k]) for k in order]
    position = {keys[k]: k for k in order}
    try:
        with open_executor(spec) as executor, \
                progress_bar(len(keys), enabled=progress, description="validate") as bar:
            bar.update(len(keys) - len(tasks))
            for outcome in executor.run(validate_image, tasks):
                advance(bar, outcome)
                k = position[outcome.task.key]
                pair = pairs[k]
                if outcome.row is None:
                    print(f"castline: error: {pair.image}: {outcome.error}", file=sys.stderr)
                    rows[k] = row(pair, None, f"{pair.image}: {outcome.error}")
                    continue
                result = outcome.row["result"]
                title = f"{pair.image.name} against castline ({pair.pipeline}) of {loaded[k][0].source}"
                validation_sheet(folder / sheets[k], result, title=title)
                rows[k] = row(pair, result, task=outcome.task.key)
                table.add(rows[k])
    finally:  # interrupted too: the table holds every finished row, in the batch's order, for --resume
        ordered = [rows[k] for k in range(len(pairs)) if k in rows]
        table.close(ordered)
    _write_markdown(ordered, folder)
    statuses = {r["status"] for r in ordered}
    return ordered, 2 if "unreadable" in statuses else 1 if "differs" in statuses else 0, len(done)


def _image_jobs(pairs, loaded):
    """The task hash and :class:`ImageJob` of every readable pair, by its position: two dicts."""
    bundles, copies, keys, jobs = {}, {}, {}, {}
    batch = uuid.uuid4().hex
    for k, (pair, item) in enumerate(zip(pairs, loaded)):
        if isinstance(item, str):
            continue
        if pair.scene not in bundles:
            bundles[pair.scene] = bundle_scene(item[0].source)
        copies[pair] = copies.get(pair, -1) + 1
        keys[k] = image_key(pair, bundles[pair.scene], copies[pair])
        jobs[k] = ImageJob(bundles[pair.scene], pair.pipeline, item[1], batch)
    return keys, jobs


def _sheet_names(pairs):
    """Each pair's ``<image>-validate.png``, numbered where an earlier image of the batch has the same name."""
    names = set()
    return [_sheet_name(pair.image, names) for pair in pairs]


def _sheet_name(image, names):
    """``<image>-validate.png``, numbered where another image of the batch has the same name."""
    name, k = f"{image.stem}-validate.png", 1
    while name in names:
        k += 1
        name = f"{image.stem}-{k}-validate.png"
    names.add(name)
    return name


def summary(rows):
    """One line: how many images match, differ and could not be read."""
    count = {s: sum(r["status"] == s for r in rows) for s in ("match", "differs", "unreadable")}
    return (f"{count['match']} of {len(rows)} images match castline's render; {count['differs']} differ, "
            f"{count['unreadable']} could not be read")


def _write_markdown(rows, folder):
    lines = ["# castline validate", "", summary(rows) + ".", "", "| " + " | ".join(COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(str(r[c]).replace("|", "\\|") for c in COLUMNS) + " |" for r in rows]
    (folder / "validate.md").write_text("\n".join(lines) + "\n")

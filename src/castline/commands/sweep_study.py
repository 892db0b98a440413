"""``castline sweep`` as a study: one task per setting, run on any executor, rows in ``sweep.csv`` as each finishes.

The converged reference is one task, run first (from the cache where it is
there); every setting task gets its image and the Mitsuba variant that rendered
it, so every row is measured against the same reference wherever it runs.  A
setting task loads the scene from its :class:`~castline.study.bundle.SceneBundle`
(the scene travels with it), warms up, and times its own render in its own
process (:func:`castline.commands.sweep.measure_setting`).
"""

import numpy as np

from castline.commands import sweep
from castline.errors import CastlineError
from castline.records import record
from castline.study.bundle import bundle_scene, unpacked
from castline.study.executors import advance, open_executor, progress_bar
from castline.study.table import CsvTable
from castline.study.tasks import Task, task_key

COLUMNS = (*sweep.COLUMNS, "variant", "threads", "host", "cpu", "task")
NUMBERS = {"spp": int, "seconds": float, "rmse": float, "nonfinite": int, "threads": int}


@record
class Setting:
    """What a setting task gets: the scene bundle and size, the repeats, the setting and the reference."""

    bundle: object
    size: tuple
    repeats: int
    renderer: str
    pattern: str
    filter: str
    texture: str
    spp: int
    reference: np.ndarray
    variant: str


@record
class ReferenceJob:
    """What the reference task gets."""

    bundle: object
    size: tuple
    spp: int
    use_cache: bool


_scenes = {}  # (bundle digest, size) -> (scene, Prepared), per process: a worker loads a scene once


def prepared_scene(bundle, size):
    """The scene of ``bundle`` at ``size`` (None: its own) and its :class:`~castline.render.Prepared`."""
    from castline.render import Prepared
    from castline.scene import load_scene

    key = (bundle.digest, size)
    if key not in _scenes:
        scene = load_scene(unpacked(bundle))
        if size:
            scene = scene.with_overrides(width=size[0], height=size[1])
        _scenes[key] = scene, Prepared(scene)
    return _scenes[key]


def run_reference(job):
    """The reference task: the converged Mitsuba ``path`` image, its variant, time and whether it was cached."""
    from castline.reference.cache import mitsuba_reference

    scene, prepared = prepared_scene(job.bundle, job.size)
    reference = mitsuba_reference(scene, prepared.world, integrator="path", spp=job.spp, use_cache=job.use_cache)
    return {"image": reference.image, "variant": reference.variant, "seconds": reference.seconds,
            "cached": reference.cached}


def run_setting(setting):
    """A setting task: its row (:data:`sweep.COLUMNS` and ``variant``, the reference's)."""
    scene, prepared = prepared_scene(setting.bundle, setting.size)
    seconds, image = sweep.measure_setting(scene, prepared, setting)
    return {**sweep.row(setting, seconds, image, setting.reference), "variant": setting.variant}


def setting_descriptions(scene, plan):
    """(renderer, pattern, filter, texture, spp) of every setting, in the table's order."""
    settings = [(p, pattern, f, t, spp) for p in sweep.PIPELINES for pattern, f, t in sweep.castline_settings(scene)
                for spp in plan.castline_spp]
    return settings + [(f"mitsuba-{i}", "stratified", "box", "-", spp) for i in sweep.INTEGRATORS
                       for spp in plan.mitsuba_spp]


def setting_label(renderer, pattern, filter_name, texture, spp):
    """How a setting is named in progress and failures: ``scanline jitter tent, 4 spp``."""
    family = sweep.family({"renderer": renderer, "pattern": pattern, "filter": filter_name, "texture": texture})
    return f"{family}, {spp} spp"


def parse_row(line):
    """A ``sweep.csv`` line (strings) as a row, or None when a number does not parse."""
    try:
        row = {**line, **{k: kind(line[k]) for k, kind in NUMBERS.items()}}
        row["flip"] = None if line["flip"] in ("", "None") else float(line["flip"])
    except (KeyError, ValueError):
        return None
    return row


@record(frozen=False)
class StudyResult:
    """What a sweep study left: every row in task order, the reference task's result, the failures, the rows kept."""

    rows: list
    reference: dict
    failures: list
    resumed: int


def run_study(scene, plan, spec, folder, *, resume=False, use_cache=True, progress=True, activity=None):
    """Run the sweep of ``scene`` (loaded from ``scene.source``) on the executor ``spec``; ``sweep.csv`` in ``folder``.

    ``activity(text)`` is told the reference as it begins, then each setting as it finishes (its label).

    Returns
    -------
    StudyResult

    Raises
    ------
    CastlineError
        When the executor cannot be reached or the reference task fails (nothing is written then).
    """
    bundle = bundle_scene(scene.source)
    size = tuple(plan.size) if plan.size else None
    if size:
        scene = scene.with_overrides(width=size[0], height=size[1])
    base = {"scene": bundle.digest, "size": size, "repeats": plan.repeats, "reference_spp": plan.reference_spp}
    descriptions = setting_descriptions(scene, plan)
    keys = [task_key({**base, "setting": d}) for d in descriptions]
    table = CsvTable(folder / "sweep.csv", COLUMNS, parse_row)
    tell = activity or (lambda text: None)
    with open_executor(spec) as executor, progress_bar(len(keys), enabled=progress, description="sweep") as bar:
        tell(f"the converged reference (Mitsuba path, {plan.reference_spp} spp; from the cache or rendered)")
        bar.set_postfix_str(f"the converged reference ({plan.reference_spp} spp)")
        job = ReferenceJob(bundle, size, plan.reference_spp, use_cache)
        (outcome,) = executor.run(run_reference, [Task("reference", "the reference", job)])
        if outcome.row is None:
            raise CastlineError(f"the converged reference could not be rendered, so no setting can be measured: "
                                f"{outcome.error}")
        reference = outcome.row
        done = table.open(set(keys), resume)
        bar.update(len(done))
        rows, failures = dict(done), []
        tasks = [Task(key, setting_label(*d), Setting(bundle, size, plan.repeats, *d, reference["image"],
                                                       reference["variant"]))
                 for key, d in zip(keys, descriptions) if key not in done]
        try:
            for outcome in executor.run(run_setting, tasks):
                advance(bar, outcome)
                tell(outcome.task.label)
                if outcome.row is None:
                    failures.append((outcome.task, outcome.error))
                    continue
                rows[outcome.task.key] = {**outcome.row, "task": outcome.task.key}
                table.add(rows[outcome.task.key])
        finally:  # interrupted too: the table holds every finished row, in task order, for --resume
            ordered = [rows[k] for k in keys if k in rows]
            table.close(ordered)
    return StudyResult(ordered, reference, failures, len(done))


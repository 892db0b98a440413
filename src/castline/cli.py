"""castline's command line: render, plan, compare, sweep, validate, stress, export, report and scenes.

Errors are one line on stderr and exit status 2; no tracebacks.  A command's
SCENE is a scene file or the name of a shipped scene (``castline scenes`` lists
them; a file that exists wins); without one it reads the shipped default scene.
"""

import argparse
import contextlib
import os
import sys
import time
from pathlib import Path

from castline.allocator import keep_freed_memory
from castline.errors import CastlineError

SCENE_HELP = "scene TOML file, or the name of a shipped scene (default: the shipped default scene)"
VISIBILITY_CHOICES = ("zbuffer", "painter", "warnock", "bsp")  # scene.VISIBILITIES, spelled out for a quick --help
HTML_HELP = "also write the self-contained HTML report of this run to FILE (images embedded)"
VISIBILITY_HELP = "the object-order pipeline's hidden-surface algorithm (default: the scene's render.visibility)"


class _Version(argparse.Action):
    """``--version``: ``castline X.Y.Z``, looked up only when asked (importlib.metadata costs 30 ms)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from importlib.metadata import version

        print(f"castline {version('castline')}")
        parser.exit()


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, at the width it takes from ``shutil.get_terminal_size`` (:func:`_terminal_columns`
    less its margin of 2): argparse makes one for every argument it checks, and importing shutil (with its
    archive modules) for them took 3 ms of every start."""

    def __init__(self, prog):
        super().__init__(prog, width=_terminal_columns() - 2)


def _terminal_columns():
    """The terminal's columns as ``shutil.get_terminal_size`` finds them: ``COLUMNS``, else stdout's terminal,
    else 80."""
    try:
        columns = int(os.environ.get("COLUMNS", 0))
    except ValueError:
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


def _parser(command=None):
    """castline's argument parser; with ``command`` (one of :data:`COMMANDS`), only that subcommand's arguments.

    Every subcommand is named (usage lines and errors list them all), but
    building every one's arguments took 6 ms of each start: a command line
    whose first word names a command needs only that one's.
    """
    parser = argparse.ArgumentParser(prog="castline", description=__doc__.splitlines()[0],
                                     formatter_class=_HelpFormatter)
    parser.add_argument("--version", action=_Version, nargs=0, help="print castline's version and exit")
    sub = parser.add_subparsers(dest="command")
    for name, (help_text, add_arguments) in COMMANDS.items():
        built = command not in COMMANDS or name == command  # the others parse nothing: named, without -h
        subparser = sub.add_parser(name, help=help_text, add_help=built, formatter_class=_HelpFormatter)
        if add_arguments is not None and built:
            add_arguments(subparser)
    return parser


def _render_arguments(parser):
    """The arguments of ``castline render``."""
    parser.add_argument("scene", nargs="?", help=SCENE_HELP)
    parser.add_argument("--pipeline", choices=("raycast", "scanline", "both"))
    parser.add_argument("--raster", choices=("scanline", "lee"),
                        help="the object-order traversal: scan-line spans or LEE edge equations (default scanline)")
    parser.add_argument("--visibility", choices=VISIBILITY_CHOICES, help=VISIBILITY_HELP)
    parser.add_argument("-o", "--output", help="output image (.png, .ppm, .exr); default out/<scene>-<pipeline>.png")
    parser.add_argument("--width", type=int)
    parser.add_argument("--height", type=int)
    parser.add_argument("--spp", type=int, help="samples per pixel (1 or a square, regular grid)")
    parser.add_argument("--wireframe", choices=("off", "overlay", "only"),
                        help="draw triangle edges through the depth buffer (hidden lines removed)")
    parser.add_argument("--environment", choices=("lookup", "trace"),
                        help="reflection and refraction: single map lookups, or rays traced by the ray caster")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.add_argument("--orbit", type=int, metavar="N",
                        help="render N frames of a full turn about [orbit] (default: the camera about the origin, "
                             "axis +y) as <image stem>-orbit-000.png, ...")
    parser.add_argument("--gzpixel", action="store_true",
                        help="also write GzRender's whole frame buffer (r, g, b, alpha: 12-bit; z: int32) as "
                             "<image>.npz")


def _plan_arguments(parser):
    """The arguments of ``castline plan``."""
    parser.add_argument("scene", nargs="?", help=SCENE_HELP)
    parser.add_argument("--visibility", choices=VISIBILITY_CHOICES, help=VISIBILITY_HELP)
    parser.add_argument("--environment", choices=("lookup", "trace"),
                        help="reflection and refraction: single map lookups, or rays traced by the ray caster")


def _compare_arguments(parser):
    """The arguments of ``castline compare``."""
    parser.add_argument("scene", nargs="?", help=SCENE_HELP)
    parser.add_argument("-o", "--output", metavar="DIR", help="folder for the sheet, JSON and CSV (default out/)")
    parser.add_argument("--visibility", choices=VISIBILITY_CHOICES, help=VISIBILITY_HELP)
    parser.add_argument("--integrator", choices=("local", "direct", "path"), default="local",
                        help="Mitsuba reference: castline's exact local integrator (default) or Mitsuba's own")
    parser.add_argument("--no-cache", action="store_true", help="render the reference anew, ignoring the disk cache")
    parser.add_argument("--width", type=int)
    parser.add_argument("--height", type=int)
    parser.add_argument("--spp", type=int, help="samples per pixel (keeps the scene's pattern where it fits)")
    parser.add_argument("--environment", choices=("lookup", "trace"),
                        help="reflection and refraction: single map lookups, or rays traced by the ray caster")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.add_argument("--html", metavar="FILE", help=HTML_HELP)


def _sweep_arguments(parser):
    """The arguments of ``castline sweep``."""
    parser.add_argument("scene", nargs="?", help=SCENE_HELP)
    parser.add_argument("-o", "--output", metavar="DIR",
                        help="folder for sweep.csv, sweep.png, sweep.md (default out/)")
    parser.add_argument("--quick", action="store_true", help="a small run (64x48, fewer sample counts, one repeat)")
    parser.add_argument("--no-cache", action="store_true", help="render the converged reference anew")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    _study_arguments(parser)
    parser.add_argument("--html", metavar="FILE", help=HTML_HELP)


def _validate_arguments(parser):
    """The arguments of ``castline validate``."""
    parser.add_argument("scene", nargs="?", help="scene TOML file (or shipped scene name) the image was rendered from")
    parser.add_argument("image", nargs="*", metavar="IMAGE_OR_DIR",
                        help="the image to validate (PNG, PPM, EXR, ...); several, or folders of them: a batch")
    parser.add_argument("--batch", metavar="MANIFEST", help="validate the [[pair]]s (scene, image) of a TOML manifest")
    parser.add_argument("--jobs", type=int, default=1, metavar="N", help="a batch: validate N images at once")
    parser.add_argument("--scheduler", metavar="dask|tcp://HOST:PORT", help="a batch: on a Dask cluster (as for sweep)")
    parser.add_argument("--resume", action="store_true",
                        help="a batch: keep the rows of validate.csv in -o DIR and validate only the other images")
    parser.add_argument("-o", "--output", metavar="DIR", help="folder for the difference heatmap (default out/)")
    parser.add_argument("--pipeline", choices=("scanline", "raycast"), default="scanline",
                        help="castline's render to compare with (default: the rasterizer)")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress line (a batch: the bar)")
    parser.add_argument("--html", metavar="FILE", help=HTML_HELP)


def _stress_arguments(parser):
    """The arguments of ``castline stress``."""
    parser.add_argument("--case", action="append", metavar="NAME", help="run only this case (repeatable)")
    parser.add_argument("-o", "--output", metavar="DIR",
                        help="folder for stress.md and stress.json (default out/stress)")
    parser.add_argument("--list", action="store_true", help="list the cases and their bounds, run nothing")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    _study_arguments(parser)
    parser.add_argument("--html", metavar="FILE", help=HTML_HELP)


def _report_arguments(parser):
    """The arguments of ``castline report``."""
    parser.add_argument("scenes", nargs="*", metavar="SCENE", help=SCENE_HELP)
    parser.add_argument("-o", "--output", metavar="FILE", help="the HTML file (default out/report.html)")
    parser.add_argument("--sweep", action="store_true", help="run each scene's sweep too (error against time)")
    parser.add_argument("--quick", action="store_true", help="with --sweep: the sweep's small run")
    parser.add_argument("--no-cache", action="store_true", help="render the references anew, ignoring the disk cache")
    parser.add_argument("--width", type=int)
    parser.add_argument("--height", type=int)
    parser.add_argument("--spp", type=int, help="samples per pixel (keeps the scene's pattern where it fits)")


def _export_arguments(parser):
    """The arguments of ``castline export``."""
    parser.add_argument("scene", nargs="?", help=SCENE_HELP)
    parser.add_argument("--mitsuba", metavar="FILE",
                        help="Mitsuba 3 XML scene (.xml); PLY meshes, textures copied beside")
    parser.add_argument("--dict", metavar="FILE", help="Python file defining scene_dict(), for mi.load_dict (.py)")
    parser.add_argument("--integrator", choices=("local", "direct", "path"), default="local",
                        help="as compare's; castline's local integrator is written as Mitsuba's direct")
    parser.add_argument("--width", type=int)
    parser.add_argument("--height", type=int)
    parser.add_argument("--spp", type=int, help="samples per pixel (keeps the scene's pattern where it fits)")


COMMANDS = {
    "render": ("render a scene (default: the shipped default scene)", _render_arguments),
    "plan": ("print the stages a render of the scene runs and leaves out", _plan_arguments),
    "compare": ("ray caster, rasterizer and a Mitsuba reference, every pair measured", _compare_arguments),
    "sweep": ("error against run time for every renderer over its quality settings", _sweep_arguments),
    "validate": ("compare another renderer's image with castline's and name the mistakes", _validate_arguments),
    "stress": ("stiff and extreme cases, each against float64 and the other pipeline", _stress_arguments),
    "report": ("the self-contained HTML report of scenes: renders, differences, errors, plan", _report_arguments),
    "export": ("write the scene's Mitsuba translation as XML or a Python dict, files beside it", _export_arguments),
    "scenes": ("list the shipped scenes, one line each: NAME  description", None),
}
"""Each subcommand: its one-line help and the function that adds its arguments."""


def _study_arguments(parser):
    """``--jobs``, ``--scheduler`` and ``--resume`` of the commands that run a study (docs/studies.md)."""
    parser.add_argument("--jobs", type=int, default=1, metavar="N",
                        help="run N tasks at once, each with cores/N threads (default 1)")
    parser.add_argument("--scheduler", metavar="dask|tcp://HOST:PORT",
                        help="run the tasks on a Dask LocalCluster of --jobs workers, or on the cluster at HOST:PORT")
    parser.add_argument("--resume", action="store_true",
                        help="keep the finished tasks' rows in the output folder and run only the others")


def _report(args):
    """``castline report``: both pipelines and Mitsuba (and the sweep) of each scene, as one HTML file."""
    from castline.commands.report import report_sections

    output = Path(args.output or "out/report.html")
    if output.is_dir():
        raise CastlineError(f"-o {output}: it is a directory: name the HTML file (e.g. {output / 'report.html'})")
    scenes = [_load(argparse.Namespace(**{**vars(args), "scene": name})) for name in (args.scenes or [None])]
    sections, variants = report_sections(scenes, sweep=args.sweep, quick=args.quick, use_cache=not args.no_cache,
                                         progress=lambda line: print(line, file=sys.stderr, flush=True))
    from castline.report.html import write_html

    title = "castline report: " + ", ".join(str(scene.source) for scene in scenes)
    print(write_html(output, title, sections, machine_extra=variants))


def _export(args):
    """``castline export``: the Mitsuba XML and/or Python dict of the scene, meshes and textures beside each."""
    from castline.commands.export import export_scene

    if not (args.mitsuba or args.dict):
        raise CastlineError("export: name an output: --mitsuba FILE.xml and/or --dict FILE.py")
    for flag, path, suffix in (("--mitsuba", args.mitsuba, ".xml"), ("--dict", args.dict, ".py")):
        if path and Path(path).suffix.lower() != suffix:
            raise CastlineError(f"{flag} {path}: the file must end in {suffix}")
        if path and Path(path).is_dir():
            raise CastlineError(f"{flag} {path}: it is a directory, not a file")
    scene = _load(args)
    written = export_scene(scene, xml=args.mitsuba, python=args.dict, integrator=args.integrator)
    print(", ".join(str(p) for p in written))


def _scenes(args):
    """``castline scenes``: one line per shipped scene, its name and its file's first comment line."""
    from castline.shipped_scenes import listing

    for line in listing():
        print(line)


def _stress(args):
    from castline.commands.stress import select

    cases = select(args.case)
    if args.list:
        for case in cases:
            print(f"{case.name:24s} {case.group:9s} {case.bound}")
        return 0
    from castline.commands.stress.report import write_report
    from castline.commands.stress.study import run_study
    from castline.study.executors import executor_spec

    spec = executor_spec(args.jobs, args.scheduler)
    folder = Path(args.output or "out/stress")
    plural = "s" if len(cases) != 1 else ""
    print(f"running {len(cases)} stress case{plural}", flush=True)
    results, machines, failures, resumed = run_study(cases, spec, folder, resume=args.resume,
                                                     progress=not args.no_progress)
    md_path, json_path = write_report(results, folder, machines)
    _study_lines(resumed, [], failures)
    failed = [(c, o) for c, o in results if not o.passed]
    for case, outcome in failed:
        print(f"FAIL {case.name}: {'; '.join(outcome.failed)}")
    print(f"{len(results) - len(failed)} of {len(results)} cases within their bounds; report: {md_path}, {json_path}")
    if args.html:
        from castline.commands.report import write_stress_html

        print(f"HTML report: {write_stress_html(args.html, results)}")
    return 1 if failed or failures else 0


def _load(args):
    from castline.scene import load_scene
    from castline.shipped_scenes import resolve

    scene = load_scene(resolve(args.scene))
    for warning in scene.warnings:
        print(f"castline: warning: {warning}", file=sys.stderr)
    return scene.with_overrides(width=getattr(args, "width", None), height=getattr(args, "height", None),
                                spp=getattr(args, "spp", None), pipeline=getattr(args, "pipeline", None),
                                raster=getattr(args, "raster", None),
                                wireframe=getattr(args, "wireframe", None),
                                environment=getattr(args, "environment", None),
                                visibility=getattr(args, "visibility", None))


def _progress_bar(total, enabled):
    """The samples a render has done, as a bar on a terminal once it has lasted (:mod:`castline.progress`)."""
    from castline.progress import Progress

    return Progress(total, unit="sample", unit_scale=True, enabled=enabled)


def _output_paths(scene, output):
    """Every file a render writes, by role: ``image`` (one pipeline) or the images and sheet of ``both``."""
    stem = Path(scene.source).stem
    pipeline = scene.render.pipeline
    if pipeline != "both":
        return {"image": Path(output) if output else Path("out") / f"{stem}-{pipeline}.png"}
    base = Path(output) if output else Path("out") / f"{stem}.png"
    paths = {name: base.with_name(f"{base.stem}-{name}{base.suffix}")
             for name in ("raycast", scene.render.raster, "diff")}
    paths["sheet"] = base.with_name(f"{base.stem}-sheet.png")
    return paths


def _check_image_option(output):
    """Fail unless ``render -o`` (an image file) names something other than an existing folder."""
    if output and Path(output).is_dir():
        raise CastlineError(f"-o {output}: {output} is a directory, not an image file: name a file in it "
                            f"(e.g. {Path(output) / 'image.png'})")


def _check_output(path, output):
    """Fail before rendering unless ``path`` can be written: a known suffix, in a creatable directory."""
    from castline.film import WRITERS

    label = f"-o {output}" if output else "output"
    if path.is_dir():
        raise CastlineError(f"{label}: cannot write {path}: it is a directory")
    if path.suffix.lower() not in WRITERS:
        raise CastlineError(f"{label}: unsupported image format {path.suffix.lower()!r} (use {', '.join(WRITERS)})")
    if path.exists() and not os.access(path, os.W_OK):
        raise CastlineError(f"{label}: cannot overwrite {path}: permission denied")
    folder = path.absolute().parent
    while not folder.exists():  # the nearest existing folder; write_image creates the rest
        folder = folder.parent
    if not folder.is_dir():
        raise CastlineError(f"{label}: cannot write {path}: {folder} is not a directory")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise CastlineError(f"{label}: cannot write {path}: no permission to create files in {folder}")


@contextlib.contextmanager
def _claimed(paths, output):
    """Check every output path and create it (with the folders it needs) before the work in the block.

    The work then overwrites the files.  When it fails or is interrupted, what was
    created here is removed again, so a failed run leaves no empty files behind.
    """
    created = []
    try:
        for path in paths:
            _check_output(path, output)
            _create(path, output, created)
        yield
    except BaseException:
        _remove(created)
        raise


def _create(path, output, created):
    """Create ``path`` and its missing folders, appending each to ``created``; an existing file is kept as it is.

    Raises
    ------
    CastlineError
        When the file system refuses (``-o /proc/x.png``), naming the path and the reason.
    """
    try:
        for folder in reversed(path.absolute().parents):
            if not folder.exists():
                folder.mkdir()
                created.append(folder)
        existed = path.exists()
        with open(path, "ab"):  # appends nothing: an existing file's bytes stay as they are
            pass
        if not existed:
            created.append(path)
    except OSError as error:
        label = f"-o {output}" if output else "output"
        raise CastlineError(f"{label}: cannot write {path}: {error.strerror or error}") from None


def _remove(created):
    """Remove the files and folders :func:`_create` made, the newest first (a folder only while it is empty)."""
    for path in reversed(created):
        with contextlib.suppress(OSError):
            if path.is_dir():
                path.rmdir()
            else:
                path.unlink()


def _render(args):
    from castline.film import write_image
    from castline.gzpixel import write_gzpixel
    from castline.render import render, set_up

    scene = _load(args)
    _check_image_option(args.output)
    paths = _output_paths(scene, args.output)
    pipeline = scene.render.pipeline
    if args.orbit is not None or scene.orbit is not None:
        return _render_orbit(scene, paths, args)
    if pipeline == "both":
        return _render_both(scene, paths, args)
    output = paths["image"]
    total = scene.render.pattern.count * scene.camera.width * scene.camera.height
    with _claimed(paths.values(), args.output):
        prepared, warm = set_up(scene, (pipeline,))
        with _progress_bar(total, not args.no_progress) as bar:
            result = render(scene, pipeline=pipeline, progress=bar.update, prepared=prepared,
                            needs_samples="--gzpixel" if args.gzpixel else None)
        write_image(output, result.image, quantization=scene.render.quantization)
        if args.gzpixel:
            write_gzpixel(output.with_suffix(".npz"), result.image, result.samples, scene.render.pattern.count)
    hits = result.hit_count
    t = result.timings
    print(f"{output}: {scene.camera.width}x{scene.camera.height}, {pipeline}, "
          f"{scene.render.pattern.count} spp, {hits} of {total} samples hit; "
          + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in t.items()))
    print(one_time_line(warm, prepared))
    for line in statistics_lines(result.statistics, scene.render.visibility):
        print(line)


def _render_orbit(scene, paths, args):
    """The frames of ``[orbit]`` (or ``--orbit N``'s defaults), one image each, with the scene's one pipeline."""
    from dataclasses import replace

    import numpy as np

    from castline.film import write_image
    from castline.orbit import MAX_FRAMES, Orbit, frame, frame_paths
    from castline.render import render, warm_up

    if scene.render.pipeline == "both":
        raise CastlineError("--orbit renders one pipeline: add --pipeline raycast or --pipeline scanline")
    orbit = scene.orbit or Orbit(np.zeros(3), np.array([0.0, 1.0, 0.0]))
    if args.orbit is not None:
        if not 1 <= args.orbit <= MAX_FRAMES:
            raise CastlineError(f"--orbit {args.orbit}: the number of frames must be in 1..{MAX_FRAMES}")
        orbit = replace(orbit, frames=args.orbit)
    frames = frame_paths(paths["image"], orbit.frames)
    with _claimed(frames, args.output):
        warm_up(scene, (scene.render.pipeline,))
        with _progress_bar(orbit.frames, not args.no_progress) as bar:
            for k, path in enumerate(frames):
                image = render(frame(scene, orbit, k)).image
                write_image(path, image, quantization=scene.render.quantization)
                bar.update(1)
    print(f"{frames[0]} ... {frames[-1]}: {orbit.frames} frames of a turn of the {orbit.target} about "
          f"{orbit.center.tolist()}, axis {orbit.axis.tolist()}, {scene.render.pipeline}")


def _render_both(scene, paths, args):
    """Both pipelines: three images (ray cast, rasterized, difference), the sheet and the statistics."""
    with _claimed(paths.values(), args.output):
        comparison, written = _write_both(scene, paths, args)
    print(", ".join(str(p) for p in paths.values()))
    print(comparison.summary())
    for line in statistics_lines(comparison.raster.statistics, scene.render.visibility):
        print(line)
    for name, result in (("raycast", comparison.raycast), ("scanline", comparison.raster)):
        print(f"{name}: " + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in result.timings.items()))
    print(f"files written: 4 files in {written['4 files'] * 1e3:.1f} ms, in parallel: sheet {written['sheet'] * 1e3:.1f} ms, "
          f"3 images {written['3 images'] * 1e3:.1f} ms")
    print(one_time_line(comparison.warm_up_seconds, comparison.prepared))


def _write_both(scene, paths, args):
    """Render both pipelines and write their images, the difference and the sheet; returns the comparison
    and the seconds the writing took: ``{"4 files": wall, "sheet": ..., "3 images": ...}`` (the last two
    overlap in time)."""
    from castline.commands.compare import compare_pipelines
    from castline.film import write_image
    from castline.gzpixel import write_gzpixel
    from castline.report.sheets import comparison_sheet
    from castline.threads import run_tasks

    # OpenImageIO imported here, on one thread before the files' writers start: imported by the first writer, its
    # import also stalled the sheet's thread (9 ms of a warm render)
    import OpenImageIO  # noqa: F401

    total = scene.render.pattern.count * scene.camera.width * scene.camera.height
    with _progress_bar(total, not args.no_progress) as bar:
        comparison = compare_pipelines(scene, progress=bar.update, needs_samples="--gzpixel" if args.gzpixel else None)
    raster = scene.render.raster
    seconds = {}

    def timed(name, write):
        def task():
            start = time.perf_counter()
            write()
            seconds[name] = time.perf_counter() - start
        return task

    def write_renders():
        for name, result in (("raycast", comparison.raycast), (raster, comparison.raster)):
            write_image(paths[name], result.image, quantization=scene.render.quantization)
            if args.gzpixel:
                write_gzpixel(paths[name].with_suffix(".npz"), result.image, result.samples,
                              scene.render.pattern.count)

    # The difference image is scaled so its largest difference is white.
    scale = 1.0 / comparison.max_difference if comparison.max_difference > 0 else 1.0
    title = (f"{scene.source}: {scene.camera.width}x{scene.camera.height}, {scene.render.pattern.count} spp, "
             f"raster traversal {raster}")
    start = time.perf_counter()
    # the sheet (composed, then encoded) beside the images' encoding, which releases the GIL
    run_tasks([timed("sheet", lambda: comparison_sheet(paths["sheet"], comparison, title=title, scene=scene)),
               timed("renders", write_renders),
               timed("difference", lambda: write_image(paths["diff"], comparison.difference, scale=scale))])
    written = {"4 files": time.perf_counter() - start, "sheet": seconds["sheet"],
               "3 images": seconds["renders"] + seconds["difference"]}
    return comparison, written


def _plan(args):
    from castline.plan import build_plan

    scene = _load(args)
    print(f"scene: {scene.source}  pipeline: {scene.render.pipeline}  visibility: {scene.render.visibility}  "
          f"camera: {scene.camera.projection}, pixel centre {scene.camera.pixel_center}, depth {scene.camera.depth}, "
          f"{scene.camera.handedness}-handed")
    from castline.scene.profiles import preset_lines

    for line in preset_lines(scene.profile, scene.preset):
        print(line)
    plan = build_plan(scene)
    print(plan.format())
    if plan.runs("rasterize"):
        from castline.render import Prepared

        prepared = Prepared(scene)
        print(culling_line(prepared.drawn.culled, len(prepared.world.faces)))
        if scene.cells:
            print(f"  portal culling: {prepared.portal_view}")


def one_time_line(seconds, prepared):
    """The line that says what the printed timings leave out: the scene's setup and the libraries' loading."""
    from castline.render import built_text

    return (f"timings exclude the first render's one-time costs ({seconds:.2f} s: {built_text(prepared)} built "
            "once, and the libraries loaded by a render of a tiny frame)")


def culling_line(culled, faces):
    """One line: how many of the scene's ``faces`` triangles each culling test of the object-order pipeline removed."""
    removed = ", ".join(f"{name} {count:,}" for name, count in culled.items())
    return f"culling (object-order pipeline, of {faces:,} triangles): {removed or 'none'}"


def statistics_lines(statistics, method):
    """The render's culling, hidden-surface and transparency counts, one line each."""
    lines = []
    if "culling" in statistics:
        lines.append(culling_line(statistics["culling"], statistics["faces"]))
    if "painter" in statistics:
        wrong = statistics["visibility"]["samples unlike the z-buffer"]
        lines.append(f"{statistics['painter'].summary()}; {wrong:,} samples unlike the z-buffer")
    elif statistics.get("visibility"):
        lines.append(f"{method}: " + ", ".join(f"{k} {v:,}" for k, v in statistics["visibility"].items()))
    if "layers" in statistics:
        layers = statistics["layers"]
        lines.append(f"transparency: {layers['layers']} layer(s) blended"
                     + ("" if layers["complete"] else " (rays with more surfaces were cut off)"))
    return lines


def _one_line(error):
    """The error's text on one line (library messages may hold line breaks)."""
    return " ".join(str(error).splitlines())


def _compare(args):
    """``castline compare``: the sheet, JSON and CSV into the output folder; the Markdown table on stdout."""
    from castline.commands.compare_reference import compare_with_reference, markdown_table, write_tables
    from castline.report.sheets import reference_sheet

    from castline.commands.compare_reference import STEPS
    from castline.film import write_image

    scene = _load(args)
    folder = Path(args.output or "out")
    stem = Path(scene.source).stem
    sheet = folder / f"{stem}-compare.png"
    images = {(name, suffix): folder / f"{stem}-{name}{suffix}"
              for name in ("raycast", "scanline", "mitsuba") for suffix in (".exr", ".png")}
    camera = scene.camera
    title = f"{scene.source}: {camera.width}x{camera.height}, {scene.render.pattern.count} spp"
    with _claimed([sheet, *images.values()], args.output):
        with _activity(not args.no_progress, total=STEPS + 1, unit="step") as step:
            comparison = compare_with_reference(scene, integrator=args.integrator, use_cache=not args.no_cache,
                                                progress=step)
            step("writing the images, the sheet and the tables")
            for (name, _), path in images.items():
                write_image(path, comparison.images[name])
            reference_sheet(sheet, comparison, title=title, scene=scene)
            write_tables(comparison, folder / f"{stem}-compare.json", folder / f"{stem}-compare.csv",
                         scene_name=str(scene.source))
    source = "from the cache" if comparison.reference_cached else f"rendered in {comparison.seconds['mitsuba']:.2f} s"
    print(f"{title}; Mitsuba {comparison.variant}, integrator {comparison.integrator}, reference {source}")
    print(f"castline: ray caster {comparison.seconds['raycast'] * 1e3:.1f} ms, rasterizer "
          f"{comparison.seconds['scanline'] * 1e3:.1f} ms (" + ", ".join(
              f"{k} {v:.2f} s" for k, v in comparison.setup.items()) + " before, not included)")
    print()
    print(markdown_table(comparison))
    print()
    for note in comparison.notes:
        print(f"not in the reference: {note}")
    print(", ".join(str(path) for path in images.values()))
    print(", ".join(str(folder / f"{stem}-compare.{suffix}") for suffix in ("png", "json", "csv")))
    if args.html:
        from castline.commands.report import write_compare_html

        print(f"HTML report: {write_compare_html(args.html, scene, comparison)}")


def _sweep(args):
    """``castline sweep``: sweep.csv (a row as each task finishes), sweep.png and sweep.md in the output folder."""
    from castline.commands import sweep
    from castline.commands.sweep_study import run_study
    from castline.study.executors import executor_spec

    scene = _load(args)
    spec = executor_spec(args.jobs, args.scheduler)
    folder = Path(args.output or "out")
    plan = sweep.QUICK if args.quick else sweep.FULL
    with _claimed([folder / "sweep.png"], args.output):
        study = run_study(scene, plan, spec, folder, resume=args.resume, use_cache=not args.no_cache,
                          progress=not args.no_progress)
        rows, reference = study.rows, study.reference
        width, height = plan.size or (scene.camera.width, scene.camera.height)
        title = (f"{scene.source}: {width}x{height}; reference Mitsuba path {plan.reference_spp} spp "
                 f"({reference['variant']})")
        sweep.plot(rows, folder / "sweep.png", title=title)
        sweep.write_markdown(rows, folder / "sweep.md", title=title)
    _study_lines(study.resumed, rows, study.failures)
    print(title + ("; reference from the cache" if reference["cached"]
                   else f"; reference rendered in {reference['seconds']:.1f} s"))
    for line in sweep.crossing_lines(rows):
        print(line)
    print(", ".join(str(folder / name) for name in ("sweep.csv", "sweep.png", "sweep.md")))
    if args.html:
        from castline.commands.report import write_sweep_html

        print(f"HTML report: {write_sweep_html(args.html, scene, plan, rows, reference, folder / 'sweep.png')}")
    return 1 if study.failures else 0


def _study_lines(resumed, rows, failures):
    """A study's resumed and failed tasks; a warning where rows had references of different Mitsuba variants, or
    timings of different machines."""
    from castline.study.table import mixed_machines, mixed_variants

    if resumed:
        print(f"resumed: {resumed} task(s) were on disk")
    for task, error in failures:
        print(f"FAIL {task.label}: {error}", file=sys.stderr)
    for mixed, what, advice in ((mixed_variants(rows), "measured against references of different Mitsuba variants",
                                 "compare only rows of one"),
                                (mixed_machines(rows), "timed on different machines",
                                 "compare the seconds of one machine only")):
        if mixed:
            print(f"castline: warning: the rows were {what} (" + ", ".join(f"{v}: {n} rows" for v, n in mixed.items())
                  + f"): {advice}", file=sys.stderr)


def _validate(args):
    """``castline validate SCENE IMAGE``: metrics, findings, diagnoses and the heat maps; exit 0 match, 1 differs."""
    from castline.commands.validate import read_theirs, report_lines, validate
    from castline.report.sheets import validation_sheet

    scene = _load(args)
    image_path = Path(args.image)
    theirs, conversions = read_theirs(image_path, scene)
    folder = Path(args.output or "out")
    heatmap = folder / f"{image_path.stem}-validate.png"
    with _claimed([heatmap], args.output):
        with _activity(not args.no_progress) as bar:
            result = validate(scene, theirs, pipeline=args.pipeline, progress=bar)
        validation_sheet(heatmap, result,
                         title=f"{image_path.name} against castline ({args.pipeline}) of {scene.source}")
    for line in report_lines(result, image_path, scene, args.pipeline, conversions):
        print(line)
    print(heatmap)
    if args.html:
        from castline.commands.report import write_validate_html

        title = f"{image_path.name} against castline ({args.pipeline}) of {scene.source}"
        print(f"HTML report: {write_validate_html(args.html, scene, result, title=title, pipeline=args.pipeline)}")
    return result.status


@contextlib.contextmanager
def _activity(enabled, *, total=None, unit="render"):
    """A progress bar for work told as steps: yields ``step(text)``, which counts the step and shows ``text``.

    ``text`` says what is happening now; the bar counts the steps begun (of ``total`` where known).
    Disabled, ``step`` does nothing.
    """
    from castline.progress import Progress

    with Progress(total, unit=unit, enabled=enabled) as bar:
        def step(text):
            bar.set_postfix_str(text)
            bar.update(1)
        yield step


def _validate_command(args):
    """``castline validate``: one image (:func:`_validate`), or a batch (:mod:`castline.commands.validate_batch`)."""
    if args.batch is None and not args.resume and args.scene is not None and len(args.image) == 1 \
            and not Path(args.image[0]).is_dir():  # --resume: a batch (of one), validate.csv on disk
        args.image = args.image[0]
        return _validate(args)
    from castline.commands import validate_batch
    from castline.study.executors import executor_spec

    if args.html:
        raise CastlineError(f"--html {args.html}: the HTML report of validate is of one image; a batch writes "
                            "validate.md and a sheet per image")
    spec = executor_spec(args.jobs, args.scheduler)
    if args.batch is not None:
        if args.scene is not None:
            raise CastlineError("--batch: give the manifest alone (its [[pair]]s name the scenes and images)")
        pairs = validate_batch.read_manifest(args.batch)
    elif args.scene is None or not args.image:
        raise CastlineError("validate: give SCENE and one or more images or folders, or --batch MANIFEST")
    else:
        pairs = validate_batch.pairs_of_arguments(_load(args).source, args.image, args.pipeline)
    folder = Path(args.output or "out")
    rows, status, resumed = validate_batch.run_batch(pairs, folder, spec, resume=args.resume,
                                                     progress=not args.no_progress)
    _study_lines(resumed, [], [])
    print(validate_batch.summary(rows))
    print(f"{folder / 'validate.csv'}, {folder / 'validate.md'}")
    return status


def main(argv=None):
    """Entry point of the ``castline`` console script; returns the exit status."""
    argv = _command_line(sys.argv[1:] if argv is None else argv)
    args = _parser(argv[0]).parse_args(argv)
    keep_freed_memory()
    try:
        status = {"render": _render, "plan": _plan, "compare": _compare, "sweep": _sweep,
                  "validate": _validate_command, "stress": _stress, "scenes": _scenes, "export": _export,
                  "report": _report}[args.command](args)
    except CastlineError as error:
        print(f"castline: error: {_one_line(error)}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (castline ... | head): stop quietly, as shell tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as error:  # the file system refused (a race with the checks above, a full disk, ...)
        print(f"castline: error: {_one_line(error)}", file=sys.stderr)
        return 2
    except MemoryError:
        print("castline: error: not enough memory for this render (lower --width/--height or --spp)",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("castline: interrupted", file=sys.stderr)
        return 130
    return status or 0


QUICK_EXIT = ("render", "plan", "scenes")
"""Commands after which :func:`console` ends the process without the interpreter's teardown."""


def console():
    """The ``castline`` command: :func:`main`, its status the exit status.

    Its output is flushed first (:func:`_flushed`).  After a command of
    :data:`QUICK_EXIT`, whose every file castline itself has written and
    closed, the process then ends without the interpreter's teardown
    (``os._exit``): freeing every module and array, which the system frees
    anyway, took 19 ms of a warm ``castline render``.  Other commands end
    normally, so the exit handlers of Dask, Chromium's driver and Mitsuba run.
    """
    argv = _command_line(sys.argv[1:])
    status = _flushed(main(argv))
    if argv[0] not in QUICK_EXIT:
        return status
    os._exit(status)


def _flushed(status):
    """``status`` once stdout and stderr are flushed: 141 where the reader went away (``castline plan | head``,
    as :func:`main` answers it), 2 with one line where the output could not be written (a full disk).  What
    could not be written is dropped (stdout then goes to the null device), so the interpreter's exit does not
    try again."""
    try:
        sys.stdout.flush()
    except OSError as error:
        if not isinstance(error, BrokenPipeError):
            print(f"castline: error: cannot write the standard output: {_one_line(error)}", file=sys.stderr)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = 141 if isinstance(error, BrokenPipeError) else 2
    with contextlib.suppress(OSError):
        sys.stderr.flush()
    return status


def _command_line(argv):
    """``argv`` as a list, ``render`` where it is empty: bare ``castline`` renders the default comparison."""
    return list(argv) or ["render"]


if __name__ == "__main__":
    sys.exit(console())

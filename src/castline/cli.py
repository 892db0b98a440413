"""castline's command line: ``castline render`` and ``castline plan``.

Errors are one line on stderr and exit status 2; no tracebacks.
"""

import argparse
import sys
from pathlib import Path

from castline.errors import CastlineError

DEFAULT_SCENE = Path("scenes") / "default.toml"  # relative to the working directory (the repository root)


def _parser():
    parser = argparse.ArgumentParser(prog="castline", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command")
    r = sub.add_parser("render", help="render a scene (default: the bundled default scene)")
    r.add_argument("scene", nargs="?", help="scene TOML file (default: the bundled default scene)")
    r.add_argument("--pipeline", choices=("raycast", "scanline", "both"))
    r.add_argument("--raster", choices=("scanline", "lee"),
                   help="the object-order traversal: scan-line spans or LEE edge equations (default scanline)")
    r.add_argument("-o", "--output", help="output image (.png, .ppm, .exr); default out/<scene>-<pipeline>.png")
    r.add_argument("--width", type=int)
    r.add_argument("--height", type=int)
    r.add_argument("--spp", type=int, help="samples per pixel (1 or a square, regular grid)")
    r.add_argument("--wireframe", choices=("off", "overlay", "only"),
                   help="draw triangle edges through the depth buffer (hidden lines removed)")
    r.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    p = sub.add_parser("plan", help="print the stages a render of the scene runs and leaves out")
    p.add_argument("scene", nargs="?")
    return parser


def _load(args):
    from castline.scene import load_scene

    if args.scene is None and not DEFAULT_SCENE.is_file():
        raise CastlineError(f"no scene given and {DEFAULT_SCENE} not found here: run from the castline "
                            "repository root or name a scene file")
    scene = load_scene(args.scene or DEFAULT_SCENE)
    for flag in ("width", "height", "spp"):
        value = getattr(args, flag, None)
        if value is not None and value < 1:
            raise CastlineError(f"--{flag}: must be a positive integer, got {value}")
    return scene.with_overrides(width=getattr(args, "width", None), height=getattr(args, "height", None),
                                spp=getattr(args, "spp", None), pipeline=getattr(args, "pipeline", None),
                                raster=getattr(args, "raster", None),
                                wireframe=getattr(args, "wireframe", None))


def _progress_bar(total, enabled):
    from tqdm import tqdm

    return tqdm(total=total, unit="sample", unit_scale=True, leave=False, disable=not enabled or None,
                mininterval=0.25, file=sys.stderr)


def _render(args):
    from castline.film import write_image
    from castline.render import render

    from castline.film import WRITERS

    if args.output and Path(args.output).suffix.lower() not in WRITERS:
        raise CastlineError(f"-o {args.output}: unsupported image format (use {', '.join(WRITERS)})")
    scene = _load(args)
    pipeline = scene.render.pipeline
    if pipeline == "both":
        return _render_both(scene, args)
    output = Path(args.output) if args.output else Path("out") / f"{Path(scene.source).stem}-{pipeline}.png"
    total = scene.render.pattern.count * scene.camera.width * scene.camera.height
    with _progress_bar(total, not args.no_progress) as bar:
        result = render(scene, pipeline=pipeline, progress=bar.update)
    write_image(output, result.image)
    hits = int(result.samples.hit.sum())
    t = result.timings
    print(f"{output}: {scene.camera.width}x{scene.camera.height}, {pipeline}, "
          f"{scene.render.pattern.count} spp, {hits} of {total} samples hit; "
          + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in t.items()))


def _render_both(scene, args):
    """Both pipelines: three images (ray cast, rasterized, difference) and the statistics."""
    from castline.compare import compare_pipelines
    from castline.film import write_image

    base = Path(args.output) if args.output else Path("out") / f"{Path(scene.source).stem}.png"
    total = scene.render.pattern.count * scene.camera.width * scene.camera.height
    with _progress_bar(total, not args.no_progress) as bar:
        comparison = compare_pipelines(scene, progress=bar.update)
    raster = scene.render.raster
    paths = {name: base.with_name(f"{base.stem}-{name}{base.suffix}") for name in ("raycast", raster, "diff")}
    write_image(paths["raycast"], comparison.raycast.image)
    write_image(paths[raster], comparison.raster.image)
    # The difference image is scaled so its largest difference is white.
    scale = 1.0 / comparison.max_difference if comparison.max_difference > 0 else 1.0
    write_image(paths["diff"], comparison.difference * scale)
    from castline.report.sheets import comparison_sheet

    sheet = base.with_name(f"{base.stem}-sheet.png")
    comparison_sheet(sheet, comparison, title=f"{scene.source}: {scene.camera.width}x{scene.camera.height}, "
                                              f"{scene.render.pattern.count} spp, raster traversal {raster}")
    print(", ".join(str(p) for p in (*paths.values(), sheet)))
    print(comparison.summary())


def _plan(args):
    from castline.plan import build_plan

    scene = _load(args)
    print(f"scene: {scene.source}  pipeline: {scene.render.pipeline}  "
          f"camera: {scene.camera.projection}, pixel centre {scene.camera.pixel_center}, depth {scene.camera.depth}")
    print(build_plan(scene).format())


def main(argv=None):
    """Entry point of the ``castline`` console script; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = _parser().parse_args(argv or ["render"])  # bare `castline` renders the default comparison
    try:
        {"render": _render, "plan": _plan}[args.command](args)
    except CastlineError as error:
        print(f"castline: error: {error}", file=sys.stderr)
        return 2
    except MemoryError:
        print("castline: error: not enough memory for this render (lower --width/--height or --spp)",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("castline: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())

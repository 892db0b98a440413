"""Benchmark: peak memory of ``castline render scenes/default.toml``, per output pixel.

Each render is a fresh child process (``castline render`` with ``--pipeline``,
``--width``, ``--height``, ``--spp``, the images written into a temporary
folder); its peak resident set is the child's ``ru_maxrss``.  The table gives
it in MB and in bytes per output pixel beside the goal's bound (issue 25):
16 bytes per pixel per pipeline rendered (float32 RGBA; two for ``both``)
plus 300 MB, at any spp.

Run: ``python comparisons/bench_memory.py [--quick] [--json FILE]``
(``--quick``: only the 1024 x 768 rows).
"""

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import machine_line  # noqa: E402

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "default.toml"
SIZES = ((1024, 768, 1), (1024, 768, 16), (1024, 768, 64), (3840, 2160, 16))
PIPELINES = ("scanline", "raycast", "both")
BYTES_PER_PIXEL = 16  # float32 RGBA, per pipeline rendered
ALLOWANCE = 300e6


def peak_rss(command, cwd):
    """Peak resident bytes of ``command`` run as a child process (exits with its error output on failure)."""
    child = os.fork()
    if child == 0:
        os.chdir(cwd)
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
        os.execv(command[0], command)
    _, status, usage = os.wait4(child, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed with status {os.waitstatus_to_exitcode(status)}")
    return usage.ru_maxrss * 1024  # kilobytes on Linux


def bound(width, height, pipeline):
    """The goal's peak: 16 bytes a pixel per pipeline rendered, plus 300 MB."""
    return BYTES_PER_PIXEL * width * height * (2 if pipeline == "both" else 1) + ALLOWANCE


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the 1024 x 768 rows")
    parser.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = parser.parse_args()
    sizes = [s for s in SIZES if not args.quick or s[0] == 1024]
    rows = []
    print(machine_line())
    print(f"{'pipeline':<9} {'size':>10} {'spp':>4} {'peak MB':>8} {'B/pixel':>8} {'bound MB':>9}  within")
    with tempfile.TemporaryDirectory() as folder:
        for width, height, spp in sizes:
            for pipeline in PIPELINES:
                command = [sys.executable, "-m", "castline.cli", "render", str(SCENE), "--pipeline", pipeline,
                           "--width", str(width), "--height", str(height), "--spp", str(spp), "--no-progress",
                           "-o", str(Path(folder) / "image.png")]
                peak = peak_rss(command, folder)
                limit = bound(width, height, pipeline)
                row = {"pipeline": pipeline, "width": width, "height": height, "spp": spp, "peak_bytes": peak,
                       "bytes_per_pixel": peak / (width * height), "bound_bytes": limit, "within": peak <= limit}
                rows.append(row)
                print(f"{pipeline:<9} {f'{width}x{height}':>10} {spp:>4} {peak / 1e6:>8.0f} "
                      f"{row['bytes_per_pixel']:>8.1f} {limit / 1e6:>9.0f}  {'yes' if row['within'] else 'NO'}",
                      flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_line(), "rows": rows}, indent=1))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()

"""Benchmark: how long a user waits for ``castline render`` (the default comparison), beside numba's own start-up.

Each run is a fresh process, as a user's would be, timed round-robin:

* ``castline render``: the default scene, both pipelines, the images and the
  sheet written (into a temporary folder), with numba's cache warm;
* ``numba floor``: importing numpy and numba and calling one cached ``njit``
  function, the least any process that runs a cached numba kernel pays;
* ``python``: the interpreter alone.

With ``--cold``, the first render is also timed with an empty numba cache
(``NUMBA_CACHE_DIR`` set to a new folder: what a fresh install compiles), and
the compile time that ``castline render`` reports is printed beside it.

Run: ``python comparisons/bench_startup.py [--repeats 5] [--cold] [--json FILE]``.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import interleaved_medians, machine_line  # noqa: E402

FLOOR = """
import numba
@numba.njit(cache=True)
def one(x):
    return x + 1
one(1)
"""
DEFAULT_SCENE = Path(__file__).resolve().parents[1] / "scenes" / "default.toml"
COMPILE_LINE = re.compile(r"compilation or cache load \(([0-9.]+) s")


def timed_run(command, env, cwd):
    """Wall seconds of ``command`` in a fresh process, and what it printed; exits on failure."""
    start = time.perf_counter()
    done = subprocess.run(command, env=env, cwd=cwd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr[-2000:]}")
    return seconds, done.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cold", action="store_true", help="also time a first render with an empty numba cache")
    parser.add_argument("--json", metavar="FILE", help="also write the medians as JSON")
    args = parser.parse_args()
    print(machine_line())
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        render = [sys.executable, "-m", "castline.cli", "render", str(DEFAULT_SCENE), "-o", str(folder / "default.png"),
                  "--no-progress"]
        env = dict(os.environ)
        (folder / "floor").mkdir()
        floor_script = folder / "floor" / "floor.py"  # its own folder: numba caches beside the script
        floor_script.write_text(FLOOR)
        results = {}
        if args.cold:
            cold_env = dict(env, NUMBA_CACHE_DIR=str(folder / "numba-cache"))
            seconds, printed = timed_run(render, cold_env, folder)
            reported = COMPILE_LINE.search(printed)
            results["cold_render_s"] = seconds
            results["cold_compile_s"] = float(reported.group(1)) if reported else None
            print(f"first render, empty numba cache: {seconds:.1f} s wall, of which compile "
                  f"{results['cold_compile_s']} s (as castline reports it)")
        for command in (render, [sys.executable, str(floor_script)]):
            timed_run(command, env, folder)  # fill the caches (numba's, the primitives') before timing
        medians = interleaved_medians({
            "castline render": lambda: timed_run(render, env, folder),
            "numba floor": lambda: timed_run([sys.executable, str(floor_script)], env, folder),
            "python": lambda: timed_run([sys.executable, "-c", "pass"], env, folder),
        }, args.repeats)
    print(f"warm runs, fresh processes, medians of {args.repeats}:")
    for name, seconds in medians.items():
        print(f"  {name:<16} {seconds:6.2f} s")
    render_s, floor_s = medians["castline render"], medians["numba floor"]
    print(f"castline's own part: {render_s - floor_s:.2f} s; goal: castline render <= 1.5 s wall "
          f"(ratio {render_s / 1.5:.2f}; numba's floor alone is {floor_s / 1.5:.2f} of it)")
    results["warm_medians_s"] = medians
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_line(), "repeats": args.repeats, **results},
                                              indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()

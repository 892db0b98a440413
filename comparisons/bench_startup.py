"""Benchmark: how long a user waits for ``castline render``, beside processes that only start Python.

Each run is a fresh process, as a user's would be, timed round-robin:

* ``castline render``: the default scene, both pipelines, the images and the
  sheet written (into a temporary folder), every cache warm;
* ``imports only``: ``python -c "import numpy, OpenImageIO, embreex"``, the
  least a process that renders with castline's dependencies pays;
* ``python``: the interpreter alone.

Goal (issue 24): a warm ``castline render`` at most 2x ``imports only``.

``--all-scenes`` renders every scene of ``scenes/`` (its own pipeline and
size) cold and warm, each in a fresh process, medians of ``--repeats``: cold
with castline's cache (meshes, references) empty, as the
first render after an install; warm right after.  Goal: cold at most 2 s
more than warm for every scene.

``--stress`` runs ``castline stress`` cold (castline's cache and the home
folder, where Dr.Jit keeps its compiled kernels, new and empty) and warm
right after, each a fresh process.  Goal: cold at most 20 s more than warm.

Run: ``python comparisons/bench_startup.py [--repeats 5] [--all-scenes] [--stress] [--json FILE]``.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import interleaved_medians, machine_line  # noqa: E402

SCENES = Path(__file__).resolve().parents[1] / "scenes"
IMPORTS = "import numpy, OpenImageIO, embreex"


def timed_run(command, env, cwd):
    """Wall seconds of ``command`` in a fresh process; exits with its error output on failure."""
    start = time.perf_counter()
    done = subprocess.run(command, env=env, cwd=cwd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, command))} failed:\n{done.stderr[-2000:]}")
    return seconds


def castline_script():
    """The ``castline`` console script installed beside this interpreter, as a user runs it (``python -m
    castline.cli`` would run the module twice, as ``__main__`` and as imported, and time runpy too)."""
    script = Path(sys.executable).with_name("castline")
    if not script.is_file():
        raise SystemExit(f"{script}: no castline console script beside this Python; install castline into it first")
    return str(script)


def render_command(scene, output):
    return [castline_script(), "render", str(scene), "-o", str(output), "--no-progress"]


def empty_caches(env, folder):
    """``env`` with castline's user cache in a new empty folder under ``folder``."""
    folder.mkdir(parents=True)
    return dict(env, XDG_CACHE_HOME=str(folder / "xdg"))


def warm_medians(folder, env, repeats):
    """Medians of the default render and the peer processes, round-robin."""
    render = render_command(SCENES / "default.toml", folder / "default.png")
    commands = {"castline render": render, "imports only": [sys.executable, "-c", IMPORTS]}
    commands["python"] = [sys.executable, "-c", "pass"]
    for command in commands.values():
        timed_run(command, env, folder)  # fill every cache before timing
    return interleaved_medians({name: (lambda c=c: timed_run(c, env, folder)) for name, c in commands.items()},
                               repeats)


def scene_pairs(folder, env, repeats):
    """Per scene of scenes/: (median cold seconds, median warm seconds), each run in a fresh process."""
    pairs = {}
    for scene in sorted(SCENES.glob("*.toml")):
        cold, warm = [], []
        for k in range(repeats):
            run_env = empty_caches(env, folder / f"{scene.stem}-{k}")
            output = folder / f"{scene.stem}-{k}" / "out.png"
            cold.append(timed_run(render_command(scene, output), run_env, folder))
            warm.append(timed_run(render_command(scene, output), run_env, folder))
        pairs[scene.stem] = (statistics.median(cold), statistics.median(warm))
        print(f"  {scene.stem:<22} cold {pairs[scene.stem][0]:7.2f} s   warm {pairs[scene.stem][1]:6.2f} s   "
              f"cold - warm {pairs[scene.stem][0] - pairs[scene.stem][1]:7.2f} s", flush=True)
    return pairs


def stress_pair(folder, env, repeats):
    """Medians of a cold ``castline stress`` (castline's cache and the home folder, where Dr.Jit keeps its
    kernels, both new and empty) and of the warm one right after, each a fresh process: (cold, warm) seconds."""
    script = castline_script()
    cold, warm = [], []
    for k in range(repeats):
        run = folder / f"stress-{k}"
        (run / "home").mkdir(parents=True)
        run_env = dict(empty_caches(env, run / "caches"), HOME=str(run / "home"))
        for times, name in ((cold, "cold"), (warm, "warm")):
            times.append(timed_run([script, "stress", "--no-progress", "-o", str(run / name)], run_env, run))
    return statistics.median(cold), statistics.median(warm)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--all-scenes", action="store_true",
                        help="also render every scene of scenes/ cold (castline's cache empty) and warm")
    parser.add_argument("--stress", action="store_true",
                        help="also run castline stress cold (castline's and Dr.Jit's caches empty) and warm")
    parser.add_argument("--json", metavar="FILE", help="also write the medians as JSON")
    args = parser.parse_args()
    print(machine_line())
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        env = dict(os.environ)
        if env.pop("PYTHONDONTWRITEBYTECODE", None):
            # a user's Python caches bytecode; without it every run would compile castline's modules again
            print("PYTHONDONTWRITEBYTECODE is set here: unset for the timed processes, as on a user's machine")
        medians = warm_medians(folder, env, args.repeats)
        print(f"warm runs, fresh processes, medians of {args.repeats}:")
        for name, seconds in medians.items():
            print(f"  {name:<16} {seconds:6.2f} s")
        ratio = medians["castline render"] / medians["imports only"]
        print(f"castline render / imports only: {ratio:.2f} (goal: at most 2)")
        results["warm_medians_s"] = medians
        if args.all_scenes:
            print(f"every scene, cold (castline's cache empty) then warm, medians of {args.repeats}:")
            pairs = scene_pairs(folder / "scenes", env, args.repeats)
            worst = max(pairs, key=lambda name: pairs[name][0] - pairs[name][1])
            print(f"largest cold - warm: {worst}, {pairs[worst][0] - pairs[worst][1]:.2f} s (goal: at most 2 s)")
            results["scenes_cold_warm_s"] = pairs
        if args.stress:
            cold, warm = stress_pair(folder / "stress", env, args.repeats)
            print(f"castline stress, medians of {args.repeats}: cold {cold:.1f} s (castline's and Dr.Jit's caches "
                  f"empty), warm {warm:.1f} s; cold - warm {cold - warm:.1f} s (goal: at most 20 s)")
            results["stress_cold_warm_s"] = (cold, warm)
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_line(), "repeats": args.repeats, **results},
                                              indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()

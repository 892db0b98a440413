"""Helpers shared by the benchmark scripts: timing medians and the benchmark scenes.

Importing it sets the benchmark's process up as the ``castline`` command sets
up its own (:func:`castline.allocator.keep_freed_memory`), so frames are timed
as a user's command runs them; :func:`machine_line` says so.
"""

import os
import platform
import statistics
import textwrap
import time
from pathlib import Path

from castline import load_scene
from castline.allocator import keep_freed_memory

ALLOCATOR = keep_freed_memory()  # as castline.cli.main: a frame's fresh arrays reuse freed heap, not new pages


def interleaved_times(functions, repeats, clock=time.perf_counter):
    """Seconds of each named callable in each round, timed round-robin so all see the same machine load.

    Parameters
    ----------
    functions : dict of str -> callable
    repeats : int
        Rounds; each calls every function once, in order.
    clock : callable
        Seconds now: wall time by default; ``time.thread_time`` for single-threaded work on a shared
        machine (the calling thread's CPU time: the time it is descheduled does not count).

    Returns
    -------
    dict of str -> list of float
        ``repeats`` times per name, round by round.
    """
    times = {name: [] for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            start = clock()
            function()
            times[name].append(clock() - start)
    return times


def interleaved_medians(functions, repeats, clock=time.perf_counter):
    """Median seconds of each named callable over :func:`interleaved_times`' rounds (same arguments).

    Returns
    -------
    dict of str -> float
    """
    return medians_of(interleaved_times(functions, repeats, clock))


def medians_of(times):
    """The median of each name's times (dict of str -> list of float, as :func:`interleaved_times` returns)."""
    return {name: statistics.median(values) for name, values in times.items()}


def paired_ratio(times, numerator, denominator):
    """The median over rounds of times[numerator] / times[denominator]: each round's two times were taken back
    to back, so a machine whose speed drifts between rounds (a shared host) moves both alike."""
    return statistics.median(a / b for a, b in zip(times[numerator], times[denominator]))


def machine_line():
    allocator = "freed arrays kept as the castline command keeps them" if ALLOCATOR else "the C library's defaults"
    return (f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
            f"Python {platform.python_version()}; malloc: {allocator}")


def icosphere_scene(directory, *, subdivisions, size, radius=4.2, pipeline="raycast", shading="phong", material=None):
    """A classic-Phong icosphere with two lights filling most of a size x size frame.

    ``material``: dict of key -> TOML value text for the material instead (a model and its parameters).
    """
    path = Path(directory) / f"icosphere{subdivisions}_{size}.toml"
    keys = "".join(f"\n        {key} = {value}" for key, value in (material or {}).items())
    path.write_text(textwrap.dedent(f"""
        [camera]
        position = [0, 0, -10]
        look_at = [0, 0, 0]
        fov = 40.0
        width = {size}
        height = {size}
        [render]
        pipeline = "{pipeline}"
        lighting_space = "world"
        [[lights]]
        type = "directional"
        direction = [-0.5, 0.6, -0.6]
        color = [0.8, 0.7, 0.6]
        [[lights]]
        type = "directional"
        direction = [0.7, 0.1, -0.7]
        color = [0.3, 0.4, 0.7]
        [[lights]]
        type = "ambient"
        color = [0.1, 0.1, 0.1]
        [materials.m]
        shading = "{shading}"{keys}
        [[objects]]
        primitive = "sphere"
        radius = {radius}
        subdivisions = {subdivisions}
        material = "m"
        closed = true
        """))
    return load_scene(path)


def frame_rays(scene, frame):
    """The float32 primary rays of every sample of ``scene`` (origins relative to ``frame``), as castline's ray
    caster traces them: (n, 3) origins and (n, 3) unit directions."""
    import numpy as np

    from castline.raycast.trace import camera_rays
    from castline.sampling import sample_positions

    camera = scene.camera
    positions = sample_positions(scene.render.pattern, camera.width, camera.height, camera.pixel_center)
    return camera_rays(camera, positions.reshape(-1, 2), frame=frame, dtype=np.float32)

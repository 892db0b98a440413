"""Shared fixtures: scene files written into tmp_path from a dict-like TOML text."""

import textwrap

import pytest

from castline import load_scene


@pytest.fixture
def write_scene(tmp_path):
    """Write TOML text to ``tmp_path/name`` and return its path."""

    def write(text, name="scene.toml"):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path

    return write


@pytest.fixture
def scene_from(write_scene):
    """Load a scene from TOML text."""

    def load(text, name="scene.toml"):
        return load_scene(write_scene(text, name))

    return load


def camera_toml(*, position="[0, 0, -10]", look_at="[0, 0, 0]", fov=40.0, width=64, height=48,
                projection="gz", pixel_center="integer", depth="int", extra=""):
    return f"""
    [camera]
    position = {position}
    look_at = {look_at}
    up = [0, 1, 0]
    fov = {fov}
    width = {width}
    height = {height}
    projection = "{projection}"
    pixel_center = "{pixel_center}"
    depth = "{depth}"
    {extra}
    """


def smooth_sky(directions):
    """A smooth environment radiance of (..., 3) directions, every axis in it, slopes below 0.6 per radian.

    Bilinear lookups of it err by O(h^2), and by at most 0.6 x a direction's error.
    """
    d = directions
    return 0.5 + 0.3 * d + 0.1 * d[..., [1, 2, 0]] ** 2


FLAT_BOX = """
[[lights]]
type = "directional"
direction = [0, 0, -1]
color = [1, 1, 1]
[materials.m]
shading = "flat"
[[objects]]
primitive = "box"
material = "m"
"""
"""A scene's body after camera_toml(): one flat-shaded box in one light."""


ALL_CLONES = ["reference", "sse2", "avx2", "avx512f"]
"""Every instruction-set clone of the core's vectorised kernels (src/core/clone_choice.h), narrowest first."""


def clone_params(supported):
    """A pytest parameter per clone of ALL_CLONES, skipped with the reason where ``supported`` lacks it."""
    return [pytest.param(name, id=name, marks=pytest.mark.skipif(
        name not in supported, reason=f"this CPU does not run the {name} clone (it runs {', '.join(supported)})"))
        for name in ALL_CLONES]


def clone_switch(selected, select):
    """A fixture that runs a test under the clone its ``clone`` parameter names, restoring the previous one
    after: ``selected()`` names the clone in use, ``select(name)`` switches (``_core.raster_clone`` and
    ``_core.set_raster_clone``, or the shading pair)."""

    @pytest.fixture
    def use_clone(request):
        before = selected()
        select(request.node.callspec.params["clone"])
        yield
        select(before)

    return use_clone


def assert_clone_choice(family, variable, selected):
    """A clone family's choice (src/core/clone_choice.h): a clone this CPU does not run is refused in one line,
    from the call and from ``variable``, which fails the import naming itself; ``variable`` naming
    "reference" starts the family there.  ``selected``: the name of ``_core``'s function naming the clone in use
    ("raster_clone"); its setter is ``set_`` and that name."""
    import os
    import subprocess
    import sys

    from castline import _core

    with pytest.raises(ValueError, match=f"{family} clone 'avx9': not one this CPU runs"):
        getattr(_core, f"set_{selected}")("avx9")
    env = dict(os.environ, **{variable: "avx9"})
    done = subprocess.run([sys.executable, "-c", "import castline._core"], env=env, capture_output=True, text=True)
    assert done.returncode != 0
    assert f"{variable}: {family} clone 'avx9'" in done.stderr.strip().splitlines()[-1]
    env[variable] = "reference"
    done = subprocess.run([sys.executable, "-c", f"import castline._core as c; print(c.{selected}())"], env=env,
                          capture_output=True, text=True)
    assert done.stdout.strip() == "reference"


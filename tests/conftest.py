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

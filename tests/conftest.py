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

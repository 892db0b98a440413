"""Meshes trimesh builds or reads come from the user cache after their first use, without importing trimesh."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from castline.cache_files import read_arrays_entry
from castline.meshes import PRIMITIVE_PARAMETERS, make_primitive
from castline.mesh_cache import primitive_path
from castline.meshes import read_mesh_file

ROOT = Path(__file__).resolve().parents[1]
TRIMESH_PRIMITIVES = [name for name in PRIMITIVE_PARAMETERS if name not in ("plane", "quad")]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return tmp_path / "cache" / "castline" / "meshes"


def _arrays(mesh):
    return [mesh.positions, mesh.faces, mesh.normals, mesh.uvs]


@pytest.mark.parametrize("name", TRIMESH_PRIMITIVES)
def test_01_a_cached_primitive_is_the_mesh_trimesh_builds(name, cache):
    built = make_primitive(name, {}, source="s.toml", field="objects[0].primitive")
    assert len(list(cache.glob(f"{name}-*.arrays"))) == 1
    loaded = make_primitive(name, {}, source="s.toml", field="objects[0].primitive")
    for a, b in zip(_arrays(built), _arrays(loaded)):
        assert (a is None) == (b is None)
        if a is not None:
            np.testing.assert_array_equal(a, b)


def test_02_parameters_key_the_cache(cache):
    coarse = make_primitive("sphere", {"subdivisions": 1}, source="s", field="f")
    fine = make_primitive("sphere", {"subdivisions": 2}, source="s", field="f")
    assert len(fine.faces) == 4 * len(coarse.faces) == 320
    assert primitive_path("sphere", {"radius": 1.0, "subdivisions": 1}) != \
        primitive_path("sphere", {"radius": 1.0, "subdivisions": 2})


def test_03_an_unreadable_cache_file_is_built_again(cache):
    first = make_primitive("torus", {}, source="s", field="f")
    (path,) = cache.glob("torus-*.arrays")
    path.write_bytes(b"not an arrays entry")
    again = make_primitive("torus", {}, source="s", field="f")
    np.testing.assert_array_equal(first.positions, again.positions)
    np.testing.assert_array_equal(read_arrays_entry(path)["positions"], first.positions)  # and written anew


def test_04_a_cache_folder_that_cannot_be_written_still_builds(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    mesh = make_primitive("sphere", {"subdivisions": 1}, source="s", field="f")
    assert len(mesh.faces) == 80


def test_05_a_second_process_loads_the_default_scene_without_importing_trimesh(cache):
    load = ("import sys; from castline.scene import load_scene; "
            f"load_scene({str(ROOT / 'scenes' / 'default.toml')!r}); print('trimesh' in sys.modules)")
    env = {**os.environ, "XDG_CACHE_HOME": str(cache.parents[1])}
    runs = [subprocess.run([sys.executable, "-c", load], capture_output=True, text=True, env=env, timeout=300)
            for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr[-2000:] + runs[1].stderr[-2000:]
    assert [r.stdout.split()[-1] for r in runs] == ["True", "False"]


def test_06_a_mesh_file_is_read_once_and_an_edited_file_again(cache, tmp_path):
    source = ROOT / "scenes" / "teapot.obj"
    copy = tmp_path / "pot.obj"
    copy.write_bytes(source.read_bytes())
    first = read_mesh_file(copy, field="objects[0].mesh")
    assert len(list(cache.glob("pot-*.arrays"))) == 1
    again = read_mesh_file(copy, field="objects[0].mesh")
    for a, b in zip(_arrays(first), _arrays(again)):
        assert (a is None) == (b is None)
        if a is not None:
            np.testing.assert_array_equal(a, b)
    lines = source.read_text().splitlines()
    vertex = next(i for i, line in enumerate(lines) if line.startswith("v "))
    lines[vertex] = "v 0 0 0"  # a moved vertex: new bytes, a new key
    copy.write_text("\n".join(lines) + "\n")
    edited = read_mesh_file(copy, field="objects[0].mesh")
    assert len(list(cache.glob("pot-*.arrays"))) == 2
    assert not np.array_equal(edited.positions, first.positions)


def test_07_an_unreadable_mesh_file_is_a_scene_error_and_is_not_cached(cache, tmp_path):
    from castline.errors import SceneError

    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat nonsense\n")
    with pytest.raises(SceneError, match="bad.ply: objects.0..mesh: cannot read mesh"):
        read_mesh_file(bad, field="objects[0].mesh")
    assert not list(cache.glob("bad-*"))


def test_08_a_changed_mesh_loader_never_reads_what_an_older_one_stored(cache, tmp_path, monkeypatch):
    """The keys hold the SHA-256 of castline/meshes.py: a castline whose loading changed (a fix in how uvs or
    normals are read) gets new keys, for files and primitives alike, instead of the old arrays."""
    from castline import mesh_cache

    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.1\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    read_mesh_file(path)
    before = primitive_path("sphere", {"radius": 1.0, "subdivisions": 2})
    monkeypatch.setattr(mesh_cache, "BUILDER", "another loader")
    read_mesh_file(path)
    assert len(list(cache.glob("tri-*.arrays"))) == 2
    assert primitive_path("sphere", {"radius": 1.0, "subdivisions": 2}) != before


@pytest.mark.parametrize("distribution", ["trimesh", "numpy"])
def test_09_the_cache_keys_version_is_the_installed_one(distribution):
    from importlib.metadata import version as installed_version

    from castline.mesh_cache import version

    assert version(distribution) == installed_version(distribution)

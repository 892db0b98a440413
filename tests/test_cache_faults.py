"""The caches under faults: entries cut short, garbled or not matching their checksum, racing writers, no folder.

The scene is test_compare_reference's exact one (ks = 0, ka = kd: castline's local
integrator is exact), so "the right numbers" is a known answer: every pair within
1e-5; a partial image or a stale entry would differ by far more.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from castline import cli
from castline.cache_files import (CHECKSUM, arrays_digest, pixel_digest, read_arrays_entry, read_image_entry,
                                  write_arrays_entry, write_image_entry)
from castline.film import read_image, write_image
from conftest import camera_toml
from test_compare_reference import EXACT

EXACT_BOUND = 1e-5  # what test_compare_reference allows the exact scene


@pytest.fixture
def exact_scene(write_scene, tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return write_scene(camera_toml(position="[2, 3, -8]", width=32, height=24) + EXACT)


def _compare(scene, out, capsys):
    """Run ``castline compare``; (exit status, stdout, warning lines, largest difference of any pair)."""
    status = cli.main(["compare", str(scene), "-o", str(out)])
    captured = capsys.readouterr()
    record = json.loads((out / "scene-compare.json").read_text())
    warnings = [line for line in captured.err.splitlines() if line.startswith("castline: warning:")]
    return status, captured.out, warnings, max(p["max_abs"] for p in record["pairs"])


def _references(tmp_path):
    return sorted((tmp_path / "cache" / "castline").glob("*.exr"))


def _half(path):
    data = path.read_bytes()
    path.write_bytes(data[:len(data) // 2])  # what a process killed while writing leaves


def _garbage(path):
    path.write_bytes(np.random.default_rng(0).bytes(path.stat().st_size))


def _other_pixels(path):
    """The same header checksum over other pixels: a file whose contents changed after it was written."""
    image = read_image(path)
    write_image(path, image * 0.5, metadata={CHECKSUM: pixel_digest(image)})


@pytest.mark.slow
@pytest.mark.parametrize("damage", [_half, _garbage, _other_pixels], ids=["truncated", "garbage", "checksum"])
def test_01_a_damaged_reference_is_rendered_again_with_one_warning(exact_scene, tmp_path, capsys, damage):
    out = tmp_path / "out"
    assert _compare(exact_scene, out, capsys)[0] == 0
    (entry,) = _references(tmp_path)
    damage(entry)
    status, text, warnings, worst = _compare(exact_scene, out, capsys)
    assert status == 0 and "reference rendered in" in text and worst <= EXACT_BOUND
    assert len(warnings) == 1 and str(entry) in warnings[0], warnings
    assert read_image_entry(entry) is not None  # rewritten whole
    status, text, warnings, worst = _compare(exact_scene, out, capsys)
    assert "reference from the cache" in text and warnings == [] and worst <= EXACT_BOUND


def test_02_an_image_entry_reads_back_exactly_and_a_damaged_one_is_a_miss(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    image = np.random.default_rng(1).random((6, 8, 3)).astype(np.float32)
    path = tmp_path / "cache" / "castline" / "entry.exr"
    assert write_image_entry(path, image)
    np.testing.assert_array_equal(read_image_entry(path), image)
    assert list(path.parent.iterdir()) == [path]  # no temporary file left
    for damage in (_half, _garbage, _other_pixels):
        write_image_entry(path, image)
        damage(path)
        capsys.readouterr()
        assert read_image_entry(path) is None
        assert capsys.readouterr().err.count(f"castline: warning: cache entry {path}") == 1
    assert read_image_entry(tmp_path / "absent.exr") is None and capsys.readouterr().err == ""


def test_03_a_mesh_entry_whose_arrays_changed_is_a_miss(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    arrays = {"positions": np.arange(9.0).reshape(3, 3), "faces": np.array([[0, 1, 2]])}
    path = tmp_path / "cache" / "castline" / "meshes" / "m.arrays"
    assert write_arrays_entry(path, arrays)
    stored, whole = read_arrays_entry(path), path.read_bytes()
    assert stored.keys() == arrays.keys() and all(np.array_equal(stored[k], arrays[k]) for k in arrays)
    digest = np.frombuffer(bytes.fromhex(arrays_digest(arrays)), np.uint8)
    with open(path, "wb") as file:  # the same layout, one value changed, the old checksum
        for array in (np.array(list(arrays)), arrays["positions"] + 1, arrays["faces"], digest):
            np.save(file, array)
    assert read_arrays_entry(path) is None
    assert capsys.readouterr().err.count("does not match its checksum") == 1
    for broken in (b"", whole[:-40]):  # empty, truncated (each removed as it is found)
        path.write_bytes(broken)
        assert read_arrays_entry(path) is None
    assert capsys.readouterr().err.count("cannot be read") == 2


@pytest.mark.slow
def test_04_four_processes_rendering_one_uncached_reference_agree_and_leave_one_valid_entry(exact_scene,
                                                                                            tmp_path):
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache"), "CASTLINE_THREADS": "1"}
    runs = [subprocess.Popen([sys.executable, "-m", "castline.cli", "compare", str(exact_scene),
                              "-o", str(tmp_path / f"out{k}")], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for k in range(4)]
    results = [(run.wait(timeout=600), run.stderr.read()) for run in runs]
    for run in runs:
        run.stdout.close()
        run.stderr.close()
    assert [status for status, _ in results] == [0] * 4, [err[-2000:] for _, err in results]
    assert all("warning" not in err for _, err in results)
    pairs = [json.loads((tmp_path / f"out{k}" / "scene-compare.json").read_text())["pairs"] for k in range(4)]
    assert all(p == pairs[0] for p in pairs) and max(p["max_abs"] for p in pairs[0]) <= EXACT_BOUND
    folder = tmp_path / "cache" / "castline"
    (entry,) = _references(tmp_path)
    assert [p.name for p in folder.iterdir() if p.is_file()] == [entry.name]  # no temporary file left
    assert read_image_entry(entry) is not None


def test_05_an_unwritable_cache_folder_is_one_warning_and_the_right_numbers(write_scene, tmp_path, monkeypatch,
                                                                            capsys):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    scene = write_scene(camera_toml(position="[2, 3, -8]", width=32, height=24) + EXACT)
    runs = []
    for _ in range(2):  # and the second run renders again, as the cache cannot keep the reference
        status, text, warnings, worst = _compare(scene, tmp_path / "out", capsys)
        assert status == 0 and "reference rendered in" in text and worst <= EXACT_BOUND
        runs.append(warnings)
    assert len(runs[0]) == 1 and str(blocker) in runs[0][0]
    assert runs[1] == []  # one line per process: the second run's is not repeated


@pytest.mark.slow
def test_06_an_uncreatable_cache_folder_in_a_new_process_is_one_warning_line(write_scene, tmp_path):
    scene = write_scene(camera_toml(position="[2, 3, -8]", width=32, height=24) + EXACT)
    env = {**os.environ, "XDG_CACHE_HOME": "/proc/nope"}
    run = subprocess.run([sys.executable, "-m", "castline.cli", "compare", str(scene), "-o", str(tmp_path / "out")],
                         env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stderr.count("castline: warning:") == 1 and "/proc/nope/castline" in run.stderr
    record = json.loads((tmp_path / "out" / "scene-compare.json").read_text())
    assert max(p["max_abs"] for p in record["pairs"]) <= EXACT_BOUND

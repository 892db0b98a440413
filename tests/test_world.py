"""castline.world's face geometry (src/core/world/face_geometry.h): known answers, and numpy's own values."""

from pathlib import Path

import numpy as np
import pytest

from castline import _core
from castline.scene import load_scene
from castline.world import DEGENERATE_AREA, build_world

SCENES = sorted((Path(__file__).resolve().parents[1] / "scenes").glob("*.toml"))


def geometry(positions, faces):
    positions = np.ascontiguousarray(positions, np.float64)
    faces = np.ascontiguousarray(faces, np.int32)
    normals, degenerate = np.empty((len(faces), 3)), np.empty(len(faces), np.bool_)
    _core.face_geometry(positions, faces, DEGENERATE_AREA, normals, degenerate, 2)
    return normals, degenerate


def test_01_known_normals_and_areas():
    positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [1, 1e-13, 0], [1, 1e-11, 0], [0, 0, 3], [1, 1.5e-12, 0]]
    faces = [[0, 1, 2],  # counter-clockwise seen from +z: +z
             [0, 2, 1],  # the other winding: -z
             [0, 6, 1],  # in the x-z plane: (0, 0, 3) x (1, 0, 0) = (0, 3, 0)
             [0, 1, 3],  # collinear
             [0, 3, 4],  # aspect 2e13: no area
             [0, 3, 5],  # aspect 2e11: a sliver, still a face
             [3, 7, 0]]  # doubled area 3e-12 against its longest edge squared, 4: from the last corner to the first
    normals, degenerate = geometry(positions, faces)
    np.testing.assert_array_equal(normals[:3], [[0, 0, 1], [0, 0, -1], [0, 1, 0]])
    assert degenerate.tolist() == [False, False, False, True, True, False, True]
    np.testing.assert_array_equal(normals[3:5], 0.0)
    np.testing.assert_allclose(normals[5], [0, 0, 1])
    for scale in (1e-60, 1e60):  # the test is scale-free (while the cross product squared is a normal float64)
        scaled, no_area = geometry(np.asarray(positions) * scale, faces)
        np.testing.assert_array_equal(scaled[:3], normals[:3])
        assert no_area.tolist() == degenerate.tolist()


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_02_numpys_cross_and_norm_on_every_shipped_scene(path):
    world = build_world(load_scene(path))
    v0, v1, v2 = (world.positions[world.faces[:, i]] for i in range(3))
    cross = np.cross(v1 - v0, v2 - v0)
    length = np.linalg.norm(cross, axis=1)
    longest = np.max([((a - b) ** 2).sum(axis=1) for a, b in ((v1, v0), (v2, v1), (v0, v2))], axis=0)
    degenerate = ~(length > DEGENERATE_AREA * longest)
    np.testing.assert_array_equal(world.degenerate, degenerate)
    expected = np.divide(cross, length[:, None], out=np.zeros_like(cross), where=~degenerate[:, None])
    np.testing.assert_array_equal(world.face_normals, expected)  # bit for bit: the same operations in order

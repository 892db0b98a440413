"""Environment directions (issue 10, started): lat-long and cube-map coordinates, reflection, Snell refraction."""

import numpy as np
import pytest

from castline.shading.environment import (FACES, cube_directions, cube_faces, latlong_texel_coordinates, reflect,
                                          refract_rows)


@pytest.mark.parametrize("direction, face, st", [
    # face centres
    ((1, 0, 0), "px", (0.5, 0.5)), ((-1, 0, 0), "nx", (0.5, 0.5)), ((0, 1, 0), "py", (0.5, 0.5)),
    ((0, -1, 0), "ny", (0.5, 0.5)), ((0, 0, 1), "pz", (0.5, 0.5)), ((0, 0, -1), "nz", (0.5, 0.5)),
    # off-centre, one per face: (s, t) = ((sc + 1) / 2, (tc + 1) / 2) from the OpenGL table
    ((2, 1, 0.5), "px", ((-0.25 + 1) / 2, (-0.5 + 1) / 2)),
    ((-2, 1, 0.5), "nx", ((0.25 + 1) / 2, (-0.5 + 1) / 2)),
    ((0.5, 2, 1), "py", ((0.25 + 1) / 2, (0.5 + 1) / 2)),
    ((0.5, -2, 1), "ny", ((0.25 + 1) / 2, (-0.5 + 1) / 2)),
    ((0.5, 1, 2), "pz", ((0.25 + 1) / 2, (-0.5 + 1) / 2)),
    ((0.5, 1, -2), "nz", ((-0.25 + 1) / 2, (-0.5 + 1) / 2)),
    # an edge (|x| = |z|) and a corner (all equal) go to x first, then y
    ((1, 0, 1), "px", (0.0, 0.5)), ((1, 1, 1), "px", (0.0, 0.0)), ((0, -1, -1), "ny", (0.5, 1.0)),
    ((-1, -1, -1), "nx", (0.0, 1.0)),
])
def test_01_cube_face_selection_and_texel_coordinates_by_hand(direction, face, st):
    faces, coordinates = cube_faces(np.array([direction], float))
    assert FACES[faces[0]] == face
    np.testing.assert_allclose(coordinates[0], st, atol=1e-15)


def test_02_cube_coordinates_and_directions_invert_each_other():
    rng = np.random.default_rng(0)
    d = rng.normal(size=(5000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    faces, st = cube_faces(d)
    assert set(faces) == set(range(6)) and ((st >= 0) & (st <= 1)).all()
    np.testing.assert_allclose(cube_directions(faces, st), d, atol=1e-14)
    faces2, st2 = cube_faces(cube_directions(faces, st))
    assert (faces2 == faces).all()
    np.testing.assert_allclose(st2, st, atol=1e-14)


@pytest.mark.parametrize("direction, uv", [
    ((0, 0, -1), (0.0, 0.5)),      # u = atan2(0, 1) = 0 on the horizon
    ((1, 0, 0), (0.25, 0.5)),      # atan2(1, 0) = pi / 2
    ((0, 0, 1), (0.5, 0.5)),       # atan2(0, -1) = pi
    ((-1, 0, 0), (0.75, 0.5)),     # atan2(-1, 0) = -pi / 2, wrapped
    ((0, 1, 0), (None, 0.0)),      # the +Y pole is row 0 exactly (any column)
    ((0, -1, 0), (None, 1.0)),     # the -Y pole is the last row
    ((1, 1, 0), (0.25, 0.25)),     # 45 degrees above the horizon
])
def test_03_latlong_coordinates_are_mitsubas_envmap_layout(direction, uv):
    width, height = 64, 33
    st = latlong_texel_coordinates(np.array([direction], float) * 3.0, width, height)[0]  # any length
    if uv[0] is not None:
        assert st[0] == pytest.approx(uv[0] * width - 0.5, abs=1e-12)
    assert st[1] == pytest.approx(uv[1] * (height - 1), abs=1e-12)


def test_04_reflection_is_the_notes_formula_and_keeps_the_angle():
    n = np.array([0.0, 1.0, 0.0])
    e = np.array([np.sin(0.3), np.cos(0.3), 0.0])
    np.testing.assert_allclose(reflect(*e, *n), (-np.sin(0.3), np.cos(0.3), 0.0), atol=1e-15)


@pytest.mark.parametrize("angle, eta", [(0.0, 1 / 1.5), (np.radians(30), 1 / 1.5), (np.radians(60), 1 / 1.33),
                                        (np.radians(20), 1.5)])
def test_05_refraction_obeys_snell_and_stays_in_the_plane_of_incidence(angle, eta):
    n = np.array([[0.0, 0.0, 1.0]])
    e = np.array([[np.sin(angle), 0.0, np.cos(angle)]])  # towards the eye, above the surface
    t, transmitted = refract_rows(e, n, eta)
    assert transmitted[0]
    sin_t = np.sin(angle) * eta  # n1 sin(i) = n2 sin(t), eta = n1 / n2
    np.testing.assert_allclose(t[0], (-sin_t, 0.0, -np.sqrt(1 - sin_t**2)), atol=1e-15)


def test_06_beyond_the_critical_angle_the_light_is_totally_reflected():
    eta = 1.5  # leaving glass: the critical angle is asin(1 / 1.5) = 41.8 degrees
    n = np.array([[0.0, 0.0, 1.0]] * 2)
    angles = np.radians([41.0, 42.5])
    e = np.c_[np.sin(angles), np.zeros(2), np.cos(angles)]
    t, transmitted = refract_rows(e, n, eta)
    assert transmitted.tolist() == [True, False]
    np.testing.assert_allclose(t[1], (-np.sin(angles[1]), 0.0, np.cos(angles[1])), atol=1e-15)  # = R
    # a normal on the far side is turned to the eye's first
    flipped, _ = refract_rows(e[:1], -n[:1], eta)
    np.testing.assert_allclose(flipped, t[:1], atol=1e-15)

"""The shared matrices equal the note's formulas; rays invert them exactly."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from castline import camera as cam
from castline.camera import MAXINT
from castline.raycast import camera_rays, trace_primary
from castline.sampling import make_pattern, sample_positions
from castline.world import build_world
from conftest import camera_toml


def test_01_image_from_world_hand_computed_axis_camera():
    x_iw = cam.image_from_world([0, 0, -10], [0, 0, 0], [0, 1, 0])
    expected = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 10], [0, 0, 0, 1.0]])
    np.testing.assert_allclose(x_iw.matrix, expected, atol=1e-15)


def test_02_image_from_world_hand_computed_side_camera():
    # c = (10,0,0) looking at 0: Z = (-1,0,0), Y = (0,1,0), X = Y x Z = (0,0,1).
    x_iw = cam.image_from_world([10, 0, 0], [0, 0, 0], [0, 1, 0])
    expected = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 10], [0, 0, 0, 1.0]])
    np.testing.assert_allclose(x_iw.matrix, expected, atol=1e-15)
    np.testing.assert_allclose(x_iw.matrix @ x_iw.inverse, np.eye(4), atol=1e-15)


def test_03_up_is_orthogonalised():
    x_iw = cam.image_from_world([0, 0, -10], [0, 0, 0], [0, 1, -5])
    np.testing.assert_allclose(x_iw.matrix[1, :3], [0, 1, 0], atol=1e-15)


def test_04_world_plus_x_lands_on_image_right():
    camera = cam.make_camera([0, 0, -10], [0, 0, 0], [0, 1, 0], 40, 64, 64)
    sx = camera.screen_from_world.apply_points(np.array([[1.0, 0, 0]]))[0, 0]
    assert sx > 32


def test_05_gz_perspective_matrix():
    m = cam.ndc_from_image_gz(90.0, 1.0).matrix  # tan(45 deg) = 1 = 1/d
    np.testing.assert_allclose(m, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]], atol=1e-15)
    # x_ndc = X / (Z/d + 1), z_ndc = Z / (Z + d) with d = 1/tan(20 deg)
    d = 1 / np.tan(np.radians(20))
    t = cam.ndc_from_image_gz(40.0, 1.0)
    p = t.apply_points(np.array([[2.0, -1.0, 3.0]]))[0]
    np.testing.assert_allclose(p, [2 / (3 / d + 1), -1 / (3 / d + 1), 3 / (3 + d)], rtol=1e-14)


def test_06_pinhole_depth_maps_near_to_0_far_to_1():
    t = cam.ndc_from_image_pinhole(60.0, 1.0, 0.5, 20.0)
    z = t.apply_points(np.array([[0, 0, 0.5], [0, 0, 20.0], [1, 1, 5.0]]))
    np.testing.assert_allclose(z[:2, 2], [0, 1], atol=1e-15)
    np.testing.assert_allclose(z[2, :2], [1 / (5 * np.tan(np.radians(30)))] * 2, rtol=1e-14)


def test_07_screen_from_ndc_matrix():
    m = cam.screen_from_ndc(256, 128).matrix
    np.testing.assert_array_equal(m, [[128, 0, 0, 128], [0, -64, 0, 64], [0, 0, MAXINT, 0], [0, 0, 0, 1]])


def test_08_rotations_follow_the_note():
    for axis, v, expected in (("x", [0, 1, 0], [0, 0, 1]), ("y", [0, 0, 1], [1, 0, 0]), ("z", [1, 0, 0], [0, 1, 0])):
        r = cam.rotation(axis, 90)
        np.testing.assert_allclose(r.apply_vectors(np.array([v], float))[0], expected, atol=1e-15)


def test_09_stack_order_is_gzpushmatrix():
    # First pushed is leftmost: [translate, scale] scales the vertex first, then translates.
    m = cam.compose_stack([cam.translation([1, 0, 0]), cam.scaling(2.0)])
    np.testing.assert_allclose(m.apply_points(np.array([[1.0, 0, 0]]))[0], [3, 0, 0])
    np.testing.assert_allclose(m.matrix @ m.inverse, np.eye(4), atol=1e-15)


def test_10_normal_matrix_keeps_normals_perpendicular_under_nonuniform_scale():
    m = cam.compose_stack([cam.rotation("z", 30), cam.scaling([3.0, 1.0, 0.5])])
    normal = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    tangent = np.array([1.0, -1.0, 0.0])
    n_world = m.normal_matrix() @ normal
    t_world = m.apply_vectors(tangent[None])[0]
    assert abs(np.dot(n_world, t_world)) < 1e-12
    # The note's HW4 shortcut (rotation only, no scale) breaks perpendicularity here.
    shortcut = cam.rotation("z", 30).apply_vectors(normal[None])[0]
    assert abs(np.dot(shortcut, t_world)) / np.linalg.norm(t_world) > 0.1


def test_11_up_parallel_is_an_error():
    with pytest.raises(ValueError, match="parallel"):
        cam.image_from_world([0, 0, -10], [0, 0, 0], [0, 0, 3])


WALL = """
[render]
pipeline = "raycast"
[materials.m]
shading = "flat"
[[objects]]
primitive = "sphere"
radius = 2.5
subdivisions = 4
material = "m"
"""


def sphere_view(scene_from, projection, pixel_center):
    """A 40 x 30 view of the sphere above; the pinhole camera has near 2 and far 40."""
    extra = "near = 2.0\nfar = 40.0" if projection == "pinhole" else ""
    return scene_from(camera_toml(projection=projection, pixel_center=pixel_center, width=40, height=30,
                                  extra=extra) + WALL)


@pytest.mark.parametrize("projection", ["gz", "pinhole"])
@pytest.mark.parametrize("pixel_center", ["integer", "half"])
def test_12_ray_of_each_sample_crosses_the_near_plane_at_its_screen_position(scene_from, projection, pixel_center):
    scene = sphere_view(scene_from, projection, pixel_center)
    camera = scene.camera
    # Sample positions written out from the conventions: pixel (i, j) at (i, j), or (i + 1/2, j + 1/2) for
    # half centres, plus the 2 x 2 grid's offsets (+-1/4), ordered (sample, row, column).
    shift = 0.5 if pixel_center == "half" else 0.0
    j, i = np.mgrid[0:30, 0:40]
    grid = [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)]
    positions = np.stack([np.stack([i + shift + dx, j + shift + dy], axis=-1) for dx, dy in grid]).reshape(-1, 2)
    np.testing.assert_array_equal(sample_positions(make_pattern("grid", 4), 40, 30, pixel_center).reshape(-1, 2),
                                  positions)
    origins, directions = camera_rays(camera, positions)
    screen = camera.screen_from_world.apply_points(origins)
    np.testing.assert_allclose(screen[:, :2], positions, atol=1e-9)
    np.testing.assert_allclose(screen[:, 2], 0.0, atol=1e-3)  # z_ndc = 0: the near plane
    image = camera.image_from_world.apply_points(origins)
    near = 2.0 if projection == "pinhole" else 0.0
    np.testing.assert_allclose(image[:, 2], near, atol=1e-12)
    # Hand formula for the pixel centre: x_ndc = 2 sx / W - 1, X = x_ndc * (Z tan(fov/2) + 1) (gz, Z=0)
    # or x_ndc * near * tan(fov/2) (pinhole); Y likewise with the aspect ratio.
    t = np.tan(np.radians(20.0))
    scale = 1.0 if projection == "gz" else near * t
    x_ndc = 2 * positions[:, 0] / 40 - 1
    y_ndc = 1 - 2 * positions[:, 1] / 30
    np.testing.assert_allclose(image[:, 0], x_ndc * scale, atol=1e-12)
    np.testing.assert_allclose(image[:, 1], y_ndc * scale * 30 / 40, atol=1e-12)
    # Every ray comes from the centre of projection.
    eye = camera.eye_world
    to_origin = origins - eye
    cross = np.cross(to_origin / np.linalg.norm(to_origin, axis=1, keepdims=True), directions)
    assert np.abs(cross).max() < 1e-12


@pytest.mark.parametrize("projection", ["gz", "pinhole"])
@pytest.mark.parametrize("pixel_center", ["integer", "half"])
def test_13_project_then_cast_hits_the_point_again(scene_from, projection, pixel_center):
    scene = sphere_view(scene_from, projection, pixel_center)
    camera = scene.camera
    world = build_world(scene)
    # Points on the visible side of the mesh, off-centre inside faces facing the eye (at the centroid a
    # mix-up of the barycentric order would go unseen).
    weights = np.array([0.2, 0.5, 0.3])
    centroids = np.einsum("k,fkc->fc", weights, world.positions[world.faces])
    facing = np.einsum("ij,ij->i", world.face_normals, camera.eye_world - centroids) > 0.3
    points = centroids[facing][::7]
    screen = camera.screen_from_world.apply_points(points)
    samples = trace_primary(world, camera, screen[:, :2], (1, 1, len(points)))
    assert samples.hit.all()
    scale = np.abs(points).max()
    # float32 rays into Embree: hit points agree to a few float32 ulps of the scene scale.
    np.testing.assert_allclose(samples.world_position, points, atol=64 * np.finfo(np.float32).eps * scale)
    face = world.global_face(samples.object_id, samples.prim_id)
    facing_index = np.flatnonzero(facing)[::7]
    np.testing.assert_array_equal(face, facing_index)  # the points lie far from any edge
    # p = b0 v0 + b1 v1 + b2 v2: Embree's (u, v) become (b1, b2); float32 rays give ~1e-6.
    np.testing.assert_allclose(samples.bary, np.broadcast_to(weights, samples.bary.shape), atol=1e-4)


@pytest.mark.parametrize("pixel_center", ["integer", "half"])
def test_14_gz6_rays_pass_through_the_table_positions(scene_from, pixel_center):
    """HW6 shifts the geometry by (dx, dy): sample s of pixel (i, j) is at (i - dx, j - dy) (+ 1/2 for half
    centres).  Each hit of the pattern's rays projects back onto that position (the table typed in again)."""
    table = np.array([(-0.52, 0.38), (0.41, 0.56), (0.27, 0.08), (-0.17, -0.29), (0.58, -0.55), (-0.31, -0.71)])
    scene = scene_from(camera_toml(width=24, height=18, pixel_center=pixel_center, position="[3, 2, -8]",
                                   look_at="[0.2, -0.3, 0.4]") + WALL)
    world = build_world(scene)
    shape = (6, 18, 24)
    samples = trace_primary(world, scene.camera, make_pattern("gz6"), shape)
    shift = 0.5 if pixel_center == "half" else 0.0
    j, i = np.mgrid[0:18, 0:24]
    want = np.stack([np.stack([i + shift - dx, j + shift - dy], axis=-1) for dx, dy in table]).reshape(-1, 2)
    assert samples.hit.mean() > 0.3
    # Project the hits by the conventions' formulas: X = Y x Z, x_ndc = X / (Z/d + 1), y scaled by W/H.
    c, look = np.array([3.0, 2, -8]), np.array([0.2, -0.3, 0.4])
    z = (look - c) / np.linalg.norm(look - c)
    y = np.array([0.0, 1, 0]) - z[1] * z
    y /= np.linalg.norm(y)
    q = (samples.world_position[samples.hit] - c) @ np.stack([np.cross(y, z), y, z]).T
    w = q[:, 2] * np.tan(np.radians(20)) + 1
    screen = np.stack([12 * (q[:, 0] / w + 1), 9 * (1 - (24 / 18) * q[:, 1] / w)], axis=1)
    # Embree's float32 hit moves the point by a few float32 ulps: far below 1e-3 px at ~3 px per unit.
    np.testing.assert_allclose(screen, want[samples.hit], atol=1e-3)
    # The same through explicit positions (the path the tests and the CLI use for single rays).
    from_positions = trace_primary(world, scene.camera, want, shape)
    assert (from_positions.prim_id == samples.prim_id).mean() > 0.999  # rounding may flip an exact edge tie


vector = st.tuples(*[st.floats(-20, 20, allow_nan=False)] * 3)


@settings(max_examples=60, deadline=None)
@given(vector, vector, vector, st.floats(10, 120), st.integers(8, 400), st.integers(8, 400),
       st.sampled_from(["gz", "pinhole"]), st.floats(0.1, 2.0), st.floats(2.5, 50.0))
def test_15_matrices_equal_the_hand_formulas_for_any_camera(position, look_at, up, fov, width, height,
                                                          projection, near, far):
    """Random (mostly oblique) cameras: X_sp X_pi X_iw maps points as CONVENTIONS.md's formulas do."""
    from test_conventions import HandCamera

    c, look, up = np.array(position), np.array(look_at), np.array(up)
    view = look - c
    assume(np.linalg.norm(view) > 1e-3 and np.linalg.norm(np.cross(up, view)) > 1e-3 * np.linalg.norm(up)
           * np.linalg.norm(view) and np.linalg.norm(up) > 1e-3)
    camera = cam.make_camera(c, look, up, fov, width, height, projection=projection, near=near, far=far)
    hand = HandCamera(c, look, up, fov, width, height, projection, near, far)
    # Points in front of the camera: image depth in [near + 0.1, 40], anywhere across a wide cone.
    rng = np.random.default_rng(abs(hash((position, look_at, fov))) % 2**32)
    depth = rng.uniform(near + 0.1, 40.0, 16)
    sx, sy = rng.uniform(-width, 2 * width, 16), rng.uniform(-height, 2 * height, 16)
    points = hand.world_at(sx, sy, depth)
    got = camera.screen_from_world.apply_points(points)
    want = hand.screen(points)
    np.testing.assert_allclose(want[:, :2], np.stack([sx, sy], axis=1), rtol=0, atol=1e-9 * (width + height))
    np.testing.assert_allclose(got[:, :2], want[:, :2], rtol=0, atol=1e-9 * (width + height))
    np.testing.assert_allclose(got[:, 2], want[:, 2], rtol=1e-12, atol=1e-3)
    np.testing.assert_allclose(camera.eye_world, hand.eye, atol=1e-9 * (1 + np.abs(hand.eye).max()))
    np.testing.assert_allclose(camera.image_from_world.matrix[:3, :3], hand.axes, atol=1e-12)


def test_16_a_float32_hit_just_past_an_edge_is_rebuilt_onto_its_face():
    """Embree reports a hit whose float64 ray crosses the plane just outside the face (r1 + r2 > 1): the
    weights are scaled back onto the face, r_i / (r1 + r2), so b0 = 0 up to rounding and p is on the edge."""
    from types import SimpleNamespace

    from castline.raycast.trace import rebuild_hits

    corners = np.array([[0.0, 0.0, 5.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]])
    world = SimpleNamespace(face_offset=np.array([0, 1], np.int64), faces=np.array([[0, 1, 2]], np.int32),
                            positions=corners)
    x, y = 0.7, 0.3 + 2e-7  # r1 = x, r2 = y for this face and a ray along +z
    inside = 0.2, 0.3       # and a ray well inside, left as it is
    origins = np.array([[x, y, 0.0], [*inside, 0.0]])
    directions = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    n = len(origins)
    out = [np.empty(n, np.int32), np.empty(n, np.int32), np.empty((n, 3)), np.empty((n, 3)),
           np.empty(n, np.float32), np.empty(0, np.int32)]
    rebuild_hits(np.zeros(n, np.int32), np.zeros(n, np.int32), np.full(n, 0.5, np.float32), np.full(n, 0.5, np.float32),
                 origins, directions, np.zeros(3), world, np.eye(4), False, *out)
    object_id, prim_id, bary, position, z = out[:5]
    total = x + y
    b1, b2 = x / total, y / total
    assert np.array_equal(bary[0], [1.0 - b1 - b2, b1, b2])
    assert abs(bary[0, 0]) <= 2 * np.finfo(float).eps and b1 + b2 <= 1.0 + np.finfo(float).eps
    np.testing.assert_allclose(position[0], b1 * corners[1] + b2 * corners[2], rtol=0, atol=1e-15)
    assert np.array_equal(bary[1], [1.0 - inside[0] - inside[1], *inside])
    assert np.array_equal(object_id, [0, 0]) and np.array_equal(prim_id, [0, 0]) and np.array_equal(z, [5.0, 5.0])

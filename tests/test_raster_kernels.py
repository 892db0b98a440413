"""The rasterizer's vectorised kernels (src/core/raster/simd/) under every clone this CPU runs, and its binning
on the pool.

The fixed-pattern coverage (scan-line spans and LEE rows, with the z-buffer's test) and the sample rebuild are
each one body compiled several ways: the scalar reference (``-fno-tree-vectorize``) and the SSE2, AVX2 and
AVX-512 clones (``castline._core.raster_clones()`` lists those this CPU runs; ``set_raster_clone`` or the
``CASTLINE_RASTER_CLONE`` environment variable picks one).  Everything in them is exact int64 arithmetic or
one IEEE double operation at a time in the scalar order (no FMA under -ffp-contract=off), so the bound is
0: every clone must give the brute-force answer below, bit for bit.  A clone this CPU lacks is skipped with
its reason.

* test_01: the traversal's buffers (both traversals; int and float depth; ties to the first or the last drawn;
  counting; overwriting) equal a brute-force numpy answer: every sample tested against every triangle's
  snapped edges with the top-left bias, its depth from the float plane, the triangles in submission order;
  the layer mode equals the reference clone's;
* test_02: the rebuilt samples (clipped pieces among them) equal numpy's evaluation of the rebuild's formulas
  at every hit, bit for bit; misses are -1 and zeros;
* test_03: the bins are the same arrays on 1 and 2 threads and are a per-triangle Python binning's, over
  several chunks of ``_core.BIN_CHUNK`` triangles;
* test_04: a clone the CPU does not run is refused in one line, from the call and from the variable, and
  the variable picks the clone, and without it both families start on the widest clone the CPU runs.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from castline import _core, load_scene
from castline.raster.pipeline import surface_samples
from castline.raster.traverse import TILE, tile_bins, traverse
from castline.render import Prepared
from castline.sampling import make_pattern, offsets_at
from conftest import ALL_CLONES, assert_clone_choice, camera_toml, clone_params, clone_switch
from test_core_raster import OBJECTS

SUPPORTED = _core.raster_clones()
MAXINT = 2147483647
SCENES = Path(__file__).resolve().parents[1] / "scenes"
CLONES = clone_params(SUPPORTED)
use_clone = clone_switch(_core.raster_clone, _core.set_raster_clone)


# Two coplanar quads over the objects of test_core_raster: equal depths where they overlap.
COPLANAR = """
[[objects]]
primitive = "quad"
size = [3, 2]
segments = 2
material = "m"
transform = [{ translate = [0.3, 0.2, -1.5] }, { rotate_y = 30 }]
[[objects]]
primitive = "quad"
size = [2, 3]
material = "m"
transform = [{ translate = [0.3, 0.2, -1.5] }, { rotate_y = 30 }]
"""

FRAMES = {  # fixed patterns (the kernels'), several samples a pixel, both depth formats
    "gz6-int": (dict(projection="gz", depth="int"), '[render]\npattern = "gz6"\n'),
    "grid-float": (dict(projection="pinhole", depth="float", pixel_center="half", extra="near = 0.5\nfar = 40"),
                   '[render]\npattern = "grid"\nspp = 4\n'),
}


@pytest.fixture(scope="module", params=list(FRAMES))
def frame(request, tmp_path_factory):
    camera, render_table = FRAMES[request.param]
    path = tmp_path_factory.mktemp("frame") / "scene.toml"
    path.write_text(camera_toml(position="[0.5, 0.8, -7]", width=70, height=50, **camera) + render_table + OBJECTS
                    + COPLANAR)
    scene = load_scene(path)
    return scene, Prepared(scene)


def brute_force(tris, camera, pattern, *, mode, last=False):
    """tri_buf and the depth buffer from every sample against every triangle, in numpy (src/core/raster/
    fixed_point.h's snapping, edges and bias; plane.h's depth; depth.h's modes)."""
    offsets = pattern.kernel_arguments(camera.pixel_center)[0]
    k, height, width = pattern.count, camera.height, camera.width
    j, i = np.mgrid[0:height, 0:width].astype(np.int64)
    int_depth = camera.depth == "int"
    tri = np.full((k, height, width), 0 if mode == "count" else -1, np.int32)
    z_buffer = np.full((k, height, width), MAXINT if int_depth else np.float32(MAXINT), np.int32 if int_depth else
                       np.float32)
    for t in range(len(tris.xy)):
        c, zc = tris.xy[t], tris.z[t]
        x0, y0 = c[0]
        dx1, dy1, dx2, dy2 = c[1, 0] - x0, c[1, 1] - y0, c[2, 0] - x0, c[2, 1] - y0
        det = dx1 * dy2 - dy1 * dx2
        if not det != 0.0:
            continue
        gx = ((zc[1] - zc[0]) * dy2 - (zc[2] - zc[0]) * dy1) / det
        gy = (dx1 * (zc[2] - zc[0]) - dx2 * (zc[1] - zc[0])) / det
        for s in range(k):
            cx, cy = offsets[s]
            x = np.rint((c[:, 0] - cx) * 256).astype(np.int64)
            y = np.rint((c[:, 1] - cy) * 256).astype(np.int64)
            area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0])
            if area == 0:
                continue
            if area < 0:
                x, y = x[[0, 2, 1]], y[[0, 2, 1]]
            inside = np.ones((height, width), bool)
            for a_, b_ in ((1, 2), (2, 0), (0, 1)):  # edge e opposite corner e, from a_ to b_
                xa, ya, xb, yb = x[a_], y[a_], x[b_], y[b_]
                ea, eb = ya - yb, xb - xa
                ec = -(ea * xa + eb * ya)
                bias = 0 if (yb < ya or (yb == ya and xb > xa)) else -1
                inside &= ea * (256 * i) + eb * (256 * j) + ec + bias >= 0
            if mode == "count":
                tri[s][inside] += 1
                continue
            z = np.where(inside, zc[0] + gx * (i + cx - x0) + gy * (j + cy - y0), 0.0)  # outside: never stored
            if int_depth:
                stored_z = np.where(z < MAXINT, np.floor(np.minimum(z, MAXINT)), MAXINT).astype(np.int32)
                beyond = MAXINT
            else:
                stored_z, beyond = z.astype(np.float32), np.float32(MAXINT)
            old = z_buffer[s]
            if mode == "overwrite":
                wins = inside & (stored_z < beyond)
            else:
                wins = inside & ((stored_z < old) | (last & (stored_z == old) & (stored_z < beyond)))
            z_buffer[s] = np.where(wins, stored_z, old)
            tri[s] = np.where(wins, t, tri[s])
    return tri, z_buffer


OPTIONS = {"depth-test": dict(mode="depth"), "ties-last": dict(mode="depth", last=True),
           "count": dict(mode="count"), "overwrite": dict(mode="overwrite")}


def traversal_options(mode, last=False):
    return dict(count=mode == "count", overwrite=mode == "overwrite", depth_ties="last" if last else "first")


@pytest.mark.parametrize("option", list(OPTIONS))
def test_01_every_clone_covers_and_depth_tests_as_the_brute_force_edge_test(frame, option):
    scene, prepared = frame
    tris, camera, pattern = prepared.triangles, scene.camera, scene.render.pattern
    expected_tri, expected_z = brute_force(tris, camera, pattern, **OPTIONS[option])
    assert (expected_tri > 0).sum() > 2000  # the objects cover much of the frame
    before = _core.raster_clone()
    try:
        for clone in SUPPORTED:
            _core.set_raster_clone(clone)
            for algorithm in ("scanline", "lee"):
                tri, z = traverse(tris, camera, pattern, algorithm=algorithm, **traversal_options(**OPTIONS[option]))
                assert np.array_equal(tri, expected_tri), (clone, algorithm)
                if option != "count":
                    assert z.dtype == expected_z.dtype and z.tobytes() == expected_z.tobytes(), (clone, algorithm)
                layered = traverse(tris, camera, pattern, algorithm=algorithm, layer=1)
                _core.set_raster_clone("reference")
                assert all(a.tobytes() == b.tobytes() for a, b in
                           zip(layered, traverse(tris, camera, pattern, algorithm=algorithm, layer=1)))
                _core.set_raster_clone(clone)
    finally:
        _core.set_raster_clone(before)


def rebuilt_by_numpy(tri_buf, tris, world, camera, pattern):
    """bary and world_position (n, 3) of the hits of tri_buf, by src/core/raster/rebuild.cpp's formulas."""
    k, height, width = tri_buf.shape
    s, j, i = (a.reshape(-1) for a in np.mgrid[0:k, 0:height, 0:width])
    t = tri_buf.reshape(-1)
    hit = t >= 0
    s, j, i, t = s[hit], j[hit], i[hit], t[hit]
    offset = offsets_at(pattern, camera.pixel_center, s, i, j, width)
    px, py = i + offset[:, 0], j + offset[:, 1]
    c, inv_w = tris.xy[t], tris.inv_w[t]
    xa, ya = c[:, 0, 0] - px, c[:, 0, 1] - py
    xb, yb = c[:, 1, 0] - px, c[:, 1, 1] - py
    xc, yc = c[:, 2, 0] - px, c[:, 2, 1] - py
    e = [xb * yc - yb * xc, xc * ya - yc * xa, xa * yb - ya * xb]
    area = e[0] + e[1] + e[2]
    flat = ~(area != 0.0)
    e = [np.where(flat, 1.0, v) for v in e]
    area = np.where(flat, 1.0, area)
    low = [np.where(v / area < 0.0, 0.0, v / area) for v in e]
    weights = [np.where(1.0 < v, 1.0, v) * inv_w[:, m] for m, v in enumerate(low)]
    inv_total = 1.0 / (weights[0] + weights[1] + weights[2])
    b = [v * inv_total for v in weights]
    slot = tris.clip_slot[t]
    q = tris.clip_bary[np.maximum(slot, 0)]
    blended = [b[0] * q[:, 0, m] + b[1] * q[:, 1, m] + b[2] * q[:, 2, m] for m in range(3)]
    b = [np.where(slot >= 0, u, v) for u, v in zip(blended, b)]
    corners = world.positions[world.faces[tris.face[t]]]  # (hits, 3, 3)
    point = [b[0] * corners[:, 0, a] + b[1] * corners[:, 1, a] + b[2] * corners[:, 2, a] for a in range(3)]
    return hit, np.stack(b, axis=1), np.stack(point, axis=1)


@pytest.fixture(scope="module")
def clipped_scene():
    scene = load_scene(SCENES / "clipping.toml").with_overrides(width=90, height=70)
    prepared = Prepared(scene)
    assert (prepared.triangles.clip_slot >= 0).sum() >= 4  # pieces of faces through the near plane
    return scene, prepared


@pytest.mark.parametrize("pattern_name", ["scene's", "jitter"])
@pytest.mark.parametrize("clone", CLONES)
def test_02_every_clone_rebuilds_the_samples_as_numpy_evaluates_the_formulas(clipped_scene, pattern_name, clone,
                                                                           use_clone):
    scene, prepared = clipped_scene
    pattern = make_pattern("jitter", 4, seed=3) if pattern_name == "jitter" else scene.render.pattern
    tris, camera, world = prepared.triangles, scene.camera, prepared.world
    tri_buf, z = traverse(tris, camera, pattern)
    samples = surface_samples(tri_buf, z, tris, world, camera, pattern)
    hit, bary, point = rebuilt_by_numpy(tri_buf, tris, world, camera, pattern)
    assert hit.sum() > 1000 and (tris.clip_slot[tri_buf.reshape(-1)[hit]] >= 0).sum() > 100
    assert np.array_equal(samples.hit, hit)
    assert samples.bary[hit].tobytes() == bary.tobytes()
    assert samples.world_position[hit].tobytes() == point.tobytes()
    face = tris.face[tri_buf.reshape(-1)[hit]]
    assert np.array_equal(samples.object_id[hit], world.face_object[face])
    assert np.array_equal(samples.prim_id[hit], face - world.face_offset[world.face_object[face]])
    assert (samples.object_id[~hit] == -1).all() and (samples.prim_id[~hit] == -1).all()
    assert not samples.bary[~hit].any() and not samples.world_position[~hit].any()


def bins_by_python(tris, camera, reach):
    """Each tile's triangles in submission order, from each triangle's widened box (src/core/raster/bin.cpp)."""
    tiles_x, tiles_y = -(-camera.width // TILE), -(-camera.height // TILE)
    bins = [[] for _ in range(tiles_x * tiles_y)]
    lo_x, hi_x, lo_y, hi_y = reach
    for t, c in enumerate(tris.xy):
        x_lo, x_hi = c[:, 0].min() - hi_x - 1.0, c[:, 0].max() - lo_x + 1.0
        y_lo, y_hi = c[:, 1].min() - hi_y - 1.0, c[:, 1].max() - lo_y + 1.0
        if x_hi < 0 or y_hi < 0 or x_lo > camera.width - 1 or y_lo > camera.height - 1:
            continue
        i0, i1 = max(int(np.floor(x_lo)), 0), min(int(np.ceil(x_hi)), camera.width - 1)
        j0, j1 = max(int(np.floor(y_lo)), 0), min(int(np.ceil(y_hi)), camera.height - 1)
        for ty in range(j0 // TILE, j1 // TILE + 1):
            for tx in range(i0 // TILE, i1 // TILE + 1):
                bins[ty * tiles_x + tx].append(t)
    return bins


def test_03_the_bins_on_one_and_two_threads_are_one_pass_in_submission_order(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(camera_toml(width=300, height=200)
                    + '[materials.m]\n[[objects]]\nprimitive = "sphere"\nradius = 4.6\nsubdivisions = 5\n'
                    + 'material = "m"\n[[objects]]\nprimitive = "sphere"\nradius = 1.0\nsubdivisions = 5\n'
                    + 'material = "m"\ntransform = [{ translate = [-4, 2, -2] }]\n')
    scene = load_scene(path)
    tris = Prepared(scene).triangles
    assert len(tris.xy) > 2 * _core.BIN_CHUNK  # several chunks
    one = tile_bins(tris, scene.camera, scene.render.pattern, threads=1)
    two = tile_bins(tris, scene.camera, scene.render.pattern, threads=2)
    for name in ("start", "items", "order"):
        assert getattr(one, name).tobytes() == getattr(two, name).tobytes(), name
    expected = bins_by_python(tris, scene.camera, (0.0, 0.0, 0.0, 0.0))  # the centre pattern: no offsets
    assert [list(two.items[a:b]) for a, b in zip(two.start[:-1], two.start[1:])] == expected
    assert sum(map(len, expected)) > len(tris.xy)  # triangles across tile borders go to each of their tiles


def test_04_a_clone_the_cpu_does_not_run_is_refused_in_one_line():
    assert_clone_choice("raster", "CASTLINE_RASTER_CLONE", "raster_clone")
    assert SUPPORTED[:2] == ["reference", "sse2"] and set(SUPPORTED) <= set(ALL_CLONES)
    # unset, every family starts on the widest clone this CPU runs
    env = dict(os.environ)
    env.pop("CASTLINE_RASTER_CLONE", None)
    env.pop("CASTLINE_SHADING_CLONE", None)
    env.pop("CASTLINE_RAYCAST_CLONE", None)
    script = "import castline._core as c; print(c.raster_clone(), c.shading_clone(), c.raycast_clone())"
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True)
    assert done.stdout.split() == [SUPPORTED[-1]] * 3


"""The vectorised shading (src/core/shading/simd/) under every clone this CPU runs.

The untextured Phong-mode samples of the classic model and of every BRDF model but the mirror
(Lambert, normalised Phong, Blinn-Phong, GGX, Disney in its three variants) are shaded by lanes
whose bodies are each compiled several ways: the scalar
reference (one lane at a time, ``-fno-tree-vectorize``) and the SSE2, AVX2 and AVX-512 clones
(``castline._core.shading_clones()`` lists the ones this CPU runs; ``set_shading_clone`` or the
``CASTLINE_SHADING_CLONE`` environment variable picks one).  Every operation in it is an IEEE operation
(+ - * /, sqrt: correctly rounded, no FMA under -ffp-contract=off) or the same glibc ``pow``, ``exp2``
or ``log`` call, in the per-sample path's order (GGX and Disney run the per-sample code itself per
lane), so the bound is 0 ulp: every clone must give the per-sample path's doubles, bit for bit.  A
clone this CPU lacks is skipped with its reason.

* test_01: known answers on a synthetic scene of edge cases (back faces, cancelling and zero normals, an
  eye on the surface, exponents 0, integers, a fraction and one past the squaring limit, lighting spaces
  with and without a transform, a constant eye; for the BRDF models, face tangents and zero ones, and
  per model the parameters that switch its branches: Blinn-Phong's two normalisations, GGX's smallest
  and largest roughness, Disney's variants, metallic 0 and 1, subsurface, sheen, clearcoat,
  anisotropy, a black base, specular 0), against the per-sample ``classic_shade`` or
  ``physical_shade`` (``_core.shade_points`` at ``_core.normal_rows``' normals) and numpy for the
  Gouraud lanes and misses mixed in; test_01b secondary-ray eyes against the reference clone; test_01c tiles
  of one object's lanes (shaded in place), of two objects, and a partial block, against shade_point;
* test_02: the golden cases of the scenes with such materials under each clone;
* test_03: a clone the CPU does not run is refused in one line, from the call and from the variable;
* test_04: the benchmark's batch (``_core.phong_batch``) of each model's lanes.
"""

import numpy as np
import pytest

from castline import _core
from castline.shading.disney import VARIANTS
from castline.shading.models import BLINN_PHONG, CLASSIC, DISNEY, GGX, LAMBERT, PHONG
from conftest import ALL_CLONES, assert_clone_choice, clone_params, clone_switch

SUPPORTED = _core.shading_clones()
N_FACES = 160  # edge_case_scene's
PHONG_SCENES = {"default", "filters", "shading-phong", "transparency", "two-rooms",  # classic Phong materials
                "phong-blinn",  # Lambert, normalised Phong and Blinn-Phong ones
                "conductors", "disney-balls", "disney-rows"}  # GGX, Disney
ROW = 16  # parameters.ROW_WIDTH


def disney_row(base, variant, **values):
    """A Disney parameter row (the core's columns) from ``base`` and the named values (the rest 0)."""
    column = _core.table_layouts()["disney"]
    row = np.zeros(ROW)
    row[column["base_color"]:column["base_color"] + 3] = base
    for name, value in values.items():
        row[column[name]] = value
    row[column["variant"]] = VARIANTS.index(variant)
    return row


def brdf_row(*values):
    row = np.zeros(ROW)
    row[:len(values)] = values
    return row


# Objects 0, 1, 2 of edge_case_scene: (model id, parameter row) each; object 3 is Gouraud (classic).
MODEL_SETS = {
    "lambert-phong": [(LAMBERT, None), (PHONG, 7.0), (PHONG, 32.5)],  # normalised Phong of exponents 7, 32.5
    "blinn-ggx": [
        (BLINN_PHONG, brdf_row(0.3, 0.2, 0.1, 0.5, 0.6, 0.7, 7.0, 0.0)),   # kd, ks, n = 7, exact C(n)
        (BLINN_PHONG, brdf_row(0.1, 0.4, 0.2, 0.8, 0.3, 0.5, 32.5, 1.0)),  # n = 32.5 (pow), approximate C(n)
        (GGX, brdf_row(0.3, 0.143036, 0.375307, 1.44205, 3.983, 2.38556, 1.60336))],  # gold, alpha 0.3
    "blinn0-ggx-edges": [
        (BLINN_PHONG, brdf_row(0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.0, 0.0)),  # n = 0: the lobe is C(0)
        (GGX, brdf_row(1e-4, 0.2, 0.9, 1.1, 3.9, 2.4, 2.1)),              # alpha at its floor
        (GGX, brdf_row(1.0, 1.5, 1.5, 1.5, 0.0, 0.0, 0.0))],              # alpha 1, k = 0
    "disney": [
        (DISNEY, disney_row([0.8, 0.3, 0.2], "2014", subsurface=0.6, specular=0.5, specular_tint=0.4,
                            roughness=0.35, anisotropic=0.7, sheen=0.8, sheen_tint=0.5, clearcoat=0.8,
                            clearcoat_gloss=0.6)),
        (DISNEY, disney_row([0.2, 0.5, 0.9], "2012", metallic=0.5, specular=0.5, roughness=0.6, clearcoat=0.3,
                            clearcoat_gloss=1.0)),
        (DISNEY, disney_row([0.7, 0.6, 0.1], "mitsuba", metallic=0.3, subsurface=0.5, specular=0.6,
                            specular_tint=0.7, roughness=0.4, anisotropic=0.5, sheen=1.0, sheen_tint=0.3,
                            clearcoat=1.0, clearcoat_gloss=0.2))],
    "disney-edges": [
        (DISNEY, disney_row([0.0, 0.0, 0.0], "mitsuba", specular=0.0, roughness=0.0, sheen=1.0, sheen_tint=0.5,
                            subsurface=0.3)),  # a black base: tint 1; specular 0: eta 1
        (DISNEY, disney_row([0.9, 0.6, 0.3], "2014", metallic=1.0, roughness=0.0, clearcoat=1.0)),
        (DISNEY, disney_row([0.4, 0.4, 0.9], "mitsuba", metallic=1.0, specular=1.0, specular_tint=1.0,
                            roughness=1.0, anisotropic=1.0, clearcoat=0.5, clearcoat_gloss=1.0))],
}


CLONES = clone_params(SUPPORTED)
use_clone = clone_switch(_core.shading_clone, _core.set_shading_clone)


def bits(a):
    return np.ascontiguousarray(a, np.float64).view(np.uint64)


def unit_rows(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def edge_case_scene(seed=5, models=None):
    """Four objects (Phong x 3, Gouraud x 1) over random triangles, with the edge cases of the docstring;
    ``models``: a MODEL_SETS key, objects 0, 1, 2 of those models, with face tangents (every fifth one
    zero: the basis of N), instead of classic."""
    rng = np.random.default_rng(seed)
    n_obj, faces_per, n_lights = 4, 40, 3
    n_faces = n_obj * faces_per  # N_FACES
    n_vert = 3 * n_faces
    normals = rng.normal(size=(n_vert, 3))
    normals[:9] = [[1, 0, 0], [-1, 0, 0], [0, 0, 0]] * 3  # faces 0..2: corners that cancel at equal weights
    normals[9:12] = 0.0                                     # face 3: no vertex normal at all
    face_normals = unit_rows(rng, n_faces)
    face_normals[3] = 0.0                                   # face 3: degenerate (the ambient term only)
    physical = models is not None
    frames = np.zeros((0, 6))
    if physical:
        frames = np.ascontiguousarray(rng.normal(size=(n_faces, 6)))
        frames[::5] = 0.0
    mesh_args = dict(object_mode=np.array([2, 2, 2, 1], np.int32),
                     face_offset=np.arange(0, n_faces + 1, faces_per, dtype=np.int64),
                     faces=np.arange(n_vert, dtype=np.int32).reshape(n_faces, 3), normals=normals,
                     face_normals=face_normals, frames=frames, uvs=np.zeros((0, 2)),
                     w_vertex=np.ones(n_vert), screen=False)
    # classic rows ka, kd, ks, spec: exponents 7 (squaring), 0, 32.5 (pow), 1e6 (past the squaring limit: pow)
    params = np.zeros((4, ROW))
    params[:, :9] = rng.uniform(0.1, 0.9, size=(4, 9))
    params[:, 9] = [7.0, 0.0, 32.5, 1e6]
    model = None
    if physical:
        model = np.array([m for m, _ in MODEL_SETS[models]] + [CLASSIC], np.int32)  # + classic (the Gouraud object)
        for o, (m, row) in enumerate(MODEL_SETS[models]):
            if m == PHONG:
                params[o, 6] = row  # normalised Phong: kd, ks random, this exponent
            elif row is not None:
                params[o] = row
    objects = np.zeros((n_obj, 8))
    objects[:, 0] = [0, 1, 2, 3]                    # material of each object
    objects[:, 1:4] = rng.normal(size=(n_obj, 3)) * 5.0  # eye point
    objects[:, 4:7] = unit_rows(rng, n_obj)         # the constant eye vector
    objects[:, 7] = [1, 0, 0, 1]                    # objects 1, 2: a lighting space with a transform
    space = np.tile(np.eye(4), (n_obj, 1, 1))
    for o in (1, 2):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        space[o, :3, :3] = 1.7 * q
        space[o, :3, 3] = rng.normal(size=3)
    normal_matrix = np.ascontiguousarray(np.linalg.inv(space[:, :3, :3]).transpose(0, 2, 1))
    lighting_args = (model, params, np.array([0.0, 1.0, 0.0, 0.0]), objects, space, normal_matrix,
                     np.ascontiguousarray(unit_rows(rng, n_obj * n_lights).reshape(n_obj, n_lights, 3)),
                     rng.uniform(0.2, 1.0, size=(n_lights, 3)), np.array([0.1, 0.2, 0.3]))
    return rng, mesh_args, lighting_args


def edge_case_samples(rng, mesh_args, lighting_args, n=1000):
    """Samples of every object, some misses, faces 0..3 in each tile, two on the object-0 eye point."""
    faces_per = 40
    obj = rng.integers(-1, 4, size=n).astype(np.int32)
    prim = rng.integers(0, faces_per, size=n).astype(np.int32)
    obj[::16], prim[::16] = 0, np.arange(len(prim[::16])) % 4  # the edge-case faces 0..3 of object 0
    bary = rng.dirichlet([1, 1, 1], size=n)
    bary[::16] = [0.5, 0.5, 0.0]                                # cancelling corners 0 and 1 of faces 0..2
    position = rng.normal(size=(n, 3)) * 3.0
    eye_on_surface = np.flatnonzero(obj == 0)[:2]
    position[eye_on_surface] = lighting_args[3][0, 1:4]         # object 0 lights in the world: its eye
    return obj, prim, bary, position


def shade(mesh, lighting, obj, prim, bary, position, eye_points, background):
    out = np.full((len(obj), 3), np.nan)
    corner_colors = np.arange(9, dtype=float).reshape(1, 3, 3) / 10.0
    face_slot = np.zeros(N_FACES, np.int64)  # every Gouraud face on corner_colors' one row
    _core.shade_samples(mesh, lighting, None, 1.0, obj, prim, bary, position, eye_points, np.zeros((0, 4)),
                        face_slot, corner_colors, background, out)
    return out, corner_colors


def diffuse_albedo(model, row):
    """What each model's ambient term multiplies La by (models.h's diffuse_albedo), in its order."""
    if model == GGX:
        return np.zeros(3)
    metallic = _core.table_layouts()["disney"]["metallic"]
    return (1.0 - row[metallic]) * row[:3] if model == DISNEY else row[:3]


@pytest.mark.parametrize("models", [None, *MODEL_SETS], ids=["classic", *MODEL_SETS])
@pytest.mark.parametrize("clone", CLONES)
def test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit(clone, models, use_clone):
    rng, mesh_args, lighting_args = edge_case_scene(models=models)
    mesh, lighting = _core.ShadingMesh(**mesh_args), _core.Lighting(*lighting_args)
    obj, prim, bary, position = edge_case_samples(rng, mesh_args, lighting_args)
    background = np.array([0.25, 0.5, 0.75])
    out, corners = shade(mesh, lighting, obj, prim, bary, position, np.zeros((0, 3)), background)

    phong = np.flatnonzero((obj >= 0) & (obj < 3))
    face = (mesh_args["face_offset"][obj[phong]] + prim[phong]).astype(np.int64)
    normals = np.empty((len(phong), 3))
    _core.normal_rows(mesh, face, np.ascontiguousarray(bary[phong]), np.zeros(len(phong), bool), normals)
    want = np.empty((len(phong), 3))
    frames = mesh_args["frames"]
    tangents = np.ascontiguousarray(frames[face, :3]) if len(frames) else np.zeros((len(phong), 3))
    _core.shade_points(lighting, np.ascontiguousarray(position[phong]), normals, tangents, obj[phong], want)
    assert np.array_equal(bits(out[phong]), bits(want)), f"{clone}: a Phong lane differs from shade_point"
    gouraud = obj == 3
    b, c = bary[gouraud], corners[0]  # the Gouraud blend k0 c0 + k1 c1 + k2 c2 in the kernel's order
    assert np.array_equal(out[gouraud], b[:, :1] * c[0] + b[:, 1:2] * c[1] + b[:, 2:] * c[2])
    assert np.array_equal(out[obj < 0], np.broadcast_to(background, (int((obj < 0).sum()), 3)))
    # known answers: no normal (face 3 of object 0) or no eye vector (a lane on its eye) leaves N.E = 0, so
    # no light shades and the colour is Ka La (object 0's material 0), exactly
    params, ambient = lighting_args[1], lighting_args[-1]
    only_ambient = (obj == 0) & ((prim == 3) | np.all(position == lighting_args[3][0, 1:4], axis=1))
    assert only_ambient.sum() >= 3
    model0 = CLASSIC if models is None else MODEL_SETS[models][0][0]
    ambient_only = diffuse_albedo(model0, params[0]) * ambient  # Ka La, or the model's albedo times La
    assert np.array_equal(out[only_ambient], np.broadcast_to(ambient_only, (int(only_ambient.sum()), 3)))
    assert (np.abs(normals).sum(axis=1) == 0).any()


@pytest.mark.parametrize("clone", CLONES)
def test_01c_tiles_of_one_object_shaded_in_place_and_tiles_of_two_give_shade_point_bit_for_bit(clone, use_clone):
    rng, mesh_args, lighting_args = edge_case_scene(seed=13)
    mesh, lighting = _core.ShadingMesh(**mesh_args), _core.Lighting(*lighting_args)
    tile = 64  # tile.h's tile_size
    obj = np.full(4 * tile, -1, np.int32)
    obj[:tile] = 0                          # one object, every lane (shaded from the tile's own lanes)
    obj[tile:2 * tile] = 1                  # another object, a lighting space with a transform
    obj[2 * tile:3 * tile] = [0, 1] * (tile // 2)  # two objects: each gathered apart, its own constants
    obj[3 * tile:3 * tile + 37] = 2         # 37 hits, then misses: lanes padded past a partial block
    prim = rng.integers(4, 40, size=len(obj)).astype(np.int32)
    bary = rng.dirichlet([1, 1, 1], size=len(obj))
    position = rng.normal(size=(len(obj), 3)) * 3.0
    out, _ = shade(mesh, lighting, obj, prim, bary, position, np.zeros((0, 3)), np.zeros(3))
    hit = np.flatnonzero(obj >= 0)
    face = (mesh_args["face_offset"][obj[hit]] + prim[hit]).astype(np.int64)
    normals = np.empty((len(hit), 3))
    _core.normal_rows(mesh, face, np.ascontiguousarray(bary[hit]), np.zeros(len(hit), bool), normals)
    want = np.empty((len(hit), 3))
    _core.shade_points(lighting, np.ascontiguousarray(position[hit]), normals, np.zeros((len(hit), 3)), obj[hit],
                       want)
    assert np.array_equal(bits(out[hit]), bits(want)), f"{clone}: a lane of a one- or two-object tile differs"
    assert np.all(out[obj < 0] == 0.0)


@pytest.mark.parametrize("clone", CLONES)
def test_01b_secondary_ray_eyes_give_the_reference_clones_doubles(clone, use_clone):
    rng, mesh_args, lighting_args = edge_case_scene(seed=11)
    mesh, lighting = _core.ShadingMesh(**mesh_args), _core.Lighting(*lighting_args)
    obj, prim, bary, position = edge_case_samples(rng, mesh_args, lighting_args)
    eyes = rng.normal(size=(len(obj), 3)) * 4.0
    eyes[5] = position[5]  # a ray's origin on its own hit: no eye vector
    got, _ = shade(mesh, lighting, obj, prim, bary, position, eyes, np.zeros(3))
    _core.set_shading_clone("reference")
    want, _ = shade(mesh, lighting, obj, prim, bary, position, eyes, np.zeros(3))
    assert np.array_equal(bits(got), bits(want)), clone


def golden_cases():
    from test_golden import golden

    return [(s, p) for s, p in golden.case_ids() if s in PHONG_SCENES]


@pytest.mark.parametrize("clone", CLONES)
def test_02_the_phong_golden_cases_render_bit_for_bit_under_every_clone(clone, use_clone):
    from test_golden import MANIFEST, golden

    cases = golden_cases()
    assert len(cases) >= len(PHONG_SCENES) * 2
    for scene, pipeline in cases:
        arrays, files = golden.render_case(scene, pipeline)
        problems = golden.differences(scene, pipeline, arrays, files, MANIFEST)
        assert not problems, f"{clone}: {scene} / {pipeline}:\n  " + "\n  ".join(problems)


def test_03_a_clone_the_cpu_does_not_run_is_refused_in_one_line():
    assert_clone_choice("shading", "CASTLINE_SHADING_CLONE", "shading_clone")
    assert SUPPORTED[:2] == ["reference", "sse2"] and set(SUPPORTED) <= set(ALL_CLONES)


@pytest.mark.parametrize("models, model", [(None, CLASSIC), ("blinn-ggx", BLINN_PHONG), ("blinn-ggx", GGX),
                                           ("disney", DISNEY)],
                         ids=["classic", "blinn-phong", "ggx", "disney"])
def test_04_the_benchmarks_batch_holds_every_hit_of_its_model_and_shades_them_alike_under_every_clone(models, model):
    rng, mesh_args, lighting_args = edge_case_scene(seed=3, models=models)
    mesh, lighting = _core.ShadingMesh(**mesh_args), _core.Lighting(*lighting_args)
    obj, prim, bary, position = edge_case_samples(rng, mesh_args, lighting_args)
    out, _ = shade(mesh, lighting, obj, prim, bary, position, np.zeros((0, 3)), np.zeros(3))
    batch = _core.phong_batch(mesh, lighting, obj, prim, bary, position, model)
    of_model = [o for o in range(3) if (CLASSIC if models is None else MODEL_SETS[models][o][0]) == model]
    lanes = np.isin(obj, of_model)
    assert batch.hits == lanes.sum()
    assert batch.calls >= len(of_model) * (len(obj) // 64)  # each such object in nearly every tile of 64
    red = {c: batch.shade(mesh, lighting, c) for c in SUPPORTED}
    assert len(set(red.values())) == 1, red  # the same doubles summed in the same order
    assert red["reference"] == pytest.approx(out[lanes, 0].sum(), rel=1e-12)  # another order: rounding only
    hot = {c: batch.shade(mesh, lighting, c, hot=True) for c in SUPPORTED}
    assert len(set(hot.values())) == 1 and batch.hot_hits <= batch.calls * 64

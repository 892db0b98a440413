"""Texture lookups: hand-computed bilinear values per wrap mode and addressing rule, mip levels, summed areas."""

import numpy as np
import pytest

from castline.shading.textures import box_mean, lookup, mip_pyramid, pyramid_bytes, summed_area_table

# A 3 x 4 (h x w) one-channel texture with texel (i, j) = 10 j + i: every value says where it came from.
TEXELS = (10.0 * np.arange(3)[:, None] + np.arange(4)[None, :])[..., None]


@pytest.mark.parametrize("address, uv, expected", [
    # gz: s = u (w - 1) = 3u, t = v (h - 1) = 2v
    ("gz", (0.0, 0.0), 0.0),
    ("gz", (1.0, 1.0), 23.0),                         # the last texel exactly
    ("gz", (0.5, 0.25), 0.5 * 10 + 1.5),              # s = 1.5, t = 0.5: 10 t + s
    # gl: s = 4u - 1/2, t = 3v - 1/2
    ("gl", (0.125, 1 / 6), 0.0),                      # the first texel's centre
    ("gl", (0.5, 0.5), 10 * 1.0 + 1.5),               # s = 1.5, t = 1
    ("gz", (0.3, 0.8), 10 * 1.6 + 0.9),               # s = 0.9, t = 1.6: weights far from 1/2
    ("gl", (0.3, 0.8), 10 * 1.9 + 0.7),               # s = 0.7, t = 1.9
])
def test_01_bilinear_inside_the_texture_is_the_planar_function_it_samples(address, uv, expected):
    # inside, the texel values are the plane 10 t + s, which bilinear interpolation reproduces exactly
    got = lookup(TEXELS, np.array([uv]), address=address, wrap="clamp")[0, 0]
    assert got == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("wrap, expected", [
    # gz, u = 3.25 / 3: s = 3.25 -> texels x = 3 and 4 at row t = 0 with weights 3/4, 1/4;
    # x = 4 wraps to 0 (repeat), 3 (clamp), 3 (mirror)
    ("repeat", 0.75 * 3 + 0.25 * 0),
    ("clamp", 3.0),
    ("mirror", 3.0),
])
def test_02_every_texel_index_goes_through_the_wrap_mode(wrap, expected):
    assert lookup(TEXELS, np.array([[3.25 / 3, 0.0]]), wrap=wrap)[0, 0] == pytest.approx(expected, abs=1e-12)


def test_03_mirror_and_repeat_beyond_one_period():
    # gz, u = -2/3: s = -2 -> repeat: texel 2; mirror (period 8: 0 1 2 3 3 2 1 0): index -2 -> 6 -> texel 1
    uv = np.array([[-2 / 3, 0.0]])
    assert lookup(TEXELS, uv, wrap="repeat", filter="nearest")[0, 0] == 2.0
    assert lookup(TEXELS, uv, wrap="mirror", filter="nearest")[0, 0] == 1.0
    assert lookup(TEXELS, uv, wrap="clamp", filter="nearest")[0, 0] == 0.0


def test_04_nearest_picks_floor_of_s_plus_one_half():
    # gz: s = 3u; u = 0.5 / 3 - 1e-9 -> s just below 0.5 -> texel 0; just above -> texel 1
    below, above = 0.5 / 3 - 1e-9, 0.5 / 3 + 1e-9
    assert lookup(TEXELS, np.array([[below, 0.0], [above, 0.0]]), filter="nearest")[:, 0].tolist() == [0.0, 1.0]


@pytest.mark.parametrize("shape", [(8, 8), (8, 6), (5, 7), (1, 9), (3, 3)])
def test_05_mip_levels_are_exact_block_means(shape):
    rng = np.random.default_rng(sum(shape))
    texels = rng.random((*shape, 3))
    levels = mip_pyramid(texels)
    assert levels[-1].shape[:2] == (1, 1)
    for below, above in zip(levels, levels[1:]):
        h, w = below.shape[:2]
        assert above.shape[:2] == (max(1, h // 2), max(1, w // 2))
        for j in range(above.shape[0]):
            for i in range(above.shape[1]):
                # 2 x 2 blocks; the last block of an odd side takes the leftover row or column too
                rows = slice(2 * j, h if j == above.shape[0] - 1 else 2 * j + 2)
                cols = slice(2 * i, w if i == above.shape[1] - 1 else 2 * i + 2)
                np.testing.assert_allclose(above[j, i], below[rows, cols].mean(axis=(0, 1)), rtol=1e-12)
    if shape == (8, 8):  # a power of two: the top is the mean, the pyramid a third of the texture more
        np.testing.assert_allclose(levels[-1][0, 0], texels.mean(axis=(0, 1)), rtol=1e-12)
        assert pyramid_bytes(texels) == texels.nbytes * (16 + 4 + 1) // 64


def test_06_the_summed_area_table_equals_brute_force_box_sums():
    rng = np.random.default_rng(3)
    texels = rng.random((7, 9, 2))
    table = summed_area_table(texels)
    for _ in range(50):
        i0, i1 = sorted(rng.choice(10, 2, replace=False))
        j0, j1 = sorted(rng.choice(8, 2, replace=False))
        np.testing.assert_allclose(box_mean(table, i0, j0, i1, j1), texels[j0:j1, i0:i1].mean(axis=(0, 1)),
                                   rtol=1e-12)


def test_07_obj_and_ply_uvs_are_flipped_to_texture_space_on_load(tmp_path):
    """(u, v) = (0, 0) is the image's top-left texel; OBJ's vt has v up, so vt (0.25, 0.1) becomes (0.25, 0.9)."""
    from castline.meshes import read_mesh_file

    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.1\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    uvs = read_mesh_file(path).uvs  # trimesh may reorder vertices: compare as sets
    np.testing.assert_allclose(sorted(map(tuple, uvs)), sorted([(0.25, 0.9), (1.0, 1.0), (0.0, 0.0)]), atol=1e-12)


def test_08_8_bit_files_are_srgb_decoded_unless_srgb_is_false_and_float_files_stay_linear(tmp_path):
    from castline.film import write_image
    from castline.shading.textures import load_texture

    values = np.array([[[0.0, 0.04045, 0.5], [128 / 255, 64 / 255, 1.0]]], np.float32)  # on the 8-bit grid or not
    png, exr = tmp_path / "t.png", tmp_path / "t.exr"
    write_image(png, values)
    write_image(exr, values)
    stored = np.round(values * 255) / 255  # what the PNG holds

    def srgb_to_linear(c):  # IEC 61966-2-1
        return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)

    np.testing.assert_allclose(load_texture(png), srgb_to_linear(stored), atol=3e-5)  # OpenImageIO's curve
    np.testing.assert_allclose(load_texture(png, srgb=False), stored, atol=1e-7)
    np.testing.assert_allclose(load_texture(exr), values, atol=1e-7)


def test_09_an_unreadable_texture_is_one_error_naming_the_file(tmp_path):
    from castline.errors import CastlineError
    from castline.shading.textures import load_texture

    bad = tmp_path / "broken.png"
    bad.write_bytes(b"not a png")
    with pytest.raises(CastlineError, match="broken.png: cannot read texture"):
        load_texture(bad)

"""Image files: reproducible bytes and the 8-bit rule."""

import numpy as np
import OpenImageIO as oiio

from castline.film import read_image, write_image


def test_01_exr_files_carry_no_time_stamp_so_the_same_image_gives_the_same_bytes(tmp_path):
    image = np.random.default_rng(1).random((6, 8, 3)).astype(np.float32)
    write_image(tmp_path / "a.exr", image)
    spec = oiio.ImageInput.open(str(tmp_path / "a.exr")).spec()
    assert not spec.getattribute("DateTime")  # OpenImageIO would stamp the wall-clock time (EXR capDate)
    np.testing.assert_array_equal(read_image(tmp_path / "a.exr"), image)


def test_02_eight_bit_files_store_round_255_c_clamped_without_gamma(tmp_path):
    image = np.array([[[0.0, 0.5, 1.0], [-0.2, 0.002, 3.0]]], np.float32)
    write_image(tmp_path / "a.png", image)
    expected = np.array([[[0, 128, 255], [0, 1, 255]]]) / 255.0  # round(255 * 0.5) = 128, round(0.51) = 1
    np.testing.assert_allclose(read_image(tmp_path / "a.png"), expected, atol=1e-7)

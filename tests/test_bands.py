"""Frames drawn in bands (castline.bands) equal the whole frame bit for bit.

Small frames are forced into bands of one 64-row tile (``band_samples`` below
their sample count): the images, hit counts, statistics and, for both
pipelines, the differing samples and their causes must be exactly the whole
frame's, under a filter wider than a pixel, jittered patterns, both rasterizer
traversals and the BSP tree.
"""

from pathlib import Path

import numpy as np
import pytest

from castline import bands
from castline.commands.compare import compare_pipelines
from castline.render import render
from castline.scene import load_scene
from castline.plan import build_plan
from castline.surface import SampleTally, SurfaceSamples

ROOT = Path(__file__).resolve().parents[1]

FORCED = 1  # band_samples: every frame goes in bands of one tile row


def scene_of(name, **overrides):
    # 160 rows: bands of 64, 64 and 32 rows, so two band edges cross the frame
    return load_scene(ROOT / "scenes" / f"{name}.toml").with_overrides(width=96, height=160, **overrides)


CASES = {
    "default 4 spp (flat floor, Phong)": lambda: scene_of("default", spp=4),
    "filters (4 jittered, Gaussian radius 2)": lambda: scene_of("filters", spp=4),
    "default, LEE": lambda: scene_of("default", spp=4, raster="lee"),
    "default, BSP": lambda: scene_of("default", spp=1, visibility="bsp"),
    "textures (ray differentials)": lambda: scene_of("textures", spp=1),
}


def assert_same_render(whole, banded):
    assert isinstance(whole.samples, SurfaceSamples) and isinstance(banded.samples, SampleTally)  # in bands
    assert whole.image.dtype == banded.image.dtype == np.float32
    differ = whole.image != banded.image
    assert not differ.any(), f"{int(differ.any(axis=2).sum())} pixels differ, first at {np.argwhere(differ)[0]}"
    assert banded.hit_count == whole.hit_count and banded.samples.shape == whole.samples.shape
    assert banded.statistics == whole.statistics


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("pipeline", ["raycast", "scanline"])
def test_01_each_pipeline_in_bands_renders_the_whole_frame_bit_for_bit(case, pipeline):
    scene = CASES[case]()
    plan_reason = bands.whole_frame_reason(scene, build_plan(scene.with_overrides(pipeline=pipeline)), pipeline)
    whole, forced = render(scene, pipeline=pipeline), render(scene, pipeline=pipeline, band_samples=FORCED)
    if plan_reason is not None:  # the plan keeps this frame whole (the rasterizer's texture footprints): so it is
        assert isinstance(forced.samples, SurfaceSamples), f"{case} / {pipeline}: {plan_reason}"
        assert np.array_equal(forced.image, whole.image)
        return
    assert_same_render(whole, forced)


@pytest.mark.parametrize("case", ["default 4 spp (flat floor, Phong)", "filters (4 jittered, Gaussian radius 2)"])
def test_02_both_pipelines_in_bands_keep_every_differing_sample_and_its_cause(case):
    scene = CASES[case]()
    whole, banded = compare_pipelines(scene), compare_pipelines(scene, band_samples=FORCED)
    assert whole.differing_samples > 0  # the shipped scenes' edges always give some
    assert isinstance(banded.raycast.samples, SampleTally)
    assert np.array_equal(banded.differing_index, whole.differing_index)
    assert np.array_equal(banded.cause_of, whole.cause_of) and banded.causes == whole.causes
    assert np.array_equal(banded.raycast.image, whole.raycast.image)
    assert np.array_equal(banded.raster.image, whole.raster.image)
    assert np.array_equal(banded.difference, whole.difference)
    assert (banded.differing_pixels, banded.max_difference) == (whole.differing_pixels, whole.max_difference)
    assert banded.summary() == whole.summary()


def test_03_bands_are_whole_tiles_with_the_filter_margin_inside_the_frame():
    layout = bands.bands(160, 64, 2, 64)
    assert [(b.y0, b.y1) for b in layout] == [(0, 64), (64, 128), (128, 160)]
    assert [(b.w0, b.w1) for b in layout] == [(0, 66), (62, 130), (126, 160)]
    assert [(b.t0, b.t1) for b in layout] == [(0, 128), (0, 160), (64, 160)]
    assert [(b.w0, b.w1) for b in bands.bands(160, 64, 0, 64)] == [(0, 64), (64, 128), (128, 160)]
    scene = scene_of("default", spp=16)  # 96 x 16 samples a row: 2^20 samples hold 682 rows, 10 tiles
    assert bands.band_rows_for(scene, 1 << 20, 64) == 640 and bands.band_rows_for(scene, 1, 64) == 64


def test_04_what_needs_every_sample_keeps_the_whole_frame_and_says_so_over_the_cap():
    from castline.errors import CastlineError

    glass = load_scene(ROOT / "scenes" / "transparency.toml")
    assert bands.whole_frame_reason(glass, build_plan(glass.with_overrides(pipeline="raycast")),
                                    "raycast") == "transparency"
    big = scene_of("default", spp=4).with_overrides(width=8192, height=4096)  # 2^27 samples
    with pytest.raises(CastlineError, match=r"8192 x 4096 x 4 = 134217728 samples: --gzpixel needs every "
                                            r"sample of the frame at once, at most 67108864"):
        render(big, pipeline="scanline", needs_samples="--gzpixel")


def test_05_bands_do_not_depend_on_the_thread_count():
    import dataclasses

    scene = CASES["filters (4 jittered, Gaussian radius 2)"]()
    compared = [compare_pipelines(dataclasses.replace(scene, render=dataclasses.replace(scene.render, threads=n)),
                                  band_samples=FORCED) for n in (1, 2)]
    one, two = compared
    assert np.array_equal(one.raycast.image, two.raycast.image) and np.array_equal(one.raster.image, two.raster.image)
    assert np.array_equal(one.differing_index, two.differing_index) and np.array_equal(one.cause_of, two.cause_of)

"""Procedural textures: Perlin's reference values, proven ranges and slopes, period 256 far out, seeds, checker."""

import math

import numpy as np
import pytest

from castline.shading.procedural import (
    NOISE2_BOUND,
    NOISE3_BOUND,
    PROCEDURALS,
    fade,
    fractal_values,
    noise,
    perlin3,
    permutation,
    procedural_values,
    turbulence_values,
)

# The ranges proven in the module docstring: |N| <= G sqrt(d) / 2 for gradients of length G in d dimensions.
BOUND2 = 1.0 * math.sqrt(2) / 2
BOUND3 = math.sqrt(2) * math.sqrt(3) / 2
BOUNDS = {2: BOUND2, 3: BOUND3}
LENGTHS = {2: 1.0, 3: math.sqrt(2)}


def reference_noise(x, y, z, p):
    """Perlin's ImprovedNoise (2002) in Python floats, written as the sum over the cell's 8 corners."""
    def fade5(t):
        return t * t * t * (t * (t * 6 - 15) + 10)

    def grad(hash, x, y, z):  # the reference's bit trick: h < 8 picks x, ...; bits 0 and 1 the signs
        h = hash & 15
        a = x if h < 8 else y
        b = y if h < 4 else (x if h in (12, 14) else z)
        return (a if h & 1 == 0 else -a) + (b if h & 2 == 0 else -b)

    X, Y, Z = (math.floor(c) & 255 for c in (x, y, z))
    fx, fy, fz = x - math.floor(x), y - math.floor(y), z - math.floor(z)
    u, v, w = fade5(fx), fade5(fy), fade5(fz)
    total = 0.0
    for dx in (0, 1):
        for dy in (0, 1):
            for dz in (0, 1):
                weight = (u if dx else 1 - u) * (v if dy else 1 - v) * (w if dz else 1 - w)
                hash = p[p[p[X + dx] + Y + dy] + Z + dz]
                total += weight * grad(hash, fx - dx, fy - dy, fz - dz)
    return total


def test_01_the_seed_0_table_is_perlins_and_every_table_is_a_permutation_twice():
    table = permutation(0)
    assert table.dtype == np.int64 and table.shape == (512,)
    assert table[:6].tolist() == [151, 160, 137, 91, 90, 15] and table[253:256].tolist() == [61, 156, 180]
    for seed in (0, 1, 7, 12345):
        table = permutation(seed)
        assert sorted(table[:256]) == list(range(256)) and (table[256:] == table[:256]).all()
    np.testing.assert_array_equal(permutation(5)[:256], np.random.default_rng(5).permutation(256))


def test_02_fade_is_the_quintic_6t5_minus_15t4_plus_10t3():
    # hand-computed, exact in binary: fade(1/4) = (6 - 60 + 160) / 1024
    assert [fade(0.0), fade(0.25), fade(0.5), fade(1.0)] == [0.0, 106 / 1024, 0.5, 1.0]
    t = np.linspace(0, 1, 101)
    # the expanded form has terms up to 15: its half-dozen roundings cost at most 6 * 15 * 2^-53 = 1e-14
    np.testing.assert_allclose([fade(s) for s in t], 6 * t**5 - 15 * t**4 + 10 * t**3, rtol=0, atol=1e-14)


def test_03_seed_0_perlin3_is_perlins_reference_noise():
    p = permutation(0).tolist()
    # the value of ImprovedNoise.noise(3.14, 42, 7) quoted with the reference code
    assert perlin3(3.14, 42.0, 7.0, permutation(0)) == pytest.approx(0.13691995878400012, abs=1e-12)
    assert reference_noise(3.14, 42.0, 7.0, p) == pytest.approx(0.13691995878400012, abs=1e-12)
    rng = np.random.default_rng(1)
    points = np.vstack([[[3.14, 42, 7], [-0.5, -300.25, 1000.75], [255.9, 128.5, -128.5], [0.1, 0.2, 0.3]],
                        rng.uniform(-1000, 1000, (60, 3))])
    expected = [reference_noise(*map(float, q), p) for q in points]
    np.testing.assert_allclose(noise(points), expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("dims", [2, 3])
def test_04_noise_is_zero_at_every_lattice_point(dims):
    lattice = np.random.default_rng(dims).integers(-5000, 5000, (2000, dims)).astype(np.float64)
    assert (noise(lattice) == 0.0).all()  # every corner ramp g . (f - c) vanishes at f = c


@pytest.mark.parametrize("dims", [2, 3])
def test_05_sampled_noise_stays_within_the_proven_bound(dims):
    assert (NOISE2_BOUND, NOISE3_BOUND) == pytest.approx((BOUND2, BOUND3), rel=1e-15)
    points = np.random.default_rng(10 + dims).uniform(-1000, 1000, (200_000, dims))
    assert np.abs(noise(points)).max() <= BOUNDS[dims] + 1e-12


def test_06_the_2d_bound_is_reached_at_a_cell_centre_whose_gradients_point_inward():
    # perlin2's corner (i + a, j + b) has the unit gradient at angle 45 (p[p[i + a] + j + b] & 7) degrees;
    # at the centre each corner's ramp is g . (1/2 - a, 1/2 - b) <= 1/sqrt 2, reached by the inward diagonal
    p = permutation(0).tolist()
    inward = {(0, 0): 1, (1, 0): 3, (1, 1): 5, (0, 1): 7}  # 45, 135, 225 and 315 degrees
    cells = [(i, j) for i in range(256) for j in range(256)
             if all(p[p[i + a] + j + b] & 7 == h for (a, b), h in inward.items())]
    assert cells, "seed 0 has ~16 such cells among 65536 (probability 8^-4 each)"
    centres = np.array(cells, np.float64) + 0.5
    np.testing.assert_allclose(noise(centres), BOUND2, rtol=0, atol=1e-15)


@pytest.mark.parametrize("dims", [2, 3])
def test_07_fractal_and_turbulence_are_the_octave_sums_within_their_bounds(dims):
    octaves = 5
    points = np.random.default_rng(20 + dims).uniform(-300, 300, (100_000, dims))
    octave_values = [noise(points * 2.0**i) for i in range(octaves)]  # 2^i p is exact: the same noise bits
    fractal, turb = fractal_values(points, octaves), turbulence_values(points, octaves)
    # partial sums stay below 2 * 1.23, so each of the 5 additions rounds by at most an ulp of 2.45 (4.4e-16)
    atol = octaves * 4.5e-16
    np.testing.assert_allclose(fractal, sum(2.0**-i * n for i, n in enumerate(octave_values)), rtol=0, atol=atol)
    np.testing.assert_allclose(turb, sum(2.0**-i * abs(n) for i, n in enumerate(octave_values)), rtol=0, atol=atol)
    bound = BOUNDS[dims] * sum(2.0**-i for i in range(octaves))
    assert np.abs(fractal).max() <= bound and 0.0 <= turb.min() and turb.max() <= bound


@pytest.mark.parametrize("dims", [2, 3])
def test_08_every_texture_stays_in_0_1_at_negative_small_and_large_coordinates(dims):
    rng = np.random.default_rng(30 + dims)
    points = np.vstack([rng.uniform(-2, 2, (20_000, dims)), rng.uniform(-1e3, 1e3, (20_000, dims)),
                        rng.uniform(-1e9, 1e9, (20_000, dims)), -rng.uniform(0, 1e-12, (1000, dims))])
    for kind in PROCEDURALS:
        t = procedural_values(kind, points, scale=(4.0, 7.0), frequency=3.7, octaves=4, seed=3)
        assert np.isfinite(t).all() and t.min() >= 0.0 and t.max() <= 1.0, kind
        if kind == "wood":
            assert t.max() < 1.0  # a fractional part
        if kind == "checker":
            assert set(np.unique(t)) == {0.0, 1.0}


@pytest.mark.parametrize("dims", [2, 3])
def test_09_marble_wood_perlin_and_turbulence_are_their_documented_formulas(dims):
    f, octaves = 2.5, 3
    points = np.random.default_rng(40 + dims).uniform(-3, 3, (5000, dims))
    fractal, turb = fractal_values(f * points, octaves), turbulence_values(f * points, octaves)
    bound = BOUNDS[dims] * (2 - 2.0 ** (1 - octaves))

    def values(kind):
        return procedural_values(kind, points, frequency=f, octaves=octaves)

    np.testing.assert_allclose(values("perlin"), 0.5 + 0.5 * fractal / bound, rtol=0, atol=1e-14)
    np.testing.assert_allclose(values("turbulence"), turb / bound, rtol=0, atol=1e-14)
    # marble: k = 2 stripe periods per unit of turbulence; the same operations, so only the sines may differ (by ulps)
    marble = 0.5 + 0.5 * np.sin(2 * np.pi * (f * points[:, 0] + 2.0 * turb))
    np.testing.assert_allclose(values("marble"), marble, rtol=0, atol=1e-12)
    # wood: r from the v axis (sqrt(x^2 + z^2) in 3-D, |u - 1/2| in 2-D), k = 1/2 ring per unit of noise
    r = np.hypot(points[:, 0], points[:, 2]) if dims == 3 else np.abs(points[:, 0] - 0.5)
    rings = f * r + 0.5 * fractal
    gap = np.abs(values("wood") - (rings - np.floor(rings)))
    assert np.minimum(gap, 1 - gap).max() < 1e-12  # compared on the circle: frac jumps from 1 to 0


def lipschitz(dims):
    """A proven bound on |grad N|, from N = sum_c w_c D_c with D_c = g_c . (f - c).

    grad N = sum_c (grad w_c) D_c + sum_c w_c g_c.  The second sum is a convex combination of the gradients:
    at most G.  Component i of the first is fade'(f_i) times a convex combination of D(c_i = 1) - D(c_i = 0),
    each |D| <= G |f - c| <= G sqrt(d), and fade' <= fade'(1/2) = 15/8; so that vector is at most
    sqrt(d) * 15/8 * 2 G sqrt(d) long.  L = G (1 + 15 d / 4): 8.5 in 2-D, 17.3 in 3-D.
    """
    return LENGTHS[dims] * (1 + 15 * dims / 4)


@pytest.mark.parametrize("dims", [2, 3])
def test_10_noise_moves_at_most_l_h_for_a_step_h_even_across_cell_and_period_boundaries(dims):
    rng = np.random.default_rng(50 + dims)
    h = 1e-6
    points = rng.uniform(-600, 600, (100_000, dims))
    # half of them straddle a lattice plane (multiples of 256 among them): the step crosses into the next cell
    planes = rng.integers(-600, 600, (50_000, dims)).astype(np.float64)
    planes[:1000, 0] = 256.0 * rng.integers(-2, 3, 1000)
    points[:50_000] = planes + rng.uniform(-h, 0, (50_000, dims))
    d = rng.normal(size=(100_000, dims))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    moved = points + h * d
    length = np.linalg.norm(moved - points, axis=1)  # the step as rounded (the subtraction is exact)
    change = np.abs(noise(moved) - noise(points))
    # + rounding: each value is a few dozen operations on numbers below 2, under 1e-13
    assert (change <= lipschitz(dims) * length + 1e-13).all()


@pytest.mark.parametrize("dims", [2, 3])
def test_11_one_sided_slopes_agree_across_lattice_planes(dims):
    """N is C1 across the planes where cells meet: forward and backward differences agree to M2 h.

    Along axis i, d2N/dx_i^2 = fade''(f_i) (convex combination of D(c_i = 1) - D(c_i = 0))
    + 2 fade'(f_i) (convex combination of g_i(c_i = 1) - g_i(c_i = 0)), as D is linear in x_i; with
    |fade''| <= 10 / sqrt 3, |D| <= G sqrt d, |g_i| <= 1: M2 = 20 G sqrt(d / 3) + 7.5.  Each one-sided
    difference is within M2 h / 2 of the slope of its side (Taylor inside one cell).
    """
    rng = np.random.default_rng(60 + dims)
    h = 1e-4
    m2 = 20 * LENGTHS[dims] * math.sqrt(dims / 3) + 7.5
    points = rng.uniform(-300, 300, (20_000, dims))
    for axis in range(dims):
        on_plane = points.copy()
        on_plane[:, axis] = np.floor(on_plane[:, axis])
        after, before = on_plane.copy(), on_plane.copy()
        after[:, axis] += h
        before[:, axis] -= h
        h_after, h_before = after[:, axis] - on_plane[:, axis], on_plane[:, axis] - before[:, axis]  # as rounded
        centre = noise(on_plane)
        forward, backward = (noise(after) - centre) / h_after, (centre - noise(before)) / h_before
        assert np.abs(forward - backward).max() <= m2 * h + 1e-11  # + rounding: 2 * 1e-13 / h


@pytest.mark.parametrize("dims", [2, 3])
@pytest.mark.parametrize("k", [391, 3_906_250])  # 256 k = 100096 and 10^9
def test_12_noise_has_period_256_even_at_coordinates_of_1e5_and_1e9(dims, k):
    rng = np.random.default_rng(k + dims)
    shifts = [np.eye(dims)[axis] for axis in range(dims)] + [np.ones(dims)]
    for shift in shifts:
        far = rng.uniform(0, 256, (20_000, dims)) + 256.0 * k * shift
        near = far - 256.0 * k * shift  # exact (Sterbenz): near and far share their fractions
        np.testing.assert_allclose(noise(far), noise(near), rtol=0, atol=1e-9)
        np.testing.assert_allclose(turbulence_values(far, 4), turbulence_values(near, 4), rtol=0, atol=1e-9)


@pytest.mark.parametrize("dims", [2, 3])
def test_13_turbulence_near_1e5_is_as_varied_as_near_0(dims):
    # both boxes span one full period, so the two samples draw from one distribution: the relative standard error of
    # a sample std is sqrt((kurtosis - 1) / 4n) < 0.7% for n = 50000 and kurtosis < 10; 5% is over 5 sigma of the gap
    rng = np.random.default_rng(70 + dims)
    near = rng.uniform(0, 256, (50_000, dims))
    far = 1e5 + rng.uniform(0, 256, (50_000, dims))
    std_near, std_far = turbulence_values(near, 4).std(), turbulence_values(far, 4).std()
    assert std_far == pytest.approx(std_near, rel=0.05) and std_near > 0.05


@pytest.mark.parametrize("dims", [2, 3])
def test_14_a_seed_gives_the_same_field_every_time_and_other_seeds_other_fields(dims):
    points = np.random.default_rng(80 + dims).uniform(0, 256, (20_000, dims))
    fields = {seed: noise(points, seed=seed) for seed in (0, 1, 2)}
    for seed, field in fields.items():
        np.testing.assert_array_equal(noise(points, seed=seed), field)
    # independent fields sampled at 20000 far-apart points: sample correlation ~ N(0, 1/20000), sigma 0.007
    for a, b in ((0, 1), (1, 2), (0, 2)):
        assert abs(np.corrcoef(fields[a], fields[b])[0, 1]) < 0.1


@pytest.mark.parametrize("point, expected", [
    # scale (2, 3): t = (floor(2u) + floor(3v)) mod 2
    ((0.1, 0.1), 0.0),            # 0 + 0
    ((0.6, 0.1), 1.0),            # 1 + 0
    ((0.6, 0.4), 0.0),            # 1 + 1
    ((0.5, 0.0), 1.0),            # floor(1.0) = 1: a square's lower edge belongs to it
    ((-0.1, 0.1), 1.0),           # floor(-0.2) = -1 (truncation would give 0)
    ((-0.6, 0.5), 1.0),           # -2 + 1 (truncation: -1 + 1 = 0)
    ((-0.5, 0.0), 1.0),           # floor(-1.0) = -1
    ((-0.1, -0.1), 0.0),          # -1 - 1
    # 3-D, z also scaled by 2: t = (floor(2x) + floor(3y) + floor(2z)) mod 2
    ((0.1, 0.1, 0.1), 0.0),       # 0 + 0 + 0
    ((0.1, 0.1, 0.6), 1.0),       # 0 + 0 + 1
    ((0.1, 0.1, -0.1), 1.0),      # 0 + 0 - 1
    ((-0.1, -0.1, -0.1), 1.0),    # -1 - 1 - 1
    ((0.6, 0.4, 0.6), 1.0),       # 1 + 1 + 1
    ((0.6, 0.4, -0.6), 0.0),      # 1 + 1 - 2
    ((-0.6, 0.1, 0.1), 0.0),      # -2 + 0 + 0 (truncation: -1)
])
def test_15_checker_values_on_a_hand_computed_grid(point, expected):
    assert procedural_values("checker", np.array([point]), scale=(2.0, 3.0))[0] == expected


def test_16_bad_names_octaves_and_shapes_are_value_errors_that_say_what_was_given():
    with pytest.raises(ValueError, match="'marbel'.*checker, perlin, turbulence, marble, wood"):
        procedural_values("marbel", np.zeros((1, 2)))
    with pytest.raises(ValueError, match="octaves must be at least 1, not 0"):
        procedural_values("perlin", np.zeros((1, 2)), octaves=0)
    with pytest.raises(ValueError, match="octaves must be at least 1, not 0"):
        turbulence_values(np.zeros((1, 3)), 0)
    with pytest.raises(ValueError, match=r"\(n, 2\) or \(n, 3\), not \(1, 4\)"):
        noise(np.zeros((1, 4)))

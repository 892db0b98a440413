"""The physically based models: known values, Mitsuba's bsdf.eval value for value, properties, the note's errors."""

import math

import numpy as np
import pytest

from castline.shading import microfacet
from castline.shading.brdf import evaluate
from castline.shading.disney import VARIANTS
from castline.shading.materials import make_material
from castline.shading.models import MODELS

Z = np.array([0.0, 0.0, 1.0])
X = np.array([1.0, 0.0, 0.0])


def direction(theta_deg, phi_deg):
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def f_local(material, light, view):
    """f for directions given in the frame (X, Y, N) = (x, y, z)."""
    light, view = np.atleast_2d(light), np.atleast_2d(view)
    return evaluate(material, light, view, np.broadcast_to(Z, light.shape), np.broadcast_to(X, light.shape))


def random_hemisphere(rng, n):
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v[:, 2] = np.abs(v[:, 2]) + 1e-3  # strictly above (Mitsuba: cos = 0 is "grazing: no value")
    return v / np.linalg.norm(v, axis=1, keepdims=True)


# --- known answers -----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("light, view, roughness, expected", [
    (direction(0, 0), direction(0, 0), 0.5, (0.311944, 0.264197, 0.101859)),
    (direction(30, 0), direction(30, 180), 0.5, (0.328297, 0.280550, 0.118208)),
    (direction(85, 0), direction(85, 0), 1.0, (1.004061, 0.822362, 0.204585)),
])
def test_01_disney_2014_matches_the_spot_values_of_brdf_md(light, view, roughness, expected):
    material = make_material("disney", roughness=roughness)
    np.testing.assert_allclose(f_local(material, light, view)[0], expected, atol=1e-6)  # 6 printed digits


def test_02_lambert_is_albedo_over_pi_and_radiometry_makes_it_the_classic_diffuse_term():
    albedo = np.array([0.2, 0.5, 0.9])
    material = make_material("lambert", albedo=albedo)
    np.testing.assert_allclose(f_local(material, direction(40, 10), direction(20, 200))[0], albedo / np.pi,
                               rtol=1e-15)


# --- Mitsuba, value for value ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def mi():
    """Mitsuba in scalar_rgb (one pair of directions per call), restoring the previous variant after."""
    import mitsuba

    previous = mitsuba.variant()
    mitsuba.set_variant("scalar_rgb")
    yield mitsuba
    if previous:
        mitsuba.set_variant(previous)


def mitsuba_eval(mi, bsdf_dict, light, view):
    """Mitsuba's bsdf.eval (cosine included) for V = si.wi, L = wo in the frame (x, y, z)."""
    bsdf = mi.load_dict(bsdf_dict)
    si = mi.SurfaceInteraction3f()
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.n = mi.Normal3f(0, 0, 1)
    out = []
    for l, v in zip(light, view):
        si.wi = mi.Vector3f(*v)
        out.append(np.array(bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*l))))
    return np.array(out, np.float64)


def assert_float32_close(ours, theirs, rtol=1e-5):
    """Relative agreement at Mitsuba's float32 precision; values far below the pair's largest are absolute."""
    scale = np.maximum(np.abs(theirs), 1e-3 * np.abs(theirs).max(axis=1, keepdims=True))
    worst = (np.abs(ours - theirs) / np.maximum(scale, 1e-30)).max()
    assert worst <= rtol, worst
    return worst


def random_disney(rng):
    values = {name: float(rng.random()) for name in ("metallic", "subsurface", "specular", "specular_tint",
                                                      "roughness", "anisotropic", "sheen", "sheen_tint",
                                                      "clearcoat", "clearcoat_gloss")}
    values["base_color"] = rng.random(3)
    for name in ("metallic", "sheen", "clearcoat", "subsurface", "specular_tint"):
        if rng.random() < 0.25:  # lobes switched off, and exact 0 and 1 values
            values[name] = float(rng.integers(0, 2))
    return values


def test_03_disney_variant_mitsuba_is_mitsubas_principled_value_for_value(mi):
    from castline.reference.materials import bsdf_dict

    rng = np.random.default_rng(7)
    ours, theirs = [], []
    for _ in range(300):
        material = make_material("disney", variant="mitsuba", **random_disney(rng))
        light, view = random_hemisphere(rng, 1), random_hemisphere(rng, 1)
        ours.append(f_local(material, light, view)[0] * light[0, 2])
        theirs.append(mitsuba_eval(mi, bsdf_dict(material)["bsdf"], light, view)[0])
    print(f"principled: worst relative difference {assert_float32_close(np.array(ours), np.array(theirs)):.2e}")


def test_04_ggx_is_roughconductor_and_lambert_is_diffuse_value_for_value(mi):
    from castline.reference.materials import bsdf_dict

    rng = np.random.default_rng(8)
    for model in ("ggx", "lambert"):
        ours, theirs = [], []
        for _ in range(150):
            if model == "ggx":
                material = make_material("ggx", alpha=float(rng.uniform(0.02, 1.0)), eta=rng.uniform(0.1, 2.5, 3),
                                         k=rng.uniform(0.0, 5.0, 3))
            else:
                material = make_material("lambert", albedo=rng.random(3))
            light, view = random_hemisphere(rng, 1), random_hemisphere(rng, 1)
            ours.append(f_local(material, light, view)[0] * light[0, 2])
            theirs.append(mitsuba_eval(mi, bsdf_dict(material)["bsdf"], light, view)[0])
        print(f"{model}: worst relative difference {assert_float32_close(np.array(ours), np.array(theirs)):.2e}")


# --- properties ----------------------------------------------------------------------------------------------------

def every_material():
    """Each model over a grid of parameters that includes 0 and 1 (and huge exponents)."""
    out = []
    for value in (0.0, 0.3, 1.0):
        for variant in VARIANTS:
            out.append(make_material("disney", variant=variant, metallic=value, subsurface=1.0 - value,
                                     specular=value, specular_tint=value, roughness=value, anisotropic=value,
                                     sheen=1.0 - value, sheen_tint=value, clearcoat=1.0, clearcoat_gloss=value))
        out.append(make_material("ggx", alpha=max(value, 1e-4), eta=[0.2, 1.0, 1.5], k=[3.0, 2.0, 0.0]))
        out.append(make_material("lambert", albedo=[value] * 3))
    for exponent in (0.0, 1.0, 32.0, 1e4, 1e6):
        out.append(make_material("phong", exponent=exponent))
        out.append(make_material("blinn_phong", exponent=exponent))
        out.append(make_material("blinn_phong", exponent=exponent, normalization="approx"))
    out.append(make_material("mirror"))
    return out


def hard_directions(rng):
    """Random pairs plus the hard ones: tangent, L = V = N, mirror pairs, L = -V, grazing by 1e-9."""
    light, view = [*random_hemisphere(rng, 64)], [*random_hemisphere(rng, 64)]
    for a, b in [((90, 0), (90, 180)), ((90, 0), (0, 0)), ((0, 0), (0, 0)), ((45, 0), (45, 180)),
                 ((90, 30), (90, 210)), ((89.9999999, 0), (89.9999999, 0)), ((60, 0), (60, 0))]:
        light.append(direction(*a))
        view.append(direction(*b))
    light.append(direction(30, 40))
    view.append(-direction(30, 40))  # L = -V
    return np.array(light), np.array(view)


def test_05_every_model_is_reciprocal_non_negative_and_finite_on_parameter_grids_and_hard_directions():
    rng = np.random.default_rng(9)
    light, view = hard_directions(rng)
    for material in every_material():
        forward, backward = f_local(material, light, view), f_local(material, view, light)
        assert np.isfinite(forward).all(), material
        assert (forward >= 0).all(), material
        # reciprocity to float64 rounding: 1e-12 relative to the larger value
        np.testing.assert_allclose(forward, backward, rtol=1e-12, atol=1e-300, err_msg=str(material))


def hemisphere_integral(function, n_theta=400, n_phi=400):
    """int over the upper hemisphere of function(L) cos(theta_L) dL (Gauss-Legendre in cos theta, uniform phi)."""
    mu, w = np.polynomial.legendre.leggauss(n_theta)
    mu, w = 0.5 * (mu + 1.0), 0.5 * w  # cos theta in (0, 1)
    phi = (np.arange(n_phi) + 0.5) * 2 * np.pi / n_phi
    m, p = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1 - m * m)
    light = np.stack([s * np.cos(p), s * np.sin(p), m], axis=-1).reshape(-1, 3)
    values = function(light).reshape(n_theta, n_phi, -1)
    return np.einsum("t,tpc->c", w, values * m[..., None]) * 2 * np.pi / n_phi


@pytest.mark.parametrize("model, parameters, view, expected, tolerance", [
    ("lambert", dict(albedo=[1.0, 1.0, 1.0]), (0, 0), 1.0, 1e-9),
    ("lambert", dict(albedo=[1.0, 1.0, 1.0]), (70, 0), 1.0, 1e-9),
    ("phong", dict(kd=[0, 0, 0], ks=[1, 1, 1], exponent=10.0), (0, 0), 1.0, 1e-6),
    ("phong", dict(kd=[0, 0, 0], ks=[1, 1, 1], exponent=100.0), (0, 0), 1.0, 1e-4),
    ("blinn_phong", dict(kd=[0, 0, 0], ks=[1, 1, 1], exponent=9.0), (0, 0), 1.0, 1e-6),
    ("blinn_phong", dict(kd=[0, 0, 0], ks=[1, 1, 1], exponent=100.0), (0, 0), 1.0, 1e-4),
])
def test_06_white_furnace_lobes_reflect_exactly_their_albedo(model, parameters, view, expected, tolerance):
    material = make_material(model, **parameters)
    v = direction(*view)
    albedo = hemisphere_integral(lambda light: f_local(material, light, np.broadcast_to(v, light.shape)))
    np.testing.assert_allclose(albedo, expected, atol=tolerance)


def test_07_the_approximate_blinn_phong_constant_overshoots_by_the_documented_amounts():
    ratios = {}
    for n in (1.0, 9.0, 100.0):
        exact, approx = (make_material("blinn_phong", kd=[0, 0, 0], ks=[1, 1, 1], exponent=n, normalization=c)
                         for c in ("exact", "approx"))
        ratios[n] = (f_local(approx, Z, Z) / f_local(exact, Z, Z))[0, 0] - 1.0
    assert abs(ratios[1.0] - 0.024) < 0.001 and abs(ratios[9.0] - 0.075) < 0.001 and abs(ratios[100.0] - 0.018) < 0.001


@pytest.mark.parametrize("alpha", [0.1, 0.4, 1.0])
@pytest.mark.parametrize("theta", [0, 45, 75])
def test_08_a_ggx_conductor_with_fresnel_one_reflects_at_most_everything(alpha, theta):
    material = make_material("ggx", alpha=alpha, eta=[0, 0, 0], k=[1, 1, 1])  # eta = 0, k = 1: F = 1
    v = direction(theta, 0)
    albedo = hemisphere_integral(lambda light: f_local(material, light, np.broadcast_to(v, light.shape)), 800, 400)
    assert albedo.max() <= 1.0 + 1e-3
    if theta == 0:
        # Seen head-on, a facet reflects above the horizon only when tilted less than 45 deg: GGX puts
        # P(tan^2 < 1) = 1 / (1 + alpha^2) of its mass there, and G <= 1 of that returns.
        assert albedo.max() <= 1.0 / (1.0 + alpha**2) + 1e-3
        if alpha <= 0.4:  # smooth enough that masking loses little more (rough GGX loses much: 0.31 at 1)
            assert albedo.min() >= 0.9 / (1.0 + alpha**2)


def weak_furnace(ax, ay, view, n=600):
    """int D(h) G1(V, h) max(V.h, 0) / N.V dh over the hemisphere of h: 1 for a Smith G1 of the same D."""
    def integrand(h):
        d = np.array([microfacet.ggx_d(*row, ax, ay) for row in h])
        vh = h @ view
        g1 = np.array([microfacet.smith_g1(*view, c, ax, ay) for c in vh])
        return (d * g1 * np.maximum(vh, 0) / view[2])[:, None] / h[:, 2:3]  # undo hemisphere_integral's cos
    return hemisphere_integral(integrand, n, n)[0]


@pytest.mark.parametrize("roughness, anisotropic, theta", [(0.5, 0.0, 0), (0.5, 0.0, 70), (0.7, 0.8, 50),
                                                           (0.9, 0.5, 80)])
def test_09_weak_white_furnace_of_the_2014_specular_g(roughness, anisotropic, theta):
    aspect = math.sqrt(1 - 0.9 * anisotropic)
    ax, ay = max(0.001, roughness**2 / aspect), max(0.001, roughness**2 * aspect)
    assert abs(weak_furnace(ax, ay, direction(theta, 30)) - 1.0) < 2e-3


# --- the course note's deviations (BRDF.md items 1-4) -----------------------------------------------------------

def test_10_note_item_1_fd90_with_n_dot_h_kills_the_rough_retro_reflective_rim():
    """Fd90 = 0.5 + 2 r cos^2(angle) at a rough surface seen and lit from 85 deg: with theta_d (L.H = 1) the
    grazing retro-reflection brightens (Fd > 1); with the note's N.H (= cos 85 deg) it darkens."""
    light = view = direction(85, 0)
    fl = fv = float(microfacet.schlick_weight(light[2]))
    h = (light + view) / np.linalg.norm(light + view)

    def fd(cos_angle):
        fd90 = 0.5 + 2 * 1.0 * cos_angle**2
        return (1 + (fd90 - 1) * fl) * (1 + (fd90 - 1) * fv)

    assert fd(light @ h) > 1.5 and fd(h[2]) < 0.5
    # castline's diffuse lobe (specular off) shows the rim: brighter than at normal incidence
    material = make_material("disney", roughness=1.0, specular=0.0, base_color=[1, 1, 1])
    rim, head_on = f_local(material, light, view)[0, 0], f_local(material, Z, Z)[0, 0]
    assert rim > head_on


def test_11_note_item_2_its_g_breaks_the_weak_white_furnace():
    """The note's alpha_G = (1 + r^2) / 2 Smith G against the D of alpha = r^2: the weak furnace is off by far
    more than quadrature error, where SGa's G1 (test_09) gives 1."""
    roughness, view = 0.3, direction(75, 0)
    a = roughness**2
    note_alpha = (1 + roughness**2) / 2

    def integrand(h):
        d = np.array([microfacet.ggx_d(*row, a, a) for row in h])
        vh = h @ view
        g1 = np.array([microfacet.smith_g1(*view, c, note_alpha, note_alpha) for c in vh])
        return (d * g1 * np.maximum(vh, 0) / view[2])[:, None] / h[:, 2:3]

    assert abs(weak_furnace(a, a, view) - 1.0) < 2e-3
    assert abs(hemisphere_integral(integrand, 600, 600)[0] - 1.0) > 0.1


def test_12_note_item_3_a_d_with_the_alphas_mixed_up_does_not_integrate_to_one():
    """int D cos(theta_h) dh = 1 holds for castline's D (and it reduces to GTR2 at ax = ay); putting the alphas
    in the numerators ((H.X ax)^2 + (H.Y ay)^2, the mix-up of the note's D_s) breaks it."""
    ax, ay = 0.6, 0.2

    def d_ours(h):
        return np.array([microfacet.ggx_d(*row, ax, ay) for row in h])[:, None]

    def d_mixed(h):
        t = (h[:, 0] * ax) ** 2 + (h[:, 1] * ay) ** 2 + h[:, 2] ** 2
        return (1 / (np.pi * ax * ay * t * t))[:, None]

    assert abs(hemisphere_integral(d_ours, 800, 800)[0] - 1.0) < 2e-3
    assert abs(hemisphere_integral(d_mixed, 800, 800)[0] - 1.0) > 0.5
    gtr2 = lambda h, a: a * a / (np.pi * (1 + (a * a - 1) * h[2] ** 2) ** 2)  # Burley eq. 8  # noqa: E731
    h = direction(20, 70)
    assert abs(microfacet.ggx_d(*h, 0.3, 0.3) - gtr2(h, 0.3)) < 1e-12 * gtr2(h, 0.3)


def test_13_note_item_4_a_clearcoat_d_of_n_dot_v_is_not_reciprocal():
    """The clearcoat D evaluated at N.V instead of N.H: a glint that follows the camera, and f(L, V) != f(V, L)."""
    light, view = direction(20, 0), direction(70, 180)
    alpha = 0.01

    def coat(l, v, cosine):
        h = (l + v) / np.linalg.norm(l + v)
        return microfacet.gtr1(cosine(h, v), alpha)

    note = lambda h, v: v[2]  # noqa: E731
    right = lambda h, v: h[2]  # noqa: E731
    assert coat(light, view, right) == pytest.approx(coat(view, light, right), rel=1e-12)
    assert abs(coat(light, view, note) / coat(view, light, note) - 1.0) > 0.5
    # castline's clearcoat is reciprocal
    material = make_material("disney", clearcoat=1.0, clearcoat_gloss=0.9)
    np.testing.assert_allclose(f_local(material, light, view), f_local(material, view, light), rtol=1e-12)


def test_14_the_stable_gtr1_keeps_float32_precision_at_clearcoat_gloss_one():
    """1 + (a^2 - 1) NH^2 cancels near NH = 1 in float32; a^2 NH^2 + |N x H|^2 does not."""
    a2 = np.float32(0.001) ** 2
    nh = np.float32(np.cos(np.radians(0.03)))
    sin2 = np.float32(np.sin(np.radians(0.03)) ** 2)
    exact = 1 + (0.001**2 - 1) * np.cos(np.radians(0.03)) ** 2
    naive = np.float32(1) + (a2 - np.float32(1)) * nh * nh
    stable = a2 * nh * nh + sin2
    assert abs(naive / exact - 1) > 0.01 and abs(stable / exact - 1) < 1e-5


@pytest.mark.parametrize("variant", VARIANTS)
def test_15_the_disney_lobes_add_up_to_the_whole(variant):
    rng = np.random.default_rng(10)
    light, view = hard_directions(rng)
    for value in (0.0, 0.4, 1.0):
        material = make_material("disney", variant=variant, metallic=value, sheen=1 - value, clearcoat=0.7,
                                 subsurface=value, roughness=0.6)
        total = sum(f_local_lobe(material, light, view, lobe) for lobe in ("diffuse", "sheen", "specular",
                                                                           "clearcoat"))
        np.testing.assert_allclose(total, f_local(material, light, view), rtol=1e-12, atol=1e-300)


def f_local_lobe(material, light, view, lobe):
    return evaluate(material, light, view, np.broadcast_to(Z, light.shape), np.broadcast_to(X, light.shape),
                    lobe=lobe)


def test_16_every_model_has_the_parts_a_model_needs():
    """Adding a model is one module and one registry entry: each module carries the same parts."""
    for name, module in MODELS.items():
        assert module.NAME == name
        assert callable(module.evaluate) and callable(module.diffuse_albedo) and callable(module.lobes)
        assert "cosine not included" in module.__doc__.lower() or "cosine" in module.evaluate.__doc__.lower()


def test_17_at_metallic_one_the_reference_specular_is_mitsubas_anisotropic_lobe():
    """Both use Schlick of base_color at L.H (eta > 1), the same GGX D, and the 2014 SGa equals Smith's
    G1 G1 / (4 N.L N.V): their metal lobes agree value for value, anisotropy included."""
    rng = np.random.default_rng(11)
    light, view = random_hemisphere(rng, 200), random_hemisphere(rng, 200)
    for anisotropic in (0.0, 0.5, 1.0):
        values = dict(metallic=1.0, roughness=0.45, anisotropic=anisotropic, base_color=[0.9, 0.6, 0.3])
        reference, port = (make_material("disney", variant=v, **values) for v in ("2014", "mitsuba"))
        np.testing.assert_allclose(f_local_lobe(reference, light, view, "specular"),
                                   f_local_lobe(port, light, view, "specular"), rtol=1e-12)


def test_18_tangent_frames_are_right_handed_orthonormal_and_follow_dp_du():
    from castline.shading.frame import face_tangents, orthonormal_basis, tangent_frame
    from castline.world import WorldMesh

    rng = np.random.default_rng(12)
    for n in [*rng.normal(size=(50, 3)), [0, 0, -1.0], [0, 0, 1.0], [1.0, 0, 0]]:
        n = np.asarray(n) / np.linalg.norm(n)
        for frame in (orthonormal_basis(*n), tangent_frame(*n, *rng.normal(size=3)), tangent_frame(*n, 0, 0, 0)):
            x, y = np.array(frame[:3]), np.array(frame[3:])
            np.testing.assert_allclose([x @ x, y @ y, x @ y, x @ n, y @ n], [1, 1, 0, 0, 0], atol=1e-12)
            np.testing.assert_allclose(np.cross(x, y), n, atol=1e-12)
    # one triangle p0 + u a + v b with uvs (0, 0), (1, 0), (0, 1): dp/du = a
    p0, a, b = np.array([0.3, -1.0, 2.0]), np.array([0.5, 0.2, 0.1]), np.array([-0.1, 0.4, 0.3])
    world = WorldMesh(np.array([p0, p0 + a, p0 + b]), np.array([[0, 1, 2]], np.int32), np.zeros((3, 3)),
                      np.zeros((1, 3)), np.zeros(1, np.int32), np.array([0, 1]), np.array([0, 3]),
                      np.array([False]), np.zeros(1, bool), np.array([[0, 0], [1, 0], [0, 1.0]]), np.array([True]))
    np.testing.assert_allclose(face_tangents(world)[0], a, atol=1e-15)

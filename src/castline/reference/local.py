"""castline's local-illumination integrator for Mitsuba: the exact reference of the classic diffuse model.

Mitsuba's ``direct`` integrator picks one emitter per sample, so with several
lights it is noisy at any finite spp.  ``castline_local`` instead sums over
*all* emitters at the first hit::

    L = sum_lights E_l f(wi_l, wo) cos(theta_l) [visible]  +  albedo * La

which for a diffuse BSDF of reflectance Kd and a directional light of
irradiance ``E = pi Le`` is ``Kd Le (N.L)``: the classic diffuse term, exact
at 1 spp.  Shadow rays (``shadows = True``) test each light's direction from
the hit; the classic model has none, so they are off by default.  The
ambient term is ``albedo * La`` with the BSDF's diffuse reflectance as the
albedo, i.e. the classic ``Ka La`` when ``Ka = Kd``.

With an environment (an ``envmap`` emitter) a ray that hits nothing gets the
envmap's radiance, and the envmap is no light of the sum above: it is not
sampled.  A delta BSDF at the hit (``conductor``, ``dielectric``) is sampled
once and the envmap looked up along the sampled direction, weighted by the
sample's weight, with no further tracing: castline's ``lookup`` mode for a
mirror, exact at 1 spp (a conductor's sample is deterministic; a
dielectric's chooses reflection or transmission at random, so glass wants
Mitsuba's ``path``).  Without an environment a miss gets the scene's
background colour and a delta BSDF is black.
"""

REGISTERED = set()
NAME = "castline_local"


def register(mi, variant):
    """Register ``castline_local`` with Mitsuba for ``variant`` (once per variant)."""
    if variant in REGISTERED:
        return
    import drjit as dr

    class LocalIntegrator(mi.SamplingIntegrator):
        def __init__(self, props):
            super().__init__(props)
            self.shadows = bool(props.get("shadows", False))
            self.ambient = props.get("ambient", None) if "ambient" in props else None
            self.background = props.get("background", None) if "background" in props else None

        def sample(self, scene, sampler, ray, medium=None, active=True):
            si = scene.ray_intersect(ray, active)
            hit = active & si.is_valid()
            bsdf = si.bsdf(ray)
            context = mi.BSDFContext()
            radiance = mi.Spectrum(0.0)
            for emitter in scene.emitters():  # every light, none chosen at random
                if emitter.is_environment():
                    continue
                ds, irradiance = emitter.sample_direction(si, sampler.next_2d(hit), hit)
                lit = hit
                if self.shadows:
                    lit = lit & ~scene.ray_test(si.spawn_ray(ds.d), hit)
                radiance += dr.select(lit, irradiance * bsdf.eval(context, si, si.to_local(ds.d), lit), 0.0)
            if self.ambient is not None:
                radiance += dr.select(hit, mi.Spectrum(self.ambient) * bsdf.eval_diffuse_reflectance(si, hit), 0.0)
            environment = scene.environment()
            if environment is not None:
                radiance += self.mirrored(environment, bsdf, context, si, sampler, hit)
                radiance = dr.select(hit, radiance, environment.eval(si, active & ~hit))  # si.wi = -d on a miss
            elif self.background is not None:  # castline's background colour where a ray misses
                radiance = dr.select(hit, radiance, mi.Spectrum(self.background))
            return radiance, hit, []

        def mirrored(self, environment, bsdf, context, si, sampler, hit):
            """weight x env(wo) of one sample of a delta BSDF at the hit; 0 elsewhere.

            A transmitted sample's weight carries the radiance compression 1 / eta^2 of entering the glass,
            which the exit would undo; one interface looked up stands for both (castline's refraction map),
            so it is multiplied back by eta^2 (bs.eta = 1 for a reflection).
            """
            delta = hit & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Delta)
            bs, weight = bsdf.sample(context, si, sampler.next_1d(delta), sampler.next_2d(delta), delta)
            seen = dr.zeros(mi.SurfaceInteraction3f)
            seen.wi = -si.to_world(bs.wo)  # an envmap reads direction -wi
            return dr.select(delta & (bs.pdf > 0.0), weight * dr.square(bs.eta) * environment.eval(seen, delta), 0.0)

    mi.register_integrator(NAME, lambda props: LocalIntegrator(props))
    REGISTERED.add(variant)


def local_integrator(mi, scene, *, shadows=False):
    """The integrator dict of ``castline_local`` for a castline scene (its ambient light and background)."""
    d = {"type": NAME, "shadows": bool(shadows),
         "background": mi.ScalarColor3f(*map(float, scene.render.background))}
    if scene.ambient is not None:
        d["ambient"] = mi.ScalarColor3f(*map(float, scene.ambient))
    return d

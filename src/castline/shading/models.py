"""The shading models and the one dispatch point that evaluates any of them.

Adding a model means adding its module (``NAME``, ``PARAMETERS``, ``lobes``,
numba ``evaluate`` and ``diffuse_albedo``) and one entry here: in ``MODELS``
and in the two dispatch functions below, in the same order.  Model 0 is the
classic model, which is shaded by :mod:`castline.shading.classic` (it is
not a BRDF: no pi, no cosine on its specular term).
"""

from castline._numba import kernel
from castline.shading import blinn_phong, disney, ggx, lambert, mirror, phong

CLASSIC, LAMBERT, PHONG, BLINN_PHONG, GGX, MIRROR, DISNEY = range(7)
MODELS = {"lambert": lambert, "phong": phong, "blinn_phong": blinn_phong, "ggx": ggx, "mirror": mirror,
          "disney": disney}
MODEL_IDS = {"classic": CLASSIC, "lambert": LAMBERT, "phong": PHONG, "blinn_phong": BLINN_PHONG, "ggx": GGX,
             "mirror": MIRROR, "disney": DISNEY}
NAMES = tuple(MODEL_IDS)  # the scene key ``model`` takes these


@kernel
def evaluate(model, p, lx, ly, lz, vx, vy, vz):
    """f(L, V) of model ``model`` with parameter row ``p``, directions in the local frame (both z > 0).

    Cosine not included.  Returns (r, g, b).
    """
    if model == LAMBERT:
        return lambert.evaluate(p, lx, ly, lz, vx, vy, vz)
    if model == PHONG:
        return phong.evaluate(p, lx, ly, lz, vx, vy, vz)
    if model == BLINN_PHONG:
        return blinn_phong.evaluate(p, lx, ly, lz, vx, vy, vz)
    if model == GGX:
        return ggx.evaluate(p, lx, ly, lz, vx, vy, vz)
    if model == DISNEY:
        return disney.evaluate(p, lx, ly, lz, vx, vy, vz)
    return mirror.evaluate(p, lx, ly, lz, vx, vy, vz)


@kernel
def diffuse_albedo(model, p):
    """The colour the ambient light is multiplied by (each model's docstring defines it)."""
    if model == LAMBERT:
        return lambert.diffuse_albedo(p)
    if model == PHONG:
        return phong.diffuse_albedo(p)
    if model == BLINN_PHONG:
        return blinn_phong.diffuse_albedo(p)
    if model == GGX:
        return ggx.diffuse_albedo(p)
    if model == DISNEY:
        return disney.diffuse_albedo(p)
    return mirror.diffuse_albedo(p)

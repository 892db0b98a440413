"""Lambert: f = albedo / pi (cosine not included).

White furnace: the albedo exactly.  Diffuse albedo (for the ambient light): ``albedo``.
"""

from castline._numba import kernel
from castline.shading.microfacet import INV_PI
from castline.shading.parameters import Parameter, columns

NAME = "lambert"
PARAMETERS = (Parameter("albedo", 3, (0.7, 0.7, 0.7)),)
ALBEDO = columns(PARAMETERS)["albedo"]


def lobes(values):
    """(lobe, reason it does not run or None) for the plan."""
    return (("diffuse", None),)


@kernel
def diffuse_albedo(p):
    return p[ALBEDO], p[ALBEDO + 1], p[ALBEDO + 2]


@kernel
def evaluate(p, lx, ly, lz, vx, vy, vz):
    """f(L, V) in the local frame (both above the surface: the caller checks); cosine not included."""
    return p[ALBEDO] * INV_PI, p[ALBEDO + 1] * INV_PI, p[ALBEDO + 2] * INV_PI

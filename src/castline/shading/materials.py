"""Physically based materials: a model, its checked parameters, and their row of the material table."""

from dataclasses import field

import numpy as np

from castline.records import record
from castline.shading import models
from castline.shading.environment_response import NO_RESPONSE, EnvironmentResponse
from castline.shading.parameters import pack
from castline.shading.texture_slots import NO_TEXTURES, MaterialTextures


@record
class PhysicalMaterial:
    """A material of one of :data:`castline.shading.models.MODELS`.

    Attributes
    ----------
    model : str
    values : dict
        Parameter name -> float, (3,) float64 array or choice string, clamped to range.
    shading : {"phong", "gouraud", "flat"}
    eye : {"per_point", "constant"}
    textures : MaterialTextures
    environment : EnvironmentResponse
        Its ``reflect``, ``refract``, ... keys.
    opacity : float
        In [0, 1]; below 1 the surface is blended over what lies behind it (:mod:`castline.transparency`).
    """

    model: str
    values: dict = field(compare=False)
    shading: str = "phong"
    eye: str = "per_point"
    textures: MaterialTextures = NO_TEXTURES
    environment: EnvironmentResponse = NO_RESPONSE
    opacity: float = 1.0

    @property
    def module(self):
        return models.MODELS[self.model]

    @property
    def model_id(self):
        return models.MODEL_IDS[self.model]

    @property
    def row(self):
        """(ROW_WIDTH,) float64 parameters in the model's column layout."""
        return pack(self.module.PARAMETERS, self.values)

    def lobes(self):
        """((lobe, None or the reason it does not run), ...)."""
        return self.module.lobes(self.values)


def make_material(model, shading="phong", eye="per_point", **values):
    """A :class:`PhysicalMaterial` with defaults for the parameters not given (no range checks: tests, tools)."""
    module = models.MODELS[model]
    full = {}
    for p in module.PARAMETERS:
        value = values.pop(p.name, p.default)
        full[p.name] = value if p.choices else (np.asarray(value, np.float64) if p.size == 3 else float(value))
    if values:
        raise TypeError(f"model {model!r} has no parameter(s) {', '.join(values)}")
    return PhysicalMaterial(model, full, shading, eye)

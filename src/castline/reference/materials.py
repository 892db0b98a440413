"""castline materials as Mitsuba BSDFs, and what each translation leaves out.

Every BSDF is wrapped in ``twosided``, as castline shades both sides.

* classic -> ``diffuse`` of Kd (its specular and ambient terms have no counterpart);
* lambert -> ``diffuse``; ggx -> ``roughconductor`` (GGX, alpha, eta, k per
  channel); mirror -> ``conductor`` (no Fresnel: ``material = "none"``) with its
  ``specular_reflectance``;
* disney -> ``principled`` (subsurface is Mitsuba's ``flatness``); only
  ``variant = "mitsuba"`` is value for value the same BRDF;
* phong, blinn_phong: Mitsuba has no normalised Phong; rendered as ``diffuse``
  of kd, and the notes say so.
"""

import numpy as np

DISNEY_TO_PRINCIPLED = {"metallic": "metallic", "specular": "specular", "specular_tint": "spec_tint",
                        "roughness": "roughness", "anisotropic": "anisotropic", "sheen": "sheen",
                        "sheen_tint": "sheen_tint", "clearcoat": "clearcoat", "clearcoat_gloss": "clearcoat_gloss",
                        "subsurface": "flatness"}


def _rgb(value):
    return {"type": "rgb", "value": [float(v) for v in value]}


def bsdf_dict(material):
    """The Mitsuba BSDF dict of a castline material."""
    model = material.model
    if model == "classic":
        inner = {"type": "diffuse", "reflectance": _rgb(material.kd)}
    else:
        v = material.values
        if model == "lambert":
            inner = {"type": "diffuse", "reflectance": _rgb(v["albedo"])}
        elif model in ("phong", "blinn_phong"):
            inner = {"type": "diffuse", "reflectance": _rgb(v["kd"])}
        elif model == "ggx":
            inner = {"type": "roughconductor", "distribution": "ggx", "alpha": float(v["alpha"]),
                     "eta": _rgb(v["eta"]), "k": _rgb(v["k"])}
        elif model == "mirror":
            inner = {"type": "conductor", "material": "none", "specular_reflectance": _rgb(v["specular_reflectance"])}
        elif model == "disney":
            inner = {"type": "principled", "base_color": _rgb(v["base_color"])}
            inner.update({theirs: float(v[ours]) for ours, theirs in DISNEY_TO_PRINCIPLED.items()})
        else:
            raise ValueError(f"no Mitsuba translation for model {model!r}")
    return {"type": "twosided", "bsdf": inner}


def material_notes(name, material, scene, integrator):
    """What the reference of this material leaves out or approximates, one sentence each."""
    if material.model == "classic":
        return _classic_notes(name, material, scene, integrator)
    notes, v, where = [], material.values, f"materials.{name}"
    if material.shading == "flat":
        notes.append(f"{where}.shading 'flat': castline shades each face once at its centroid, Mitsuba each point")
    elif material.shading == "gouraud" and material.model != "lambert":
        notes.append(f"{where}.shading 'gouraud': castline evaluates at the vertices and blends, Mitsuba each point")
    if material.eye == "constant":
        notes.append(f"{where}.eye 'constant': the constant eye vector has no counterpart")
    if material.model in ("phong", "blinn_phong") and np.any(v["ks"] > 0):
        notes.append(f"{where}: normalised {material.model.replace('_', '-')} has no Mitsuba plugin: "
                     "the reference is its diffuse kd only")
    if material.model == "disney" and v["variant"] != "mitsuba":
        notes.append(f"{where}.variant {v['variant']!r}: Mitsuba's principled differs from the reference Disney "
                     "(exact dielectric Fresnel, Rec.709 tints, clearcoat without 1/(4 N.L N.V)); "
                     "variant 'mitsuba' is value for value Mitsuba's")
    if material.model == "disney" and v["anisotropic"] > 0:
        notes.append(f"{where}.anisotropic: tangent frames may differ (castline: uv dp/du or the normal's "
                     "orthonormal basis; Mitsuba: its mesh's own)")
    if scene.ambient is not None and integrator == "local" and material.model != "lambert":
        notes.append(f"{where}: the reference's ambient term is Mitsuba's eval_diffuse_reflectance (base_color "
                     "for principled, pi f(V, N) otherwise), castline's is the diffuse albedo of the README")
    if scene.ambient is not None and integrator != "local":
        notes.append(f"{where}: the ambient term is not in the reference")
    return notes


def _classic_notes(name, material, scene, integrator):
    notes, where = [], f"materials.{name}"
    if material.shading == "flat" and (material.ks > 0).any():  # diffuse N.L is constant on a face
        notes.append(f"{where}.shading 'flat': castline shades each face once at its centroid "
                     "(specular included), Mitsuba each point")
    if material.eye == "constant" and (material.ks > 0).any():
        notes.append(f"{where}.eye 'constant': the classic constant eye vector has no counterpart")
    if (material.ks > 0).any():
        notes.append(f"{where}.ks: the classic specular term is not in the reference (diffuse Kd only)")
    if scene.ambient is not None and (material.ka > 0).any() and integrator != "local":
        notes.append(f"{where}.ka: the ambient term Ka La is not in the reference")
    if scene.ambient is not None and integrator == "local" and not np.array_equal(material.ka, material.kd):
        notes.append(f"{where}.ka: the reference's ambient term is Kd La (albedo x ambient), "
                     f"castline's Ka La with Ka = {material.ka.tolist()} != Kd = {material.kd.tolist()}")
    return notes

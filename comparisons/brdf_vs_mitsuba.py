"""castline's BRDFs against Mitsuba 3's ``bsdf.eval``, per model and per Disney lobe.

For random parameter sets and direction pairs above the surface, prints the
maximum and RMS relative difference |castline - Mitsuba| / |Mitsuba| (over
values above 1e-4, where a relative difference means something) of

* Disney ``2014`` (the reference) and ``mitsuba`` (the port) against
  ``principled``, lobe by lobe: diffuse (with retro-reflection and
  subsurface), sheen, specular, clearcoat, and the whole BRDF;
* ``ggx`` against ``roughconductor`` and ``lambert`` against ``diffuse``.

Mitsuba's lobes come from differences of whole evaluations: sheen = f(sheen)
- f(sheen = 0) with specular and clearcoat off; specular = f - f(specular =
0); clearcoat = f - f(clearcoat = 0).  Mitsuba runs in scalar_rgb (float32).
Run: ``python comparisons/brdf_vs_mitsuba.py [--pairs 400] [--seed 1] [--json FILE]``.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from castline.reference.materials import bsdf_dict
from castline.shading.brdf import evaluate
from castline.shading.materials import make_material

Z, X = np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]])
FLOOR = 1e-4  # values below this are left out of the relative differences


def mitsuba_eval(mi, d, light, view):
    """bsdf.eval (cosine included) of the BSDF dict ``d``, V = si.wi, L = wo, frame (x, y, z)."""
    bsdf = mi.load_dict(d)
    si = mi.SurfaceInteraction3f()
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.n = mi.Normal3f(0, 0, 1)
    si.wi = mi.Vector3f(*view)
    return np.array(bsdf.eval(mi.BSDFContext(), si, mi.Vector3f(*light)), np.float64)


def ours(material, light, view, lobe=None):
    """castline's f * cos(theta_L), comparable with bsdf.eval."""
    return evaluate(material, light[None], view[None], Z, X, lobe=lobe)[0] * light[2]


def hemisphere(rng):
    v = rng.normal(size=3)
    v /= np.linalg.norm(v)
    v[2] = abs(v[2]) + 1e-3
    return v / np.linalg.norm(v)


def random_disney(rng):
    names = ("metallic", "subsurface", "specular", "specular_tint", "roughness", "anisotropic", "sheen",
             "sheen_tint", "clearcoat", "clearcoat_gloss")
    values = {n: float(rng.random()) for n in names}
    values["base_color"] = rng.random(3)
    return values


def principled(values, **changes):
    """Mitsuba's principled dict of the Disney values with some changed."""
    d = bsdf_dict(make_material("disney", **{**values, **changes}))["bsdf"]
    return d


def disney_rows(mi, rng, pairs):
    """(lobe, variant) -> list of (ours, theirs) rgb pairs."""
    rows = {}
    for _ in range(pairs):
        values, light, view = random_disney(rng), hemisphere(rng), hemisphere(rng)
        off = dict(sheen=0.0, clearcoat=0.0)
        theirs = {
            "diffuse": mitsuba_eval(mi, principled(values, specular=0.0, **off), light, view),
            "sheen": mitsuba_eval(mi, principled(values, specular=0.0, clearcoat=0.0), light, view)
            - mitsuba_eval(mi, principled(values, specular=0.0, **off), light, view),
            "specular": mitsuba_eval(mi, principled(values, **off), light, view)
            - mitsuba_eval(mi, principled(values, specular=0.0, **off), light, view),
            "clearcoat": mitsuba_eval(mi, principled(values), light, view)
            - mitsuba_eval(mi, principled(values, clearcoat=0.0), light, view),
            "whole BRDF": mitsuba_eval(mi, principled(values), light, view),
        }
        for variant in ("2014", "mitsuba"):
            material = make_material("disney", variant=variant, **values)
            for lobe, reference in theirs.items():
                mine = ours(material, light, view, None if lobe == "whole BRDF" else lobe)
                rows.setdefault((f"disney {variant}", lobe), []).append((mine, reference))
    return rows


def other_rows(mi, rng, pairs):
    rows = {}
    for _ in range(pairs):
        light, view = hemisphere(rng), hemisphere(rng)
        ggx = make_material("ggx", alpha=float(rng.uniform(0.02, 1.0)), eta=rng.uniform(0.1, 2.5, 3),
                            k=rng.uniform(0.0, 5.0, 3))
        lambert = make_material("lambert", albedo=rng.random(3))
        for name, material in (("ggx (roughconductor)", ggx), ("lambert (diffuse)", lambert)):
            rows.setdefault((name, "whole BRDF"), []).append(
                (ours(material, light, view), mitsuba_eval(mi, bsdf_dict(material)["bsdf"], light, view)))
    return rows


def summary(pairs):
    mine, theirs = (np.array([p[i] for p in pairs]).ravel() for i in (0, 1))
    keep = np.abs(theirs) > FLOOR
    relative = np.abs(mine[keep] - theirs[keep]) / np.abs(theirs[keep])
    return {"values": int(keep.sum()), "max": float(relative.max()), "rms": float(np.sqrt(np.mean(relative**2)))}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=400, help="random (parameters, directions) per model")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json", type=Path, help="also write the table as JSON")
    args = parser.parse_args(argv)
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(args.seed)
    rows = {**disney_rows(mi, rng, args.pairs), **other_rows(mi, rng, args.pairs)}
    table = [{"model": model, "lobe": lobe, **summary(pairs)} for (model, lobe), pairs in rows.items()]
    print(f"castline against Mitsuba {mi.__version__} scalar_rgb bsdf.eval: {args.pairs} random parameter sets "
          f"and direction pairs per row, relative difference over values > {FLOOR:g}\n")
    print("| model | lobe | values | max relative | RMS relative |")
    print("|---|---|---|---|---|")
    for row in table:
        print(f"| {row['model']} | {row['lobe']} | {row['values']} | {row['max']:.3g} | {row['rms']:.3g} |")
    if args.json:
        args.json.write_text(json.dumps(table, indent=2))
        print(f"\n{args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

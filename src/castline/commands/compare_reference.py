"""``castline compare``: ray caster, rasterizer and Mitsuba on one scene, every pair measured.

Timings leave out the first render's one-time costs (a warm-up on a tiny
frame first: libraries and caches loaded) and the world/BVH build, which are
reported on their own lines.
"""

import csv
import json
import time
from dataclasses import field
from itertools import combinations

from castline.gzpixel import QUANTIZATION_COLUMNS, quantization_errors
from castline.metrics import METRICS, image_metrics, share_text
from castline.records import record
from castline.render import Prepared, render, warm_up

RENDERERS = ("raycast", "scanline", "mitsuba")
STEPS = 6  # the steps compare_with_reference tells its progress


@record(frozen=False)
class ReferenceComparison:
    """Three renders of one scene and the metrics of every pair.

    Attributes
    ----------
    images : dict of str -> (h, w, 3) float32
    seconds : dict of str -> float
        Render time per renderer (Mitsuba's includes Dr.Jit's compilation, 0 when cached).
    pairs : list of dict
        ``{"a": name, "b": name, **metrics}`` for each pair, with ``quantization_8bit`` and
        ``quantization_12bit``: the RMSE of image ``a`` quantized (its 8-bit file under the scene's
        ``quantization``, GzRender's 12 bits) against itself in float.
    variant, integrator : str
    reference_cached : bool
    notes : list of str
        What the Mitsuba translation leaves out or approximates.
    setup : dict of str -> float
        Seconds spent before the timed renders (compilation, world and BVH).
    """

    images: dict
    seconds: dict
    pairs: list
    variant: str
    integrator: str
    reference_cached: bool
    notes: list = field(default_factory=list)
    setup: dict = field(default_factory=dict)


def compare_with_reference(scene, *, integrator="local", use_cache=True, progress=None):
    """Render ``scene`` with both pipelines and Mitsuba and measure every pair.

    ``progress(text)``, where given, is told each step as it starts (:data:`STEPS` of them).
    """
    from castline.reference.cache import mitsuba_reference
    from castline.reference.mitsuba import clamping_notes, translation_notes

    def step(text):
        if progress:
            progress(text)

    step("warming up (libraries and caches)")
    setup = {"warm-up (libraries and caches)": warm_up(scene, ("raycast", "scanline"))}
    step("building the world and BVH")
    start = time.perf_counter()
    prepared = Prepared(scene)
    prepared.embree  # noqa: B018 -- build the BVH here, outside the timed render
    prepared.triangles  # noqa: B018 -- and the vertex stage's inputs
    setup["world, BVH and vertex stage"] = time.perf_counter() - start
    images, seconds = {}, {}
    for name, label in (("raycast", "the ray caster"), ("scanline", "the rasterizer")):
        step(f"rendering with {label}")
        result = render(scene, pipeline=name, prepared=prepared)
        images[name], seconds[name] = result.image, sum(result.timings.values())
    step(f"the Mitsuba reference ({integrator}, from the cache or rendered)")
    reference = mitsuba_reference(scene, prepared.world, integrator=integrator, use_cache=use_cache)
    images["mitsuba"], seconds["mitsuba"] = reference.image, reference.seconds
    step("measuring every pair")
    pairs = [{"a": a, "b": b, **image_metrics(images[a], images[b]),
              **quantization_errors(images[a], scene.render.quantization)} for a, b in combinations(RENDERERS, 2)]
    notes = translation_notes(scene, integrator) + clamping_notes(scene, reference.image)
    return ReferenceComparison(images, seconds, pairs, reference.variant, integrator, reference.cached, notes, setup)


def markdown_table(comparison):
    """The pair table as Markdown."""
    height, width = next(iter(comparison.images.values())).shape[:2]
    pixels = height * width
    lines = ["| pair | RMSE | PSNR (dB) | max abs | pixels > 1/255 | FLIP | quantization_8bit | quantization_12bit |",
             "|---|---|---|---|---|---|---|---|"]
    for pair in comparison.pairs:
        flip = "n/a (flip-evaluator not installed)" if pair["flip"] is None else f"{pair['flip']:.4f}"
        lines.append(f"| {pair['a']} vs {pair['b']} | {pair['rmse']:.3g} | {pair['psnr']:.2f} | "
                     f"{pair['max_abs']:.3g} | {share_text(pair['over_1_255'], pixels)} | {flip} | "
                     f"{pair['quantization_8bit']:.3g} | {pair['quantization_12bit']:.3g} |")
    lines += [f"non-finite: {pair['nonfinite']} pixel{'' if pair['nonfinite'] == 1 else 's'} of {pair['a']} or "
              f"{pair['b']} (left out of the pair's statistics, green on the sheet)"
              for pair in comparison.pairs if pair["nonfinite"]]
    return "\n".join(lines)


def write_tables(comparison, json_path, csv_path, *, scene_name):
    """The pair metrics, timings, variant and notes as JSON, and the pairs as CSV."""
    record = {"scene": scene_name, "variant": comparison.variant, "integrator": comparison.integrator,
              "reference_cached": comparison.reference_cached, "seconds": comparison.seconds,
              "setup_seconds": comparison.setup, "not_in_reference": comparison.notes, "pairs": comparison.pairs}
    json_path.write_text(json.dumps(record, indent=2, allow_nan=True) + "\n")
    with open(csv_path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=["a", "b", *METRICS, *QUANTIZATION_COLUMNS])
        writer.writeheader()
        writer.writerows(comparison.pairs)

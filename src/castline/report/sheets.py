"""Comparison sheets: the two pipelines' images side by side with their difference."""

import numpy as np

from castline.report.panels import categories, heat, picture, write_sheet


def pyplot():
    """matplotlib's pyplot on the file-only Agg backend (no display needed), for plots."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


CAUSE_COLOURS = {"fill rule": (0.12, 0.47, 0.71), "snapping": (0.17, 0.63, 0.17), "float32": (1.0, 0.5, 0.05),
                 "depth tie": (0.58, 0.4, 0.74), "painter order": (0.55, 0.34, 0.29),
                 "unexplained": (0.84, 0.15, 0.16)}
"""Display colour of each cause of castline.commands.compare.CAUSES on the visibility panel."""


def methods_line(scene):
    """What ran: the object-order pipeline's hidden-surface method and the environment mode."""
    return (f"hidden surfaces: ray caster nearest hit, rasterizer {scene.render.visibility}; "
            f"environment: {scene.render.environment}")


def cause_panel(comparison):
    """The visibility panel: each pixel coloured by the cause of its differing samples, with a legend.

    A pixel whose samples differ for several causes shows the last in
    :data:`castline.commands.compare.CAUSES` (``unexplained`` over all).
    """
    from castline.commands.compare import CAUSES

    k, height, width = comparison.raycast.samples.shape
    labels = np.full(height * width, -1, np.int64)
    np.maximum.at(labels, comparison.differing_index % (height * width), comparison.cause_of.astype(np.int64))
    counts = comparison.causes
    legend = [(CAUSE_COLOURS[name], f"{name}: {counts[name]} sample{'' if counts[name] == 1 else 's'}")
              for name in CAUSES if counts[name]] or [((1.0, 1.0, 1.0), "no sample differs")]
    return categories(labels.reshape(height, width), [CAUSE_COLOURS[name] for name in CAUSES],
                      f"visibility differs: {comparison.differing_samples} samples,\n"
                      f"{comparison.unexplained_samples} unexplained", legend)


def comparison_panels(comparison):
    """The sheet's panels: ray cast | rasterized | |difference| heat map | visibility by cause."""
    ray, ras = comparison.raycast, comparison.raster
    panels = []
    for result, name in ((ray, "ray cast"), (ras, "rasterized")):
        stage, seconds = next(item for item in result.timings.items() if item[0].startswith("visibility"))
        panels.append(picture(result.image, f"{name}\n{seconds * 1e3:.0f} ms {stage}"))
    largest = comparison.max_difference  # the largest channel difference: the map shows each pixel's largest
    panels.append(heat(comparison.largest_difference, 0.0, largest, "magma",
                       f"|difference| (largest channel)\nmax abs {largest:.3g}"))
    panels.append(cause_panel(comparison))
    return panels


def comparison_sheet(path, comparison, *, title, scene=None):
    """Write a PNG sheet: ray cast | rasterized | difference heat map | visibility disagreements by cause.

    Parameters
    ----------
    path : str or Path
    comparison : castline.commands.compare.Comparison
    title : str
    scene : castline.scene.Scene, optional
        Names the hidden-surface method and environment mode that ran under the title.
    """
    ran = f"\n{methods_line(scene)}" if scene is not None else ""
    write_sheet(path, [comparison_panels(comparison)],
                title=f"{title}{ran}\ntimes exclude the warm-up ({comparison.warm_up_seconds:.2f} s before the renders: "
                      "the scene set up, the libraries loaded)")


def signed_difference(a, b):
    """(h, w): per pixel, the channel of ``b - a`` (both (h, w, 3)) largest in magnitude, with its sign."""
    difference = np.asarray(b, np.float64) - np.asarray(a, np.float64)
    largest = np.nan_to_num(np.abs(difference), nan=np.inf).argmax(axis=2)
    return np.take_along_axis(difference, largest[..., None], axis=2)[..., 0]


def signed_panel(a, b, title):
    """A heat map of ``b - a``: red where b is brighter, blue where darker, green where not finite.

    Each pixel shows its channel of largest |difference|, so the colour bar
    runs from -max to +max of the *max abs* statistic (the largest channel
    difference of any pixel), which ``title`` should name.
    """
    signed = signed_difference(a, b)
    finite = np.isfinite(signed)
    limit = max(float(np.abs(signed[finite]).max()) if finite.any() else 0.0, 1e-12)
    return heat(signed, -limit, limit, "diverging", title)


def reference_panels(comparison):
    """The reference sheet's rows: the three images, then the signed difference of every pair."""
    labels = {"raycast": "ray cast", "scanline": "rasterized", "mitsuba": f"Mitsuba ({comparison.integrator})"}
    images = []
    for name, image in comparison.images.items():
        seconds = comparison.seconds[name]
        timing = "from cache" if name == "mitsuba" and comparison.reference_cached else f"{seconds * 1e3:.0f} ms"
        images.append(picture(image, f"{labels[name]}, {timing}"))
    pairs = []
    for pair in comparison.pairs:
        green = f", {pair['nonfinite']} non-finite (green)" if pair.get("nonfinite") else ""
        pairs.append(signed_panel(comparison.images[pair["a"]], comparison.images[pair["b"]],
                                  f"{labels[pair['b']]} - {labels[pair['a']]}\n"
                                  f"RMSE {pair['rmse']:.3g}, max abs {pair['max_abs']:.3g}{green}"))
    return [images, pairs]


def reference_sheet(path, comparison, *, title, scene=None):
    """Write a PNG sheet: the three images, then the signed difference of every pair with a colour bar.

    Parameters
    ----------
    path : str or Path
    comparison : castline.commands.compare_reference.ReferenceComparison
    title : str
        Scene, resolution, spp; the variant and integrator are added.
    scene : castline.scene.Scene, optional
        Names the hidden-surface method and environment mode that ran under the title.
    """
    ran = f"\n{methods_line(scene)}" if scene is not None else ""
    write_sheet(path, reference_panels(comparison),
                title=f"{title}; Mitsuba {comparison.variant}{ran}\n"
                      "times exclude the warm-up and the BVH build")


def validation_sheet(path, validation, *, title):
    """Write a PNG: their image | castline's | theirs - castline | what remains after the diagnosed mistakes.

    Parameters
    ----------
    path : str or Path
    validation : castline.commands.validate.Validation
    title : str
        The diagnoses (or the closest candidate) and the non-finite count are added.
    """
    m, nonfinite = validation.metrics, len(validation.nonfinite)
    green = f", {nonfinite} non-finite (green)" if nonfinite else ""
    panels = [picture(validation.theirs, "their image"), picture(validation.castline, "castline"),
              signed_panel(validation.castline, validation.theirs,
                           f"theirs - castline\nRMSE {m['rmse']:.3g}, max abs {m['max_abs']:.3g}{green}")]
    if validation.diagnoses:
        found = " + ".join(d.name for d in validation.diagnoses)
        r = validation.remaining
        panels.append(signed_panel(validation.corrected, validation.theirs,
                                   f"remaining: theirs - castline with {found}\n"
                                   f"RMSE {r['rmse']:.3g}, max abs {r['max_abs']:.3g}"))
    elif validation.closest is not None:
        found = f"no diagnosis (closest: {validation.closest.name})"
    else:
        found = "no diagnosis"
    write_sheet(path, [panels], title=f"{title}\n{found}")

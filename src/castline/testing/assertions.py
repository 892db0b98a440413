"""The three assertions of :mod:`castline.testing`: pipelines agree, an image matches, Mitsuba matches.

Each states its bounds as keywords, raises ``AssertionError`` naming every bound
that failed, with the numbers, and writes a sheet (:mod:`castline.testing.record`).
"""

from pathlib import Path

import numpy as np

from castline.testing.inputs import as_image, as_scene
from castline.testing.record import conclude

SHOWN = 5  # differing samples or pixels listed by position in a message


def assert_pipelines_agree(scene, *, max_unexplained=0, atol=1e-6):
    """Both pipelines on ``scene``: at most ``max_unexplained`` unexplained samples, equal pixels elsewhere.

    Parameters
    ----------
    scene : str, Path or Scene
        A scene file, a shipped scene's name, or a loaded scene.
    max_unexplained : int
        Samples whose visibility may differ for no named cause (fill rule,
        snapping, float32, depth tie: docs/pipelines.md).
    atol : float
        Largest difference allowed in a channel of a pixel where visibility
        agrees: every sample the pixel's filter reaches sees the same surface
        in both pipelines, so both shade it with the same code.

    Raises
    ------
    AssertionError
        Naming the causes of the differing samples, the first unexplained
        ones and the worst pixel, and where the sheet was written.
    """
    from castline.commands.compare import CAUSES, compare_pipelines
    from castline.report.sheets import comparison_sheet

    scene = as_scene(scene)
    comparison = compare_pipelines(scene)
    k, height, width = comparison.raycast.samples.shape
    problems = []
    unexplained = comparison.differing_index[comparison.cause_of == CAUSES.index("unexplained")]
    if len(unexplained) > max_unexplained:
        where = ", ".join(_sample_text(i, width, height) for i in unexplained[:SHOWN])
        problems.append(f"{len(unexplained)} samples differ in visibility for no named cause (at most "
                        f"{max_unexplained} allowed), first at {where}")
    agreeing = ~_pixels_reached(comparison.differing_index, (k, height, width), scene.render.reconstruction.reach)
    difference = np.where(agreeing, comparison.largest_difference, 0.0)
    over = difference > atol
    if over.any():
        row, col = np.unravel_index(np.argmax(difference), difference.shape)
        problems.append(f"{int(over.sum())} pixels where visibility agrees differ by more than atol={atol:g}, "
                        f"the largest by {difference[row, col]:.4g} at (row {row}, col {col})")
    if problems:
        problems.append(f"causes: {comparison.summary()}")
    conclude("agree", scene, str(scene.source), problems,
             lambda path: comparison_sheet(path, comparison, title=f"{scene.source}: both pipelines", scene=scene))


def _sample_text(index, width, height):
    """``(row r, col c, sample k)`` of a flat sample index ordered (k, row, col)."""
    k, rest = divmod(int(index), width * height)
    row, col = divmod(rest, width)
    return f"(row {row}, col {col}, sample {k})"


def _pixels_reached(index, shape, reach):
    """(height, width) bool: pixels whose filter reaches a sample of ``index`` (``reach`` pixels around it)."""
    k, height, width = shape
    hit = np.zeros(k * height * width, bool)
    hit[index] = True
    pixels = hit.reshape(k, height, width).any(axis=0)
    if reach:
        from scipy.ndimage import binary_dilation

        pixels = binary_dilation(pixels, np.ones((2 * reach + 1, 2 * reach + 1), bool))
    return pixels


def assert_image_matches(image, scene, *, pipeline="scanline", min_psnr=40.0, max_share=0.001):
    """Someone else's render of ``scene`` against castline's: both bounds must hold.

    Parameters
    ----------
    image : str, Path or array
        An image file (PNG, EXR, ...) or an (h, w), (h, w, c) array of linear
        values in [0, 1] (grey is broadcast, alpha dropped).
    scene : str, Path or Scene
    pipeline : {"scanline", "raycast"}
        castline's render to compare with.
    min_psnr : float
        Smallest PSNR allowed, in dB for a peak of 1.
    max_share : float
        Largest share of pixels allowed to differ in some channel by more than 1/255.

    Raises
    ------
    AssertionError
        When a bound fails, the image's size differs, or a pixel is not
        finite (always a failure); the message carries ``castline validate``'s
        diagnoses of the convention mistakes that explain the difference.
    """
    from castline.commands.validate import report_lines, validate
    from castline.metrics import image_metrics, share_text
    from castline.render import render
    from castline.report.sheets import validation_sheet

    scene = as_scene(scene)
    theirs = as_image(image)
    name = str(image) if isinstance(image, (str, Path)) else "the image"
    label = f"{name} against castline's {pipeline} render of {scene.source}"
    size = (scene.camera.height, scene.camera.width)
    if theirs.shape[:2] != size:
        raise AssertionError(f"{label}: the image is {theirs.shape[1]}x{theirs.shape[0]} pixels, the scene "
                             f"renders {size[1]}x{size[0]}")
    problems = []
    finite = np.isfinite(theirs).all(axis=2)
    if not finite.all():
        rows, cols = np.nonzero(~finite)
        where = ", ".join(f"(row {r}, col {c})" for r, c in zip(rows[:SHOWN], cols[:SHOWN]))
        count = int((~finite).sum())
        problems.append(f"{count} pixel{' is' if count == 1 else 's are'} not finite, first at {where}")
    metrics = image_metrics(render(scene, pipeline=pipeline).image, theirs)  # over the finite pixels
    pixels = size[0] * size[1]
    if metrics["psnr"] < min_psnr:
        problems.append(f"PSNR {metrics['psnr']:.2f} dB is below min_psnr={min_psnr:g} (RMSE {metrics['rmse']:.4g})")
    if metrics["over_1_255"] > max_share:
        problems.append(f"{share_text(metrics['over_1_255'], pixels)} of the pixels differ by more than 1/255, "
                        f"more than max_share={max_share:g}")
    validation = None
    if problems:  # validate's findings, diagnoses and what remains (its first line, the metrics, is above)
        validation = validate(scene, theirs, pipeline=pipeline)
        problems += report_lines(validation, name, scene, pipeline)[1:]

    def sheet(path):
        result = validation or validate(scene, theirs, pipeline=pipeline)
        validation_sheet(path, result, title=label)

    conclude("image", scene, label, problems, sheet)


def assert_matches_reference(scene, *, integrator="local", max_rmse=1e-3):
    """Both pipelines against Mitsuba 3's render of ``scene``: RMSE at most ``max_rmse`` for each.

    Parameters
    ----------
    scene : str, Path or Scene
    integrator : {"local", "direct", "path"}
        castline's exact local integrator or Mitsuba's own (``castline compare --integrator``).
    max_rmse : float

    Raises
    ------
    AssertionError
        Naming each pipeline's RMSE over the bound and every "not in the
        reference" note of the translation (what Mitsuba renders differently).
    """
    from castline.commands.compare_reference import compare_with_reference
    from castline.report.sheets import reference_sheet

    scene = as_scene(scene)
    comparison = compare_with_reference(scene, integrator=integrator)
    problems = [f"{pair['a']} against Mitsuba ({integrator}, {comparison.variant}): RMSE {pair['rmse']:.4g} "
                f"exceeds max_rmse={max_rmse:g}"
                for pair in comparison.pairs if pair["b"] == "mitsuba" and not pair["rmse"] <= max_rmse]
    if problems:
        problems += [f"not in the reference: {note}" for note in comparison.notes] or [
            "the translation notes nothing that Mitsuba renders differently"]
    title = f"{scene.source}: Mitsuba {integrator}"
    conclude("reference", scene, str(scene.source), problems,
             lambda path: reference_sheet(path, comparison, title=title, scene=scene))

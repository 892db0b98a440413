"""``castline validate``: compare someone else's render with castline's and name the convention mistakes.

Each diagnosis is tested, not guessed: castline renders the scene again *with*
the suspected mistake (or transforms its own image the way the mistake would,
see :mod:`castline.commands.mistakes`), and a mistake is diagnosed when that
removes most of the difference, even where other, legitimate differences
remain (as they always do between two renderers).  "Most" is judged by robust
measures, not RMSE alone (a few very different pixels dominate an RMSE): a
mistake is diagnosed when it lowers the RMSE, does not raise the share of
pixels over 1/255, and at least halves (:data:`EXPLAINS`) the share over
1/255, the median error or the RMSE.  Mistakes combine: once one is found,
the others are tried on top of it (a shift and a gamma at once), up to
:data:`MAX_MISTAKES`.  What remains after the corrections is measured and
drawn; when nothing explains the difference, the closest candidate is named
with its numbers.

A pixel with a NaN or infinite channel is a finding of its own: counted,
named, drawn green on the heat maps, left out of the statistics, and never a
match.  Exit status of the command (:attr:`Validation.status`): 0 when every
pixel matches castline's to half an 8-bit step, 1 when one differs.
"""

import numpy as np

from castline.commands.mistakes import catalogue
from castline.errors import CastlineError
from castline.metrics import HALF_STEP, ONE_STEP, finite_mask, image_metrics, share_text
from castline.records import record
from castline.render import render, set_up

EXPLAINS = 0.5  # a mistake must at least halve one robust measure of the difference
MAX_MISTAKES = 3  # mistakes combined in one diagnosis at most
LISTED = 10  # non-finite pixels named one by one, at most


@record
class Measures:
    """How much two images differ, over the pixels where theirs is finite.

    Attributes
    ----------
    rmse : float
        Root mean squared difference over every channel.
    share : float
        Share of the finite pixels whose largest channel difference exceeds 1/255.
    median : float
        Median over the finite pixels of the largest channel difference.
    max_abs : float
        Largest channel difference.
    """

    rmse: float
    share: float
    median: float
    max_abs: float

    @classmethod
    def of(cls, image, theirs, finite):
        """The measures of ``theirs - image`` (both (h, w, 3)) over the pixels where ``finite`` (h, w) holds."""
        difference = (theirs - image)[finite]
        if not difference.size:
            return cls(0.0, 0.0, 0.0, 0.0)
        largest = np.abs(difference).max(axis=1)
        return cls(float(np.sqrt(np.mean(difference ** 2))), float(np.mean(largest > ONE_STEP)),
                   float(np.median(largest)), float(largest.max()))

    def text(self, pixels):
        """``"RMSE 0.01, pixels over 1/255 0.45%, median 0"`` for an image of ``pixels`` pixels."""
        return (f"RMSE {self.rmse:.4g}, pixels over 1/255 {share_text(self.share, pixels)}, "
                f"median error {self.median:.3g}")


def explains(before, after):
    """Whether a correction that turns the measures ``before`` into ``after`` removes most of the difference."""
    if after.rmse >= before.rmse or after.share > before.share:
        return False
    return ((before.share > 0 and after.share <= EXPLAINS * before.share) or after.rmse <= EXPLAINS * before.rmse
            or (before.median > HALF_STEP and after.median <= EXPLAINS * before.median))


def remaining_part(before, after):
    """The ranking of corrections: the sum of what is left of each measure (smaller is better)."""
    def left(a, b):
        return a / b if b > 0 else 1.0
    return left(after.share, before.share) + left(after.rmse, before.rmse) + left(after.median, before.median)


@record
class Diagnosis:
    """A convention mistake and what correcting it does to the difference.

    Attributes
    ----------
    name : str
        What it is, in the words a user searches for ("half-pixel shift", ...).
    detail : str
    before, after : Measures
        Their image against castline's (with the mistakes found before this one), and with this one too.
    """

    name: str
    detail: str
    before: Measures
    after: Measures

    def evidence(self, pixels):
        """One line: the mistake, and the measures before and after correcting it, in an image of ``pixels``."""
        return (f"{self.name}: {self.detail} (RMSE {self.before.rmse:.4g} -> {self.after.rmse:.4g}, pixels over "
                f"1/255 {share_text(self.before.share, pixels)} -> {share_text(self.after.share, pixels)}, "
                f"median error {self.before.median:.3g} -> {self.after.median:.3g})")


@record(frozen=False)
class Validation:
    """The result of validating one image against castline's render of the same scene.

    Attributes
    ----------
    metrics : dict
        :func:`castline.metrics.image_metrics` of theirs against castline's render.
    diagnoses : list of Diagnosis
        The mistakes found, in the order they were found (each on top of the ones before).
    castline, theirs : (h, w, 3) float64 arrays
    corrected : (h, w, 3) float64 array
        castline's render with the diagnosed mistakes (``castline`` when there are none).
    remaining : dict
        :func:`castline.metrics.image_metrics` of theirs against ``corrected``.
    closest : Diagnosis or None
        When nothing was diagnosed in a differing image: the candidate that came closest.
    differs : bool
        Some finite pixel differs by more than half an 8-bit step, or some pixel is not finite.
    """

    metrics: dict
    diagnoses: list
    castline: np.ndarray
    theirs: np.ndarray
    corrected: np.ndarray
    remaining: dict
    closest: Diagnosis = None
    differs: bool = False

    @property
    def status(self):
        """The command's exit status: 0 when the image matches, 1 when it differs."""
        return 1 if self.differs else 0

    @property
    def nonfinite(self):
        """``[(x, y, "NaN" | "+inf" | "-inf"), ...]``: their pixels with a non-finite channel, row by row."""
        found = []
        for y, x in np.argwhere(~finite_mask(self.theirs)):
            values = self.theirs[y, x]
            kind = "NaN" if np.isnan(values).any() else ("+inf" if (values == np.inf).any() else "-inf")
            found.append((int(x), int(y), kind))
        return found


def validate(scene, theirs, *, pipeline="scanline", progress=None, renders=None):
    """Compare ``theirs`` (h, w, 3) with castline's render of ``scene`` and diagnose convention mistakes.

    Parameters
    ----------
    scene : castline.scene.Scene
    theirs : (h, w, 3) array
        The image to validate, at the scene's size; NaN and inf are allowed (and found).
    pipeline : {"scanline", "raycast"}
    progress : callable(str) or None
        Told what is rendered next ("castline's render", "with y flipped", ...).
    renders : dict, optional
        Shared by the validations of many images of one scene (batch validation), so each of castline's
        renders, correct or mistaken, is made once for all of them.

    Returns
    -------
    Validation
    """
    theirs = np.asarray(theirs, np.float64)
    prepared, _ = set_up(scene, (pipeline,))
    finite = finite_mask(theirs)
    renders = {} if renders is None else renders

    def draw(hypothesis):  # the prepared world serves every mistake that keeps the camera
        changes = tuple(m for m in hypothesis if m.scene_change)
        key = (pipeline, tuple((m.family, m.name, m.detail) for m in changes))  # a mistake is its words and numbers
        if key not in renders:
            variant = scene
            for mistake in changes:
                variant = mistake.scene_change(variant)
            if progress:
                progress("with " + " + ".join(m.name for m in changes) if changes else "castline's render")
            shared = None if any(m.moves_camera for m in changes) else prepared
            renders[key] = as_stored(render(variant, pipeline=pipeline, prepared=shared).image,
                                     scene).astype(np.float64)
        image = renders[key]
        for mistake in hypothesis:
            if mistake.image_change:
                image = mistake.image_change(image)
        return image

    ours = draw([])
    metrics = image_metrics(ours, theirs)
    hypothesis, diagnoses, closest = [], [], None
    base = Measures.of(ours, theirs, finite)
    candidates = catalogue(scene, pipeline)
    while base.max_abs > HALF_STEP and len(hypothesis) < MAX_MISTAKES:
        taken = {m.family for m in hypothesis}
        trials = [(m, Measures.of(draw(hypothesis + [m]), theirs, finite)) for m in candidates if m.family not in taken]
        found = [(m, after) for m, after in trials if explains(base, after)]
        if not found:
            changed = [(m, after) for m, after in trials if after != base]  # a mistake that changes nothing is no candidate
            if not hypothesis and changed:
                mistake, after = min(changed, key=lambda trial: remaining_part(base, trial[1]))
                closest = Diagnosis(mistake.name, mistake.detail, base, after)
            break
        mistake, after = min(found, key=lambda trial: remaining_part(base, trial[1]))
        diagnoses.append(Diagnosis(mistake.name, mistake.detail, base, after))
        hypothesis.append(mistake)
        base = after
    corrected = draw(hypothesis)
    differs = metrics["max_abs"] > HALF_STEP or metrics["nonfinite"] > 0
    return Validation(metrics, diagnoses, ours, theirs, corrected, image_metrics(corrected, theirs), closest, differs)


def as_stored(image, scene):
    """castline's ``image`` as the scene's files hold it: under ``quantization = "gz"`` GzRender's 8 bits."""
    if scene.render.quantization != "gz":
        return image
    from castline.gzpixel import to_8bit

    return to_8bit(image, "gz") / np.float32(255.0)


def read_theirs(path, scene):
    """Read the image to validate as (h, w, 3) float64, and say what was converted to get there.

    Integer codes are divided by their maximum (no transfer curve), grey
    feeds all three channels and alpha is dropped.

    Returns
    -------
    pixels : (h, w, 3) float64 array
    conversions : list of str
        One phrase per conversion ("8-bit codes divided by 255", "alpha dropped").

    Raises
    ------
    CastlineError
        When the file is missing or unreadable, or its size is not the scene's (naming both sizes).
    """
    from pathlib import Path

    from castline.film import colour_channels, open_image, read_image

    path = Path(path)
    if not path.is_file():
        raise CastlineError(f"{path}: image file not found")
    pixels = read_image(path)
    height, width = scene.camera.height, scene.camera.width
    if pixels.shape[:2] != (height, width):
        raise CastlineError(f"{path}: the image is {pixels.shape[1]}x{pixels.shape[0]} pixels, the scene "
                            f"renders {width}x{height} ({scene.source}: camera.width, camera.height)")
    stored = str(open_image(path).spec().format)
    return colour_channels(pixels).astype(np.float64), what_was_converted(stored, pixels.shape[2])


def what_was_converted(stored, channels):
    """What reading an image stored as ``stored`` (OpenImageIO's type name) with ``channels`` channels converts."""
    bits = {"uint8": 8, "uint16": 16, "uint32": 32}.get(stored)
    done = [f"{bits}-bit codes divided by {2 ** bits - 1} (no transfer curve)"] if bits else []
    if stored == "half":
        done.append("half floats widened to float")
    done += {1: ["grey copied to R, G and B"], 2: ["grey copied to R, G and B", "alpha dropped"],
             3: [], 4: ["alpha dropped"]}.get(channels, [f"channels 4 to {channels} dropped"])
    return done


def report_lines(result, image_path, scene, pipeline, conversions=()):
    """The lines ``castline validate`` prints for ``result``: metrics, findings, diagnoses, what remains.

    ``conversions``: what reading the image converted (:func:`read_theirs`).
    """
    height, width = result.theirs.shape[:2]
    pixels = width * height
    m = result.metrics
    flip = "n/a" if m["flip"] is None else f"{m['flip']:.4f}"
    lines = []
    if conversions:
        lines.append(f"{image_path}: read as RGB: {', '.join(conversions)}")
    lines.append(f"{image_path} against castline's {pipeline} render of {scene.source}: RMSE {m['rmse']:.4g}, "
                 f"PSNR {m['psnr']:.2f} dB, max abs {m['max_abs']:.4g}, pixels over 1/255 "
                 f"{share_text(m['over_1_255'], pixels)}, FLIP {flip}")
    nonfinite = result.nonfinite
    if nonfinite:
        named = ", ".join(f"({x}, {y}) {kind}" for x, y, kind in nonfinite[:LISTED])
        more = f", and {len(nonfinite) - LISTED} more" if len(nonfinite) > LISTED else ""
        count = f"{len(nonfinite)} pixel{'' if len(nonfinite) == 1 else 's'}"
        lines.append(f"non-finite: {count} of their image (x, y): {named}{more}; left out of the statistics, "
                     "green on the heat map")
    for diagnosis in result.diagnoses:
        lines.append(f"diagnosis: {diagnosis.evidence(pixels)}")
    if result.diagnoses:
        r = result.remaining
        lines.append(f"remaining after correcting {' + '.join(d.name for d in result.diagnoses)}: "
                     f"{result.diagnoses[-1].after.text(pixels)}, max abs {r['max_abs']:.4g}")
    elif result.closest is not None:
        c = result.closest
        lines.append(f"no convention mistake explains the difference; closest: {c.name}: {c.detail} "
                     f"(RMSE {c.before.rmse:.4g} -> {c.after.rmse:.4g}, pixels over 1/255 "
                     f"{share_text(c.before.share, pixels)} -> {share_text(c.after.share, pixels)})")
    elif result.differs:
        lines.append("their image differs only where it is not finite")
    else:
        lines.append("no defect: every pixel matches castline's to half an 8-bit step")
    return lines

"""``castline sweep``: error against run time for every renderer over its quality settings.

castline's two pipelines run over sample patterns, filters and sample counts
(in a scene with image textures: over the texture filters instead, with
jittered samples and the box filter); Mitsuba's ``direct`` and ``path`` over
sample counts.  Each setting is timed
(median of repeats, after an untimed warm-up, so compilation is left out)
and its error measured against a converged reference: Mitsuba ``path`` at
a high sample count, cached on disk like every reference.  Each setting is one
task of a study (:mod:`castline.commands.sweep_study`).
"""

import time
from dataclasses import replace

import numpy as np

from castline.errors import CastlineError
from castline.metrics import image_metrics
from castline.records import record
from castline.render import render, warm_up
from castline.shading.texture_slots import FILTERS as TEXTURE_FILTERS
from castline.shading.texture_slots import ImageTexture

COLUMNS = ("renderer", "pattern", "filter", "texture", "spp", "seconds", "rmse", "flip", "nonfinite")


@record
class SweepPlan:
    """What a sweep runs: castline spp, Mitsuba spp, reference spp, repeats and the image size."""

    castline_spp: tuple = (1, 4, 16, 64)
    mitsuba_spp: tuple = (1, 4, 16, 64, 256, 1024)
    reference_spp: int = 4096
    repeats: int = 3
    size: tuple = None  # (width, height); None keeps the scene's


FULL = SweepPlan()
PIPELINES, PATTERNS, FILTERS = ("raycast", "scanline"), ("grid", "jitter"), ("box", "tent")
INTEGRATORS = ("direct", "path")
QUICK = SweepPlan(castline_spp=(1, 4, 16), mitsuba_spp=(1, 4, 16), reference_spp=256, repeats=1, size=(64, 48))


def image_textures(scene):
    """Whether an object's material has an image colour texture (the sweep then varies texture filters)."""
    return any(isinstance(scene.materials[o.material].textures.color, ImageTexture) for o in scene.objects)


def castline_settings(scene):
    """(pattern, reconstruction filter, texture filter or "-") of every castline family of the sweep."""
    if image_textures(scene):
        return [("jitter", "box", name) for name in TEXTURE_FILTERS]
    return [(pattern, name, "-") for pattern in PATTERNS for name in FILTERS]


def with_texture_filter(scene, name):
    """The scene with every image colour texture's filter set to ``name`` (``"-"``: unchanged)."""
    if name == "-":
        return scene
    materials = {}
    for key, material in scene.materials.items():
        t = material.textures
        if isinstance(t.color, ImageTexture):
            material = replace(material, textures=replace(t, color=replace(t.color, filter=name)))
        materials[key] = material
    return replace(scene, materials=materials)


def _median_seconds(run, repeats):
    """The median seconds of ``repeats`` calls of ``run`` after one untimed call (warm: nothing compiles or
    loads inside the timings), and the last call's result."""
    run()
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return float(np.median(times)), result


def _castline_scene(scene, pattern, spp, reconstruction):
    """The scene with another pattern, sample count and filter (validated like the file's)."""
    from castline.filters import make_filter
    from castline.sampling import make_pattern

    p = make_pattern("centre" if spp == 1 and pattern == "grid" else pattern, spp, seed=scene.render.seed)
    f = make_filter(reconstruction, None, p)
    return replace(scene, render=replace(scene.render, pattern=p, reconstruction=f))


def measure_setting(scene, prepared, setting):
    """Time one setting (median of ``setting.repeats`` after an untimed warm-up) in this process.

    Parameters
    ----------
    scene : Scene
    prepared : castline.render.Prepared
        Of ``scene``; its BVH and textures are built before the timings.
    setting
        With ``renderer``, ``pattern``, ``filter``, ``texture``, ``spp``, ``repeats`` and ``variant`` (the
        reference's Mitsuba variant: a Mitsuba setting rendered by another is an error, never a mixed row).

    Returns
    -------
    seconds : float
    image : (h, w, 3) float32
    """
    from castline.reference.mitsuba import build_mitsuba_scene, load_mitsuba, render_mitsuba
    from castline.threads import thread_count

    if setting.renderer in PIPELINES:
        textured = with_texture_filter(scene, setting.texture)
        warm_up(textured, (setting.renderer,))  # each texture filter compiles its own lookups
        prepared.textures(textured)
        prepared.embree  # noqa: B018 -- the BVH is built once, outside the timings
        variant = _castline_scene(textured, setting.pattern, setting.spp, setting.filter)
        seconds, result = _median_seconds(
            lambda: render(variant, pipeline=setting.renderer, prepared=prepared), setting.repeats)
        return seconds, result.image
    mi, mitsuba_variant = load_mitsuba()
    if mitsuba_variant != setting.variant:
        raise CastlineError(f"this worker renders with Mitsuba {mitsuba_variant}, the reference was rendered with "
                            f"{setting.variant}: its row would mix variants")
    import drjit

    drjit.set_thread_count(thread_count())
    integrator = setting.renderer.removeprefix("mitsuba-")
    mi_scene = build_mitsuba_scene(mi, scene, prepared.world, integrator={"type": integrator})
    seconds, image = _median_seconds(  # its untimed first call is where Dr.Jit compiles
        lambda: render_mitsuba(mi, scene, prepared.world, mi_scene=mi_scene, spp=setting.spp), setting.repeats)
    return seconds, image[..., :3]


def row(setting, seconds, image, reference):
    """The row of :data:`COLUMNS` of a setting timed at ``seconds`` whose image is ``image``."""
    metrics = image_metrics(reference, image)
    return {"renderer": setting.renderer, "pattern": setting.pattern, "filter": setting.filter,
            "texture": setting.texture, "spp": setting.spp, "seconds": seconds, "rmse": metrics["rmse"],
            "flip": metrics["flip"], "nonfinite": metrics["nonfinite"]}


def pareto_front(rows):
    """Rows no other row beats in both seconds and RMSE, fastest first; none with a non-finite pixel."""
    ordered = sorted((r for r in rows if not r["nonfinite"]), key=lambda r: (r["seconds"], r["rmse"]))
    front, best = [], np.inf
    for row in ordered:
        if row["rmse"] < best:
            front.append(row)
            best = row["rmse"]
    return front


def time_to_reach(rows, renderer, rmse):
    """Seconds of the fastest setting of ``renderer`` whose RMSE is at most ``rmse`` (None if none is).

    A setting with a non-finite pixel reaches nothing.
    """
    good = [r["seconds"] for r in rows if r["renderer"] == renderer and r["rmse"] <= rmse and not r["nonfinite"]]
    return min(good) if good else None


def write_markdown(rows, path, *, title):
    """The machines, the table, the Pareto front and the crossing times, as Markdown.

    ``rows`` are a study's (:data:`castline.commands.sweep_study.COLUMNS`): with host, cpu, threads and variant.
    """
    machines = sorted({f"{r['host']} ({r['cpu']}, {r['threads']} threads, reference {r['variant']})" for r in rows})
    lines = [f"# {title}", "", f"Timed on {'; '.join(machines)}"
             + (": rows of different machines or variants are not comparable." if len(machines) > 1 else "."), "",
             "| renderer | pattern | filter | texture filter | spp | seconds | RMSE | FLIP | non-finite pixels |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        flip = "n/a" if r["flip"] is None else f"{r['flip']:.4f}"
        lines.append(f"| {r['renderer']} | {r['pattern']} | {r['filter']} | {r['texture']} | {r['spp']} | "
                     f"{r['seconds']:.4f} | {r['rmse']:.4g} | {flip} | {r['nonfinite']} |")
    lines += ["", "Pareto front (no other setting is both faster and more accurate):", ""]
    lines += [f"- {family(r)} {r['spp']} spp: {r['seconds']:.4f} s, RMSE {r['rmse']:.4g}" for r in pareto_front(rows)]
    lines += ["", *crossing_lines(rows)]
    path.write_text("\n".join(lines) + "\n")


def family(row):
    """A setting family's name: the renderer, and for castline its pattern, filter and texture filter."""
    if row["renderer"].startswith("mitsuba"):
        return row["renderer"]
    texture = "" if row["texture"] == "-" else f" {row['texture']} textures"
    return f"{row['renderer']} {row['pattern']} {row['filter']}{texture}"


def texture_lines(rows):
    """Per texture filter: the rasterizer's error and time at 1 spp, and the spp bilinear needs to match it."""
    lines = []
    single = {r["texture"]: r for r in rows if r["renderer"] == "scanline" and r["spp"] == 1 and r["texture"] != "-"}
    for name, r in single.items():
        bilinear = sorted((b for b in rows if b["renderer"] == "scanline" and b["texture"] == "bilinear"
                           and b["rmse"] <= r["rmse"]), key=lambda b: b["spp"])
        reach = (f"bilinear needs {bilinear[0]['spp']} spp ({bilinear[0]['seconds']:.4f} s) for it" if bilinear
                 else "bilinear reaches it at none of the sample counts")
        lines.append(f"- {name} textures, 1 spp: RMSE {r['rmse']:.4g} in {r['seconds']:.4f} s; {reach}")
    return lines


def crossing_lines(rows):
    """How long Mitsuba needs for the rasterizer's 16-spp error, and the reverse; texture filters compared."""
    lines = []
    castline = [r for r in rows if r["renderer"] == "scanline"]
    first = castline[0] if castline else None
    textured = first is not None and first["texture"] != "-"
    raster = [r for r in castline if r["spp"] == 16 and r["pattern"] == first["pattern"] and r["filter"] == "box"
              and r["texture"] == ("anisotropic" if textured else "-")]
    if raster:
        target = raster[0]["rmse"]
        for integrator in ("mitsuba-direct", "mitsuba-path"):
            seconds = time_to_reach(rows, integrator, target)
            lines.append(f"- {integrator} reaches the rasterizer's 16-spp RMSE {target:.4g}"
                         + (" (anisotropic textures) " if textured else " ")
                         + (f"in {seconds:.4f} s" if seconds is not None else "at none of its sample counts")
                         + f" (the rasterizer: {raster[0]['seconds']:.4f} s)")
    for integrator in ("mitsuba-direct", "mitsuba-path"):
        mitsuba = [r for r in rows if r["renderer"] == integrator and r["spp"] == 16]
        if mitsuba:
            seconds = time_to_reach(rows, "scanline", mitsuba[0]["rmse"])
            lines.append(f"- the rasterizer reaches {integrator}'s 16-spp RMSE {mitsuba[0]['rmse']:.4g} "
                         + (f"in {seconds:.4f} s" if seconds is not None else "at none of its settings")
                         + f" ({integrator}: {mitsuba[0]['seconds']:.4f} s)")
    return lines + texture_lines(rows)


def plot(rows, path, *, title):
    """Log-log RMSE against seconds, one line per renderer setting family, Pareto front marked."""
    from castline.report.sheets import pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 6), constrained_layout=True)
    families = {}
    for r in rows:
        families.setdefault(family(r), []).append(r)
    # one colour per setting (pattern, filter, texture filter) or Mitsuba integrator; line style per pipeline
    settings = sorted({label.split(" ", 1)[-1] for label in families})
    colors = {setting: plt.get_cmap("tab20")(k % 20) for k, setting in enumerate(settings)}
    styles = {"raycast": "o-", "scanline": "s:"}
    for label, members in families.items():
        members = sorted(members, key=lambda r: r["spp"])
        renderer = members[0]["renderer"]
        ax.loglog([r["seconds"] for r in members], [max(r["rmse"], 1e-12) for r in members],
                  styles.get(renderer, "^-"), ms=3, color=colors[label.split(" ", 1)[-1]], label=label)
        for r in members:  # each point labelled with its samples per pixel
            ax.annotate(str(r["spp"]), (r["seconds"], max(r["rmse"], 1e-12)), xytext=(2, 2),
                        textcoords="offset points", fontsize=7, color=colors[label.split(" ", 1)[-1]])
    front = pareto_front(rows)
    ax.loglog([r["seconds"] for r in front], [max(r["rmse"], 1e-12) for r in front], "k--", lw=1.5,
              label="Pareto front")
    ax.set_xlabel("seconds per frame (median, compilation excluded)")
    ax.set_ylabel("RMSE against the converged Mitsuba path reference")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
    fig.savefig(path, dpi=90)
    plt.close(fig)


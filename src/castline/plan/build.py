"""The render plan: which stages a scene needs, which it leaves out, and why.

``render`` consults the plan; a stage the plan leaves out is not called at all.
"""

from functools import cached_property

from castline.film import FRAME_BUFFER_FORMATS
from castline.records import record
from castline.shading import classic
from castline.shading.shader import is_anisotropic
from castline.plan.environment import environment_lobes, environment_stages
from castline.plan.stage import Stage
from castline.plan.textures import texture_stages


@record
class MaterialLobes:
    """The lobes one material runs, and why the others do not."""

    name: str
    model: str
    runs: tuple
    skips: tuple  # (lobe, reason) pairs
    used: bool


@record
class Plan:
    """Stages in execution order, the lobes of each material, and the frame-buffer formats of the view."""

    stages: tuple
    width: int
    height: int
    samples_per_pixel: int
    materials: tuple = ()

    def lobes(self, material):
        """The :class:`MaterialLobes` of the material named ``material``."""
        return next(m for m in self.materials if m.name == material)

    @cached_property
    def _running(self):
        """The names of the stages that run (a render asks :meth:`runs` a dozen times)."""
        return frozenset(stage.name for stage in self.stages if stage.runs)

    def runs(self, name):
        """Whether the stage ``name`` runs (False for a stage the plan leaves out or does not know)."""
        return name in self._running

    def format(self):
        """Human-readable plan, as ``castline plan`` prints it."""
        lines = ["stages:"]
        width = max(len(s.name) for s in self.stages)
        for stage in self.stages:
            mark = "run " if stage.runs else "skip"
            lines.append(f"  [{mark}] {stage.name:<{width}}  {stage.why}")
        if self.materials:
            lines.append("materials (lobes run; lobes left out, and why):")
        for m in self.materials:
            skipped = "; ".join(f"{lobe} ({why})" for lobe, why in m.skips)
            lines.append(f"  {m.name} ({m.model}{'' if m.used else ', no object uses it'}): "
                         f"runs {', '.join(m.runs) or 'nothing'}" + (f"; leaves out {skipped}" if skipped else ""))
        lines.append(f"frame buffer: {self.width} x {self.height} pixels, "
                     f"{self.samples_per_pixel} sample(s) per pixel")
        for fmt in FRAME_BUFFER_FORMATS:
            size = fmt.buffer_bytes(self.width, self.height)
            lines.append(f"  {fmt.name:<7} {fmt.description:<50} {fmt.bytes_per_pixel():>2} B/pixel "
                         f"{size:>12,} B ({size / 2**20:.2f} MiB)")
        return "\n".join(lines)


PIPELINE_STAGES = {
    "raycast": ("raycast",),
    "scanline": ("rasterize",),
    "both": ("raycast", "rasterize", "difference"),
}


def build_plan(scene):
    """Decide the stages of a render of ``scene``.

    Returns
    -------
    Plan
    """
    render = scene.render
    pattern = render.pattern
    used = {o.material for o in scene.objects}
    modes = {scene.materials[o.material].shading for o in scene.objects}
    model_names = sorted({_model_label(scene.materials[name]) for name in used})
    anisotropic = [name for name in sorted(used) if is_anisotropic(scene.materials[name])]
    mapped = [name for name in sorted(used) if name not in anisotropic and scene.materials[name].shading == "phong"
              and (scene.materials[name].textures.bump or scene.materials[name].textures.normal_map)]
    closed = [o.name for o in scene.objects if o.closed]
    wanted = PIPELINE_STAGES[render.pipeline]
    raster_kind = "scan-line" if render.raster == "scanline" else "LEE"
    shading = render.wireframe != "only"
    transparent = sorted(name for name in used if scene.materials[name].opacity < 1.0)
    rasterizes = "rasterize" in wanted
    textures = texture_stages(scene, used if shading else set())
    footprints = next(stage for stage in textures if stage.name == "uv derivatives").runs
    phong_only = modes == {"phong"} and shading and not transparent
    # the rasterizer's texture footprints are derived from every sample, so it streams only without them
    streamed = phong_only and ("raycast" in wanted or not footprints)
    method = render.visibility
    resolves = pattern.count > 1 or render.reconstruction.name != "box"
    stages = [
        Stage("raycast", "raycast" in wanted,
              f"Embree primary rays from the inverted camera matrices ({embree_path()})" if "raycast" in wanted
              else f"pipeline is {render.pipeline!r}"),
        Stage("rasterize", "rasterize" in wanted,
              f"{raster_kind} traversal, "
              f"{'float64 edges at the exact sample positions' if render.coverage == 'float' else 'fixed-point edges'}, "
              f"{'top-left rule' if render.fill_rule == 'top-left' else 'no fill rule (every edge inclusive)'}"
              if "rasterize" in wanted
              else f"pipeline is {render.pipeline!r}"),
        *visibility_stages(scene, rasterizes, method, transparent),
        Stage("back-face culling", bool(closed),
              f"closed objects: {', '.join(closed)} (faces with the eye behind their plane, in every pipeline)"
              if closed else "no object is declared closed"),
        Stage("screen-linear weights", render.interpolation == "screen",
              "interpolation = 'screen' (classic Gouraud)" if render.interpolation == "screen"
              else "interpolation is perspective-correct: barycentrics used as they are"),
        Stage("shading", shading, f"models: {', '.join(model_names)}" if shading
              else "wireframe 'only': lines over the background"),
        Stage("streamed shading", streamed,
              _streamed_line(wanted, footprints) if streamed
              else _why_not_streamed(modes, footprints, shading, transparent)),
        Stage("flat shading (per face)", shading and "flat" in modes, _who(scene, "flat")),
        Stage("gouraud shading (per corner)", shading and "gouraud" in modes, _who(scene, "gouraud")),
        Stage("phong shading (per sample)", shading and "phong" in modes, _who(scene, "phong")),
        Stage("tangent frames", shading and bool(anisotropic or mapped),
              "; ".join([f"anisotropic: {', '.join(anisotropic)}"] * bool(anisotropic)
                        + [f"bump or normal mapped: {', '.join(mapped)}"] * bool(mapped)) + " (uv dp/du, dp/dv per face)"
              if anisotropic or mapped else "no material is anisotropic or bump or normal mapped"),
        Stage("directional lights", bool(scene.lights),
              f"{len(scene.lights)} light(s), lighting in {render.lighting_space} space" if scene.lights
              else "the scene has no directional light"),
        Stage("ambient term", scene.ambient is not None,
              "one ambient light" if scene.ambient is not None else "the scene has no ambient light"),
        *textures,
        *environment_stages(scene, used if shading else set()),
        Stage("shadow rays", False, "the classic model has no shadows"),
        Stage("resolve", resolves,
              f"{pattern.count} sample(s) per pixel ({pattern.name}), {render.reconstruction.describe()}"
              if resolves else "1 sample per pixel and a box filter: samples are the pixels"),
        Stage("wireframe", render.wireframe != "off",
              f"{render.wireframe}: midpoint lines through the depth buffer" if render.wireframe != "off"
              else "wireframe is off"),
        Stage("difference", "difference" in wanted,
              "compare the two pipelines' samples and images" if "difference" in wanted
              else "only one pipeline runs"),
    ]
    materials = tuple(_material_lobes(name, scene.materials[name], scene, name in used) for name in scene.materials)
    return Plan(tuple(stages), scene.camera.width, scene.camera.height, pattern.count, materials)


VISIBILITY_STAGES = {"zbuffer": "z-buffer", "painter": "painter's algorithm", "warnock": "Warnock subdivision",
                     "bsp": "BSP tree"}


def visibility_stages(scene, rasterizes, method, transparent):
    """The object-order pipeline's hidden-surface algorithm, its culling tests and transparency, as stages."""
    blended = ", ".join(f"{name} ({scene.materials[name].opacity:g})" for name in transparent)
    chosen = method if not transparent else "bsp"
    why = {
        "zbuffer": "the note's depth test per sample, ties to the "
                   + ("last drawn (z <= stored)" if scene.render.depth_ties == "last" else "first drawn"),
        "painter": "triangles sorted by farthest depth, drawn back to front; ambiguous pairs and cycles reported",
        "warnock": "quad-tree regions until empty, covered by one front-most triangle, one triangle, or one pixel",
        "bsp": ("transparency: fragments peeled front to back in BSP order" if transparent
                else "view-independent tree of split triangles, drawn back to front for the eye"),
    }
    stages = []
    for name, label in VISIBILITY_STAGES.items():
        if not rasterizes:
            reason = "the object-order pipeline does not run"
        elif name == chosen:
            reason = why[name] + (f" (render.visibility = {method!r} is replaced: blending needs a depth order)"
                                  if transparent and method != "bsp" else "")
        else:
            reason = ("a material is transparent: the BSP tree's layers are drawn instead" if transparent
                      else f"render.visibility = {method!r}")
        stages.append(Stage(label, rasterizes and name == chosen, reason))
    stages += [
        Stage("view-frustum culling", rasterizes, "triangles with every corner beyond one frustum plane"
              if rasterizes else "the object-order pipeline does not run"),
        Stage("portal culling", rasterizes and bool(scene.cells) and not transparent,
              _why_portals(scene, rasterizes, transparent)),
        Stage("transparency", bool(transparent),
              f"opacity below 1: {blended}; layers blended back to front" if transparent
              else "every material is opaque"),
    ]
    return stages


def _why_portals(scene, rasterizes, transparent):
    if not rasterizes:
        return "the object-order pipeline does not run"
    if not scene.cells:
        return "the scene declares no cells"
    if transparent:
        return "a material is transparent: a cell may be seen through a wall, not only through its portals"
    return (f"{len(scene.cells)} cell(s), {len(scene.portals)} portal(s): cells seen only through their portals' "
            "screen boxes")


def embree_path():
    """Which Embree path the ray caster takes, and why (importing the binding loads the library once)."""
    from castline.raycast.embree_direct import describe

    return describe()


def _model_label(material):
    if material.model == "disney":
        return f"disney {material.values['variant']}"
    return material.model


def _material_lobes(name, material, scene, used):
    if material.model == "classic":
        lobes = classic.lobes(material, scene.ambient is not None)
    else:
        lobes = material.lobes()
    lobes = tuple(lobes) + environment_lobes(material.environment)
    return MaterialLobes(name, _model_label(material), tuple(lobe for lobe, why in lobes if why is None),
                         tuple((lobe, why) for lobe, why in lobes if why is not None), used)


def _streamed_line(wanted, footprints):
    """What streamed shading does in the pipelines of a phong-only plan."""
    ways = []
    if "raycast" in wanted:
        ways.append("the ray caster's beside Embree")
    if "rasterize" in wanted:
        ways.append("the rasterizer's as its samples are rebuilt" if not footprints
                    else "not the rasterizer's (texture footprints need every sample first)")
    return f"phong-only scene: each chunk of samples is shaded on its worker thread, {' and '.join(ways)}"


def _why_not_streamed(modes, footprints, shading, transparent):
    if not shading:
        return "nothing is shaded"
    if transparent:
        return "transparent surfaces are shaded layer by layer, then blended"
    if modes != {"phong"}:
        return "flat or gouraud faces need all visible faces first"
    return "texture footprints need every sample's derivatives first"


def _who(scene, mode):
    names = [o.name for o in scene.objects if scene.materials[o.material].shading == mode]
    return f"objects: {', '.join(names)}" if names else f"no material uses {mode} shading"

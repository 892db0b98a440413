"""Scene files (TOML) -> one validated :class:`Scene`.

Every error names the file, the dotted field and the value.  Unknown keys are
errors, so a typo never silently falls back to a default.

Caps keep every render finite and bounded in time and memory (each error
message states its cap):

* coordinates (camera vectors, world-space vertices, pinhole ``far``, the
  composed object transform and its inverse) within ``meshes.MAX_COORDINATE``
  = 1e12 and pinhole ``near >= 1e-12``: float32 (Embree) and the products of
  two coordinates stay far from overflow; primitive sizes in [1e-12, 1e10]
  (``meshes.MAX_SIZE``: trimesh's vertex merging overflows beyond 9.2e10);
* pinhole ``far / near <= 1e6``: one step of the 31-bit int z-buffer at the far
  plane is ``far * (far / near) / MAXINT``, at most ``far / 2000``;
* ``fov`` in [0.001, 179.9] degrees: ``1 / tan(fov / 2)`` stays within [0.00087, 114592]
  (``castline stress`` renders both ends: cases fov-1e-3 and fov-179.9);
* image sides <= 32768 pixels, ``spp <= 4096`` (a 64 x 64 grid) and
  ``width * height <= 2**26`` pixels (the output image: 16 bytes a pixel per
  pipeline, 2 GB with ``"both"`` at the cap), checked before anything is
  allocated; the sample count is not capped, since large frames are drawn in
  bands (:mod:`castline.bands`), except where a render needs every sample at
  once (:data:`castline.render.MAX_WHOLE_FRAME_SAMPLES`);
* ``threads <= 1024``; colours within [0, 1e12]: background and wire colours
  go into the float32 image as they are, and products of two colours stay finite;
* primitive resolution: ``subdivisions`` 0..8 (20 * 4**8 = 1.3 M triangles),
  ``sections`` 3..65536, ``segments`` 1..1024 (2 M triangles).
"""

import tomllib
from dataclasses import field, replace
from pathlib import Path

import numpy as np

from castline import camera as cam
from castline.errors import SceneError
from castline.meshes import (MAX_COORDINATE, PRIMITIVE_PARAMETERS, Mesh,
                             make_primitive, read_mesh_file, unit_rows)
from castline.filters import ReconstructionFilter, make_filter
from castline.records import record
from castline.sampling import SamplePattern, make_pattern
from castline.scene.cells import read_cells
from castline.orbit import read_orbit
from castline.scene.profiles import apply_profile
from castline.scene.table import SceneTable, check, choice_problem, short
from castline.scene.schema import (ENVIRONMENT_MODES, FOV_RANGE, MAX_COLOR, MAX_IMAGE_SIZE, MAX_SEED, MAX_SPP,
                                   MAX_THREADS, MAX_TRACE_DEPTH, MIN_NEAR, PIPELINES, RASTERS, SCHEMA,
                                   VISIBILITIES, WIREFRAMES, default as schema_default)
from castline.scene.environment import read_environment, read_response
from castline.shading.environment_response import NO_RESPONSE, EnvironmentResponse
from castline.scene.textures import read_textures
from castline.shading.materials import PhysicalMaterial
from castline.shading.texture_slots import COLOR_PARAMETER, NO_TEXTURES, ROUGH_MODELS, MaterialTextures
from castline.shading.models import MODELS

MAX_PIXELS = 2**26
MAX_FAR_OVER_NEAR = 1e6
TABLES = ("camera", "render", "lights", "materials", "objects", "environment", "cells", "portals", "orbit")


@record
class DirectionalLight:
    """A distant light: unit ``direction`` *towards* the light, in world space.

    ``space`` records how the file gave it (``"image"`` directions are
    converted to world space once, at load time, with the scene's camera).
    """

    direction: np.ndarray
    color: np.ndarray
    space: str


@record
class ClassicMaterial:
    """The note's HW4 material: ``Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``."""

    ka: np.ndarray
    kd: np.ndarray
    ks: np.ndarray
    spec: float
    shading: str
    eye: str
    model: str = "classic"
    textures: MaterialTextures = NO_TEXTURES
    environment: EnvironmentResponse = NO_RESPONSE
    opacity: float = 1.0


@record
class SceneObject:
    """A mesh placed in the world.

    Attributes
    ----------
    name : str
    mesh : Mesh
        Model-space geometry.
    material : str
        Key into ``Scene.materials``.
    closed : bool
        Back-face culling is allowed only for closed objects.
    world_from_model : camera.Transform
    normal_transform : str
        ``"inverse_transpose"`` (correct: the note's ``Q = (M^-1)^T``) or
        ``"hw4"``, the note's HW4 shortcut: normals take the matrix's linear
        part itself (scale normalised away, translation dropped), which is
        right for rotations and uniform scale and wrong under non-uniform scale.
    """

    name: str
    mesh: Mesh
    material: str
    closed: bool
    world_from_model: cam.Transform
    normal_transform: str = "inverse_transpose"

    def world_positions(self):
        """(n, 3) float64 vertex positions in world space."""
        return self.world_from_model.apply_points(self.mesh.positions)

    def world_normals(self):
        """(n, 3) float64 unit vertex normals in world space (per ``normal_transform``), or None."""
        if self.mesh.normals is None:
            return None
        if self.normal_transform == "hw4":
            matrix = self.world_from_model.matrix[:3, :3]
        else:
            matrix = self.world_from_model.normal_matrix()
        return unit_rows(self.mesh.normals @ matrix.T)


@record
class RenderSettings:
    """The ``[render]`` table, validated; ``seed`` is kept so ``--spp`` can rebuild a jitter pattern."""

    pipeline: str = "raycast"
    raster: str = "scanline"
    pattern: SamplePattern = None
    background: np.ndarray = field(default_factory=lambda: np.zeros(3))
    interpolation: str = "perspective"
    lighting_space: str = "image"
    threads: int = 0
    wireframe: str = "off"
    wire_color: np.ndarray = field(default_factory=lambda: np.ones(3))
    line_depth_offset: float = 1e-3
    seed: int = 0
    reconstruction: ReconstructionFilter = field(default_factory=ReconstructionFilter)
    fill_rule: str = "top-left"
    environment: str = "lookup"
    trace_depth: int = 8
    visibility: str = "zbuffer"
    depth_ties: str = "first"
    quantization: str = "none"
    coverage: str = "fixed"


@record
class Scene:
    """Everything a render needs, validated.

    Attributes
    ----------
    source : Path
    camera : camera.CameraModel
    camera_settings : dict
        The ``[camera]`` table as given (after defaults), for re-building the
        camera at another resolution.
    render : RenderSettings
    lights : list of DirectionalLight
    ambient : (3,) float64 or None
    materials : dict of str -> ClassicMaterial or PhysicalMaterial
    objects : list of SceneObject
    warnings : tuple of str
        One line per material whose parameters were clamped to their range.
    environment : Environment or None
        The ``[environment]`` table; None: the environment is ``render.background``.
    cells : tuple of Cell
        The ``[[cells]]`` of portal culling (:mod:`castline.scene.cells`); empty: no portal culling.
    portals : tuple of Portal
        The ``[[portals]]`` between them.
    profile : str or None
        ``[render] profile``.
    preset : tuple of (str, object)
        The keys the profile set, ``(field, value)`` (:mod:`castline.scene.profiles`).
    orbit : castline.orbit.Orbit or None
        The ``[orbit]`` table; None: no orbit.
    """

    source: Path
    camera: cam.CameraModel
    camera_settings: dict
    render: RenderSettings
    lights: list
    ambient: np.ndarray | None
    materials: dict
    objects: list
    warnings: tuple = ()
    environment: object = None
    cells: tuple = ()
    portals: tuple = ()
    profile: str | None = None
    preset: tuple = ()
    orbit: object = None

    def with_handedness(self, handedness):
        """A copy seen through the ``handedness`` camera (``"left"`` or ``"right"``); the world is unchanged."""
        return self.with_camera(handedness=handedness)

    def with_camera(self, **settings):
        """A copy with other ``[camera]`` settings (``position``, ``handedness``, ...); the world is unchanged.

        Image-space lights stay where they are in image space (screen right
        stays screen right), so their world directions follow the new camera.
        """
        settings = dict(self.camera_settings, **settings)
        camera = _camera_from_settings(settings, self.source)
        world_from_old_image = camera.image_from_world.inverted() @ self.camera.image_from_world
        lights = [replace(light, direction=world_from_old_image.apply_vectors(light.direction[None])[0])
                  if light.space == "image" else light for light in self.lights]
        return replace(self, camera=camera, camera_settings=settings, lights=lights)

    def with_overrides(self, *, width=None, height=None, spp=None, pipeline=None, raster=None, wireframe=None,
                       environment=None, visibility=None):
        """A copy with another resolution, sample count, pipeline, traversal, wireframe, environment mode or
        hidden-surface algorithm (the CLI flags).

        Overrides are validated like the file's values, and errors name the
        flag (``--width``, ...).  ``spp`` keeps the scene's pattern where it
        fits: grid and jitter (with the scene's seed) take the new square
        count, ``centre`` becomes ``grid`` above one sample, ``gz6`` accepts
        only 6.  The copy keeps the scene's camera object unless ``width`` or
        ``height`` is given: a new size builds the camera again from
        ``camera_settings``, so a camera replaced after loading (such as
        :func:`castline.hw6.shifted_geometry`'s) does not survive a resize.

        Returns
        -------
        Scene

        Raises
        ------
        SceneError
            For an invalid override, or a sample count over the cap.
        """
        settings = dict(self.camera_settings)
        for flag, value in (("width", width), ("height", height)):
            if value is not None:
                check(_size_problem(value), self.source, f"--{flag}")
                settings[flag] = value
        # the same settings make the same camera: it is built again only for another size
        camera = self.camera if width is None and height is None else _camera_from_settings(settings, self.source)
        render = self.render
        if spp is not None:
            check(_count_problem(spp, MAX_SPP, "samples per pixel"), self.source, "--spp")
            name = self.render.pattern.name
            try:
                pattern = make_pattern("grid" if name == "centre" and spp > 1 else name, spp, seed=render.seed)
            except ValueError as error:
                raise SceneError(self.source, "--spp",
                                 f"{error} (the flag stands for render.spp; the scene's pattern is {name!r})") from None
            f = render.reconstruction
            try:
                make_filter(f.name, None if f.name == "box" else f.radius, pattern)
            except ValueError as error:
                raise SceneError(self.source, "--spp", str(error)) from None
            render = replace(render, pattern=pattern)
        for flag, value, choices in (("pipeline", pipeline, PIPELINES), ("raster", raster, RASTERS),
                                     ("wireframe", wireframe, WIREFRAMES),
                                     ("environment", environment, ENVIRONMENT_MODES),
                                     ("visibility", visibility, VISIBILITIES)):
            if value is not None:
                check(choice_problem(value, choices), self.source, f"--{flag}")
                render = replace(render, **{flag: value})
        check(_pixels_problem(camera), self.source, "--width x --height")
        return Scene(self.source, camera, settings, render, self.lights, self.ambient,
                     self.materials, self.objects, self.warnings, self.environment, self.cells, self.portals,
                     self.profile, self.preset, self.orbit)


def _count_problem(value, cap, unit):
    """An integer in 1..cap, or what is wrong with it."""
    if isinstance(value, bool) or not isinstance(value, int):
        return f"expected an integer, got {value!r}"
    if not 1 <= value <= cap:
        return f"must be in 1..{cap} {unit}, got {short(value)}"
    return None


def _size_problem(value):
    return _count_problem(value, MAX_IMAGE_SIZE, "pixels")


def _pixels_problem(camera):
    """Output pixels within :data:`MAX_PIXELS`, or what is wrong (checked before allocating)."""
    width, height = camera.width, camera.height
    if width * height <= MAX_PIXELS:
        return None
    return (f"{width} x {height} = {width * height} pixels is over the cap of {MAX_PIXELS} "
            "(16 bytes each per pipeline); lower the resolution")


def _vector_problem(value, bound=MAX_COORDINATE):
    """Every component within ``+-bound``, or what is wrong."""
    if np.abs(value).max() > bound:
        return f"components must be within +-{bound:g}, got {value.tolist()}"
    return None


def load_scene(path):
    """Read and validate a scene file.

    Parameters
    ----------
    path : str or Path
        A TOML scene file; mesh paths inside are relative to it.

    Returns
    -------
    Scene

    Raises
    ------
    SceneError
        For any invalid input, naming the file, field and value.
    """
    path = Path(path)
    if not path.is_file():
        raise SceneError(path, "", "scene file not found")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise SceneError(path, "", f"not valid TOML: {error}") from None
    profile, preset = apply_profile(data, path)
    root = SceneTable(data, path, "")
    _check_tables(root)
    camera_settings = _read_camera(root.table("camera", None, "camera")
                                   or root.fail("camera", "required table is missing"))
    camera = _camera_from_settings(camera_settings, path)
    render = _read_render(root.table("render", schema="render"))
    lights, ambient = _read_lights(root, camera)
    warnings = []
    materials = _read_materials(root.table("materials"), warnings)
    objects = _read_objects(root, path, materials)
    environment = root.table("environment", None, "environment")
    environment = read_environment(environment, _read_transform) if environment is not None else None
    _warn_sharp_blur(path, materials, environment, warnings)
    cells, portals = read_cells(root, objects)
    orbit = root.table("orbit", None, "orbit")
    orbit = read_orbit(orbit) if orbit is not None else None
    root.finish()
    check(_pixels_problem(camera), path, "camera.width x camera.height")
    return Scene(path, camera, camera_settings, render, lights, ambient, materials, objects, tuple(warnings),
                 environment, cells, portals, profile, preset, orbit)


def _check_tables(root):
    """Name an unknown top-level table with the closest known one (``[camra]``: did you mean 'camera'?).

    Before the required tables are read, so a misspelt ``[camera]`` is not reported as missing;
    one like no known table is left to ``root.finish()``'s unknown-key error.
    """
    for name, value in root.data.items():
        if name in TABLES or not isinstance(value, (dict, list)):
            continue
        import difflib  # only for a misspelling: its import is a millisecond of every load

        close = difflib.get_close_matches(name, TABLES, n=1)
        if close:
            root.fail(name, f"unknown table {name!r} (did you mean {close[0]!r}?)")


def _read_camera(t):
    s = {key: t.key(key) for key in ("position", "look_at", "up", "fov", "width", "height", "projection",
                                      "pixel_center", "depth", "near", "far", "handedness")}
    for key in ("position", "look_at", "up"):
        check(_vector_problem(s[key]), t.source, t.where(key))
    low, high = FOV_RANGE
    if not low <= s["fov"] <= high:
        t.fail("fov", f"must be in [{low}, {high}] degrees (1/tan(fov/2) stays within [0.00087, 114592]), got {s['fov']}")
    for key in ("width", "height"):
        check(_size_problem(s[key]), t.source, t.where(key))
    if s["projection"] == "pinhole":
        if s["near"] is None or s["far"] is None:
            t.fail("near" if s["near"] is None else "far", "projection 'pinhole' needs near and far")
        near, far = s["near"], s["far"]
        if not (MIN_NEAR <= near < far <= MAX_COORDINATE and far <= MAX_FAR_OVER_NEAR * near):
            t.fail("near", f"need {MIN_NEAR:g} <= near < far <= {MAX_COORDINATE:g} and far/near <= "
                           f"{MAX_FAR_OVER_NEAR:g} (one int z-buffer step at the far plane stays below far/2000), "
                           f"got near={near:g}, far={far:g}")
    elif s["near"] is not None or s["far"] is not None:
        t.fail("near" if s["near"] is not None else "far",
               "only projection 'pinhole' takes near/far (gz puts the near plane through the camera position)")
    t.finish()
    s["source"] = t.source
    return s


def _camera_from_settings(s, source):
    try:
        return cam.make_camera(s["position"], s["look_at"], s["up"], s["fov"], s["width"], s["height"],
                               projection=s["projection"], near=s["near"], far=s["far"],
                               pixel_center=s["pixel_center"], depth=s["depth"], handedness=s["handedness"])
    except ValueError as error:
        field = "camera.look_at" if "look_at" in str(error) else "camera.up"
        raise SceneError(source, field, str(error)) from None


def _read_render(t):
    pipeline = t.key("pipeline")
    spp = t.key("spp")
    if spp is not None:
        check(_count_problem(spp, MAX_SPP, "samples per pixel"), t.source, t.where("spp"))
    pattern_name = t.key("pattern")
    seed = t.key("seed")
    if not 0 <= seed <= MAX_SEED:
        t.fail("seed", f"must be in 0..2**63 - 1, got {short(seed)}")
    if pattern_name is None:
        pattern_name = "centre" if spp in (None, 1) else "grid"
    try:
        pattern = make_pattern(pattern_name, spp, seed=seed)
    except ValueError as error:  # the seed is valid, so the sample count does not fit the pattern
        t.fail("spp", str(error))
    background = _color(t, "background")
    filter_name = t.key("filter")
    try:
        reconstruction = make_filter(filter_name, t.key("filter_radius"), pattern)
    except ValueError as error:
        t.fail("filter_radius", str(error))
    settings = RenderSettings(
        pipeline=pipeline,
        raster=t.key("raster"),
        pattern=pattern,
        background=background,
        interpolation=t.key("interpolation"),
        lighting_space=t.key("lighting_space"),
        threads=t.key("threads"),
        wireframe=t.key("wireframe"),
        wire_color=_color(t, "wire_color"),
        line_depth_offset=t.key("line_depth_offset"),
        seed=seed,
        reconstruction=reconstruction,
        fill_rule=t.key("fill_rule"),
        environment=t.key("environment"),
        trace_depth=t.key("trace_depth"),
        visibility=t.key("visibility"),
        depth_ties=t.key("depth_ties"),
        quantization=t.key("quantization"),
        coverage=t.key("coverage"),
    )
    if settings.coverage == "float" and settings.visibility == "warnock":
        t.fail("coverage", "Warnock's regions test fixed-point edges only: use coverage = \"fixed\" with "
                           "visibility = \"warnock\"")
    t.key("profile")  # applied before reading (castline.scene.profiles)
    if not 1 <= settings.trace_depth <= MAX_TRACE_DEPTH:
        t.fail("trace_depth", f"must be in 1..{MAX_TRACE_DEPTH} (bounces of traced reflection and refraction), "
                              f"got {short(settings.trace_depth)}")
    if not 0.0 <= settings.line_depth_offset < 1.0:
        t.fail("line_depth_offset", f"must be in [0, 1) (a fraction of the depth range), got {settings.line_depth_offset}")
    if not 0 <= settings.threads <= MAX_THREADS:
        t.fail("threads", f"must be in 0..{MAX_THREADS} (0 = one per core), got {short(settings.threads)}")
    t.finish()
    return settings


def _color(t, key, table=None):
    """An RGB triple with components in [0, MAX_COLOR] (the schema's default)."""
    color = t.key(key, table)
    if not ((color >= 0) & (color <= MAX_COLOR)).all():
        t.fail(key, f"components must be in [0, {MAX_COLOR:g}], got {color.tolist()}")
    return color


def _read_lights(root, camera):
    root.used.add("lights")
    entries = root.data.get("lights", [])
    if not isinstance(entries, list):
        root.fail("lights", f"expected an array of tables ([[lights]]), got {entries!r}")
    lights, ambient = [], None
    world_from_image = camera.image_from_world.inverted()
    for k, entry in enumerate(entries):
        if not isinstance(entry, dict):
            root.fail(f"lights[{k}]", f"expected a table, got {entry!r}")
        t = SceneTable(entry, root.source, f"lights[{k}]", "lights")
        kind = t.key("type")
        color = _color(t, "color")
        if kind == "ambient":
            if ambient is not None:
                t.fail("type", "at most one ambient light is allowed")
            ambient = color
        else:
            direction = t.key("direction")
            if not direction.any():
                t.fail("direction", "must not be the zero vector")
            space = t.key("space")
            direction = unit_rows(direction[None])[0]
            if space == "image":  # the course lights in image space: rotate into the world
                direction = world_from_image.apply_vectors(direction[None])[0]
            lights.append(DirectionalLight(direction, color, space))
        t.finish()
    return lights, ambient


def _read_materials(t, warnings):
    materials = {}
    for name in t.data:
        m = t.table(name, schema="materials")
        model = m.key("model")
        textures = read_textures(m, roughness=model in ROUGH_MODELS, warnings=warnings)
        if textures.color is not None and model not in COLOR_PARAMETER:
            m.fail("texture", f"model {model!r} has no colour parameter to texture")
        if model != "classic":
            materials[name] = replace(_read_physical(m, model, warnings, textures), opacity=_opacity(m))
            m.finish()
            _warn_per_sample_textures(materials[name], m, warnings)
            continue
        material = ClassicMaterial(
            ka=_color(m, "ka", "materials.classic"),
            kd=_color(m, "kd", "materials.classic"),
            ks=_color(m, "ks", "materials.classic"),
            spec=m.key("spec", "materials.classic"),
            shading=m.key("shading"),
            eye=m.key("eye"),
            model=model,
            textures=textures,
            environment=read_response(m),
            opacity=_opacity(m),
        )
        if material.spec < 0:
            m.fail("spec", f"must be >= 0, got {material.spec}")
        m.finish()
        _warn_per_sample_textures(material, m, warnings)
        materials[name] = material
    return materials


def _opacity(m):
    """A material's ``opacity``: 1 (default) opaque, 0 invisible; blended back to front (castline.transparency)."""
    opacity = m.key("opacity")
    if not 0.0 <= opacity <= 1.0:
        m.fail("opacity", f"must be in [0, 1] (1: opaque), got {opacity}")
    return opacity


def _warn_sharp_blur(path, materials, environment, warnings):
    """A blurred reflection or refraction needs the pre-filtered (mip) environment: say where it is read sharp."""
    if environment is None or environment.filter == "mip":  # a constant environment looks the same at any blur
        return
    for name, material in materials.items():
        if material.environment.blur > 0.0 and material.environment.mirrors:
            warnings.append(f"{path}: materials.{name}.blur: needs environment.filter = \"mip\" (pre-filtered "
                            "lookups); read sharp")


def _warn_per_sample_textures(material, m, warnings):
    """Roughness, bump and normal maps act per sample: under flat or Gouraud shading they are left out."""
    if material.textures.per_sample and material.shading != "phong":
        warnings.append(f"{m.source}: {m.path}: roughness, bump and normal maps need shading = \"phong\"; "
                        f"left out under {material.shading!r} shading")


def _read_physical(m, model, warnings, textures=NO_TEXTURES):
    """A :class:`PhysicalMaterial`: each of the model's parameters read, checked and clamped to its range.

    Out-of-range values are clamped and reported in one warning naming the
    material; wrong types and non-finite numbers are errors.
    """
    module = MODELS[model]
    values, clamped = {}, []

    def within(name, value, low, high):
        """``value`` clamped to [low, high], noting in ``clamped`` when that changed it."""
        inside = np.clip(value, low, high)
        if np.any(inside != value):
            shown, kept = (" ".join(f"{x:.6g}" for x in np.atleast_1d(v)) for v in (value, inside))
            clamped.append(f"{name} {shown} -> {kept} (range [{low:g}, {high:g}])")
        return inside

    textured = {"roughness"} if textures.roughness is not None else set()
    table = f"materials.{model}"
    for alias, (target, convert, *_) in getattr(module, "ALIASES", {}).items():
        if alias in m.data and alias not in textured:
            if target in m.data:
                m.fail(alias, f"give {alias!r} or {target!r}, not both")
            a = SCHEMA[table, alias]
            values[target] = convert(float(within(alias, m.get(alias, "number"), a.low, a.high)))
    for p in module.PARAMETERS:
        if p.choices:
            values[p.name] = m.key(p.name, table)
            continue
        if p.name in values:  # set through an alias
            value = values[p.name]
        elif p.name in textured:  # a texture drives it: the default stands in where no texture is looked up
            value = float(schema_default(table, p.name))
        else:
            value = m.key(p.name, table)
        inside = within(p.name, value, p.low, p.high)
        values[p.name] = inside if p.size == 3 else float(inside)
    if clamped:
        warnings.append(f"{m.source}: {m.path}: clamped to range: " + "; ".join(clamped))
    shading = m.key("shading")
    eye = m.key("eye")
    response = read_response(m)
    if model == "mirror":  # a perfect mirror shows env(R) at its reflectance
        if "reflect" in m.data and "specular_reflectance" in m.data:
            m.fail("reflect", "a mirror's reflect is its specular_reflectance: give one of them")
        if "reflect" not in m.data:
            response = replace(response, reflect=np.array(values["specular_reflectance"], np.float64))
    return PhysicalMaterial(model, values, shading, eye, textures, response)


def _read_transform(t, key, entries):
    if not isinstance(entries, list):
        t.fail(key, f"expected a list of transform tables, got {entries!r}")
    stack = []
    for k, entry in enumerate(entries):
        where = f"{key}[{k}]"
        if not isinstance(entry, dict) or len(entry) != 1:
            t.fail(where, f"expected one of {{scale|rotate_x|rotate_y|rotate_z|translate|matrix = ...}}, got {entry!r}")
        (op, value), = entry.items()
        e = SceneTable(entry, t.source, t.where(where))
        if op == "scale":
            if isinstance(value, list):
                factors = e.vector(op, value, 3)
            else:
                factors = np.full(3, e.get(op, "number"))
            if (factors == 0).any():
                e.fail(op, f"a zero scale makes the mesh degenerate, got {value!r}")
            stack.append(cam.scaling(factors))
        elif op in ("rotate_x", "rotate_y", "rotate_z"):
            stack.append(cam.rotation(op[-1], e.get(op, "number")))
        elif op == "translate":
            stack.append(cam.translation(e.get(op, "vec3")))
        elif op == "matrix":
            rows = value if isinstance(value, list) and len(value) == 4 else None
            if rows is None:
                e.fail(op, f"expected 4 rows of 4 numbers, got {value!r}")
            m = np.stack([e.vector(f"{op}[{r}]", row, 4) for r, row in enumerate(rows)])
            if (m[3] != [0.0, 0.0, 0.0, 1.0]).any():
                e.fail(op, f"the last row must be [0, 0, 0, 1] (transforms are affine), got {m[3].tolist()}")
            check(_vector_problem(m[:3].ravel()), t.source, e.where(op))
            with np.errstate(all="ignore"):
                condition = np.linalg.cond(m[:3, :3])  # scale-free: diag(1e-5, 1e-5, 1e-5) is fine
            if not condition < 1e12:
                e.fail(op, f"matrix is singular (condition number {condition:.3g} of its linear part): {m.tolist()}")
            stack.append(cam.Transform.from_matrix(m))
        else:
            e.fail(op, "unknown transform (use scale, rotate_x, rotate_y, rotate_z, translate or matrix)")
    with np.errstate(over="ignore", invalid="ignore"):
        transform = cam.compose_stack(stack)
        largest = max(np.abs(transform.matrix).max(), np.abs(transform.inverse).max())
    if not largest <= MAX_COORDINATE:  # also catches inf and nan
        t.fail(key, f"the composed transform or its inverse has an entry of {largest:g}, beyond +-{MAX_COORDINATE:g} "
                    f"(overall scales must stay within 1e-12..1e12)")
    return transform


def _check_world_positions(t, obj):
    """World-space vertices within +-MAX_COORDINATE (finite: vertices and transform are bounded)."""
    positions = obj.world_positions()
    outside = (np.abs(positions) > MAX_COORDINATE).any(axis=1)
    if outside.any():
        index = int(np.flatnonzero(outside)[0])
        t.fail("transform", f"vertex {index} lands at {positions[index].tolist()} in world space, "
                            f"beyond +-{MAX_COORDINATE:g}")


def _read_objects(root, path, materials):
    root.used.add("objects")
    entries = root.data.get("objects", [])
    if not isinstance(entries, list) or not entries:
        root.fail("objects", "the scene needs at least one [[objects]] entry")
    objects = []
    for k, entry in enumerate(entries):
        where = f"objects[{k}]"
        if not isinstance(entry, dict):
            root.fail(where, f"expected a table, got {entry!r}")
        t = SceneTable(entry, path, where, "objects")
        name = t.key("name")
        name = f"object{k}" if name is None else name
        material = t.key("material")
        if material not in materials:
            t.fail("material", f"{material!r} is not defined in [materials] (defined: {', '.join(materials) or 'none'})")
        mesh_file = t.key("mesh")
        primitive = t.key("primitive")
        if (mesh_file is None) == (primitive is None):
            t.fail("mesh", "give exactly one of mesh = \"file\" or primitive = \"name\"")
        if mesh_file is not None:
            mesh = read_mesh_file(path.parent / mesh_file, field=t.where("mesh"))
        else:
            params = {key: _primitive_parameter(t, key, SCHEMA[f"primitive.{primitive}", key])
                      for key in PRIMITIVE_PARAMETERS[primitive] if key in entry}
            mesh = make_primitive(primitive, params, source=path, field=t.where("primitive"))
        t.used.add("transform")
        world_from_model = _read_transform(t, "transform", entry.get("transform", []))
        closed = t.key("closed")
        normal_transform = t.key("normal_transform")
        t.finish()
        obj = SceneObject(name, mesh, material, closed, world_from_model, normal_transform)
        _check_world_positions(t, obj)
        objects.append(obj)
    return objects


def _primitive_parameter(t, key, k):
    """A size or a resolution count (an integer), within the range of its schema key ``k``."""
    value = t.key(key, k.table)
    if k.kind == "int":
        if not k.low <= value <= k.high:
            t.fail(key, f"must be in {k.low}..{k.high}, got {short(value)}")
        return value
    if not ((np.asarray(value) >= k.low) & (np.asarray(value) <= k.high)).all():
        t.fail(key, f"must be in [{k.low:g}, {k.high:g}], got {np.asarray(value).tolist()}")
    return value.tolist() if isinstance(value, np.ndarray) else value

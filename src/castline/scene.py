"""Scene files (TOML) -> one validated :class:`Scene`.

Every error names the file, the dotted field and the value.  Unknown keys are
errors, so a typo never silently falls back to a default.
"""

import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from castline import camera as cam
from castline.errors import SceneError
from castline.meshes import PRIMITIVE_PARAMETERS, Mesh, make_primitive, read_mesh_file
from castline.sampling import SamplePattern, make_pattern

PIPELINES = ("raycast", "scanline", "both")
RASTERS = ("scanline", "lee")


@dataclass(frozen=True)
class DirectionalLight:
    """A distant light: unit ``direction`` *towards* the light, in world space.

    ``space`` records how the file gave it (``"image"`` directions are
    converted to world space once, at load time, with the scene's camera).
    """

    direction: np.ndarray
    color: np.ndarray
    space: str


@dataclass(frozen=True)
class ClassicMaterial:
    """The note's HW4 material: ``Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La``."""

    ka: np.ndarray
    kd: np.ndarray
    ks: np.ndarray
    spec: float
    shading: str
    eye: str
    model: str = "classic"


@dataclass(frozen=True)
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
        n = self.mesh.normals @ matrix.T
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


@dataclass(frozen=True)
class RenderSettings:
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


@dataclass(frozen=True)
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
    materials : dict of str -> ClassicMaterial
    objects : list of SceneObject
    """

    source: Path
    camera: cam.CameraModel
    camera_settings: dict
    render: RenderSettings
    lights: list
    ambient: np.ndarray | None
    materials: dict
    objects: list

    def with_overrides(self, *, width=None, height=None, spp=None, pipeline=None, raster=None, wireframe=None):
        """A copy with another resolution, sample count or pipeline (CLI flags)."""
        settings = dict(self.camera_settings)
        settings["width"] = width or settings["width"]
        settings["height"] = height or settings["height"]
        camera = _camera_from_settings(settings, self.source)
        render = self.render
        if spp is not None:
            try:
                pattern = make_pattern("centre" if spp == 1 else "grid", spp)
            except ValueError as error:
                raise SceneError(self.source, "render.spp", str(error)) from None
            render = replace(render, pattern=pattern)
        if pipeline is not None:
            render = replace(render, pipeline=pipeline)
        if raster is not None:
            render = replace(render, raster=raster)
        if wireframe is not None:
            render = replace(render, wireframe=wireframe)
        return Scene(self.source, camera, settings, render, self.lights, self.ambient,
                     self.materials, self.objects)


class _Table:
    """Typed access to one TOML table, remembering the file and the field path."""

    def __init__(self, data, source, path):
        self.data, self.source, self.path = data, source, path
        self.used = set()

    def where(self, key):
        return f"{self.path}.{key}" if self.path else key

    def fail(self, key, message):
        raise SceneError(self.source, self.where(key), message)

    def get(self, key, kind, default=..., *, choices=None):
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                self.fail(key, "required key is missing")
            return default
        value = self.data[key]
        if kind == "number":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                self.fail(key, f"expected a number, got {value!r}")
            if not math.isfinite(value):
                self.fail(key, f"expected a finite number, got {value!r}")
            return float(value)
        if kind == "int":
            if isinstance(value, bool) or not isinstance(value, int):
                self.fail(key, f"expected an integer, got {value!r}")
            return value
        if kind == "bool":
            if not isinstance(value, bool):
                self.fail(key, f"expected true or false, got {value!r}")
            return value
        if kind == "str":
            if not isinstance(value, str):
                self.fail(key, f"expected a string, got {value!r}")
            if choices and value not in choices:
                self.fail(key, f"{value!r} is not one of {', '.join(map(repr, choices))}")
            return value
        if kind == "vec3":
            return self.vector(key, value, 3)
        raise AssertionError(kind)

    def vector(self, key, value, n):
        if (not isinstance(value, list) or len(value) != n
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)):
            self.fail(key, f"expected a list of {n} numbers, got {value!r}")
        array = np.array(value, dtype=np.float64)
        if not np.isfinite(array).all():
            self.fail(key, f"expected finite numbers, got {value!r}")
        return array

    def table(self, key, default=...):
        self.used.add(key)
        value = self.data.get(key, {} if default is ... else default)
        if value is None:
            return None
        if not isinstance(value, dict):
            self.fail(key, f"expected a table, got {value!r}")
        return _Table(value, self.source, self.where(key))

    def finish(self):
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            known = ", ".join(sorted(self.used))
            self.fail(unknown[0], f"unknown key (known keys here: {known})")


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
    root = _Table(data, path, "")
    camera_settings = _read_camera(root.table("camera", None) or root.fail("camera", "required table is missing"))
    camera = _camera_from_settings(camera_settings, path)
    render = _read_render(root.table("render"))
    lights, ambient = _read_lights(root, camera)
    materials = _read_materials(root.table("materials"))
    objects = _read_objects(root, path, materials)
    root.finish()
    return Scene(path, camera, camera_settings, render, lights, ambient, materials, objects)


def _read_camera(t):
    s = {
        "position": t.get("position", "vec3"),
        "look_at": t.get("look_at", "vec3"),
        "up": t.get("up", "vec3", np.array([0.0, 1.0, 0.0])),
        "fov": t.get("fov", "number", 35.0),
        "width": t.get("width", "int", 256),
        "height": t.get("height", "int", 256),
        "projection": t.get("projection", "str", "gz", choices=("gz", "pinhole")),
        "pixel_center": t.get("pixel_center", "str", "integer", choices=("integer", "half")),
        "depth": t.get("depth", "str", "int", choices=("int", "float")),
        "near": t.get("near", "number", None),
        "far": t.get("far", "number", None),
    }
    if not 0.0 < s["fov"] < 180.0:
        t.fail("fov", f"must be in (0, 180) degrees, got {s['fov']}")
    for key in ("width", "height"):
        if not 0 < s[key] <= 32768:
            t.fail(key, f"must be in 1..32768 pixels, got {s[key]}")
    if s["projection"] == "pinhole":
        if s["near"] is None or s["far"] is None:
            t.fail("near" if s["near"] is None else "far", "projection 'pinhole' needs near and far")
        if not 0.0 < s["near"] < s["far"]:
            t.fail("near", f"need 0 < near < far, got near={s['near']}, far={s['far']}")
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
                               pixel_center=s["pixel_center"], depth=s["depth"])
    except ValueError as error:
        field = "camera.look_at" if "look_at" in str(error) else "camera.up"
        raise SceneError(source, field, str(error)) from None


def _read_render(t):
    pipeline = t.get("pipeline", "str", "raycast", choices=PIPELINES)
    spp = t.get("spp", "int", None)
    pattern_name = t.get("pattern", "str", None, choices=("centre", "grid", "jitter", "gz6"))
    seed = t.get("seed", "int", 0)
    if pattern_name is None:
        pattern_name = "centre" if spp in (None, 1) else "grid"
    try:
        pattern = make_pattern(pattern_name, spp, seed=seed)
    except ValueError as error:
        t.fail("spp", str(error))
    background = t.get("background", "vec3", np.zeros(3))
    settings = RenderSettings(
        pipeline=pipeline,
        raster=t.get("raster", "str", "scanline", choices=RASTERS),
        pattern=pattern,
        background=background,
        interpolation=t.get("interpolation", "str", "perspective", choices=("perspective", "screen")),
        lighting_space=t.get("lighting_space", "str", "image", choices=("image", "world", "model")),
        threads=t.get("threads", "int", 0),
        wireframe=t.get("wireframe", "str", "off", choices=("off", "overlay", "only")),
        wire_color=t.get("wire_color", "vec3", np.ones(3)),
        line_depth_offset=t.get("line_depth_offset", "number", 1e-3),
    )
    if not 0.0 <= settings.line_depth_offset < 1.0:
        t.fail("line_depth_offset", f"must be in [0, 1) (a fraction of the depth range), got {settings.line_depth_offset}")
    if settings.threads < 0:
        t.fail("threads", f"must be >= 0 (0 = all cores), got {settings.threads}")
    t.finish()
    return settings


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
        t = _Table(entry, root.source, f"lights[{k}]")
        kind = t.get("type", "str", choices=("directional", "ambient"))
        color = t.get("color", "vec3")
        if (color < 0).any():
            t.fail("color", f"must be non-negative, got {color.tolist()}")
        if kind == "ambient":
            if ambient is not None:
                t.fail("type", "at most one ambient light is allowed")
            ambient = color
        else:
            direction = t.get("direction", "vec3")
            length = np.linalg.norm(direction)
            if length == 0.0:
                t.fail("direction", "must not be the zero vector")
            space = t.get("space", "str", "image", choices=("image", "world"))
            direction = direction / length
            if space == "image":  # the course lights in image space: rotate into the world
                direction = world_from_image.apply_vectors(direction[None])[0]
            lights.append(DirectionalLight(direction, color, space))
        t.finish()
    return lights, ambient


def _read_materials(t):
    materials = {}
    for name in t.data:
        m = t.table(name)
        model = m.get("model", "str", "classic", choices=("classic",))
        material = ClassicMaterial(
            ka=m.get("ka", "vec3", np.full(3, 0.1)),
            kd=m.get("kd", "vec3", np.full(3, 0.7)),
            ks=m.get("ks", "vec3", np.full(3, 0.3)),
            spec=m.get("spec", "number", 32.0),
            shading=m.get("shading", "str", "phong", choices=("flat", "gouraud", "phong")),
            eye=m.get("eye", "str", "per_point", choices=("per_point", "constant")),
            model=model,
        )
        if material.spec < 0:
            m.fail("spec", f"must be >= 0, got {material.spec}")
        for key in ("ka", "kd", "ks"):
            if (getattr(material, key) < 0).any():
                m.fail(key, f"must be non-negative, got {getattr(material, key).tolist()}")
        m.finish()
        materials[name] = material
    return materials


def _read_transform(t, key, entries):
    if not isinstance(entries, list):
        t.fail(key, f"expected a list of transform tables, got {entries!r}")
    stack = []
    for k, entry in enumerate(entries):
        where = f"{key}[{k}]"
        if not isinstance(entry, dict) or len(entry) != 1:
            t.fail(where, f"expected one of {{scale|rotate_x|rotate_y|rotate_z|translate|matrix = ...}}, got {entry!r}")
        (op, value), = entry.items()
        e = _Table(entry, t.source, t.where(where))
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
            if abs(np.linalg.det(m)) < 1e-12:
                e.fail(op, f"matrix is singular: {m.tolist()}")
            stack.append(cam.Transform.from_matrix(m))
        else:
            e.fail(op, "unknown transform (use scale, rotate_x, rotate_y, rotate_z, translate or matrix)")
    return cam.compose_stack(stack)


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
        t = _Table(entry, path, where)
        name = t.get("name", "str", f"object{k}")
        material = t.get("material", "str")
        if material not in materials:
            t.fail("material", f"{material!r} is not defined in [materials] (defined: {', '.join(materials) or 'none'})")
        mesh_file = t.get("mesh", "str", None)
        primitive = t.get("primitive", "str", None, choices=tuple(PRIMITIVE_PARAMETERS))
        if (mesh_file is None) == (primitive is None):
            t.fail("mesh", "give exactly one of mesh = \"file\" or primitive = \"name\"")
        if mesh_file is not None:
            mesh = read_mesh_file(path.parent / mesh_file, field=t.where("mesh"))
        else:
            params = {}
            for key, default in PRIMITIVE_PARAMETERS[primitive].items():
                if key in entry:
                    if isinstance(default, list):
                        params[key] = t.vector(key, entry[key], len(default)).tolist()
                    else:
                        params[key] = t.get(key, "number")
                    t.used.add(key)
                    if np.any(np.asarray(params[key]) <= 0):
                        t.fail(key, f"must be positive, got {entry[key]!r}")
            mesh = make_primitive(primitive, params, source=path, field=t.where("primitive"))
        t.used.add("transform")
        world_from_model = _read_transform(t, "transform", entry.get("transform", []))
        closed = t.get("closed", "bool", False)
        normal_transform = t.get("normal_transform", "str", "inverse_transpose", choices=("inverse_transpose", "hw4"))
        t.finish()
        objects.append(SceneObject(name, mesh, material, closed, world_from_model, normal_transform))
    return objects

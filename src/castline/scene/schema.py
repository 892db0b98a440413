"""Every key of a scene file, in one table: its table, name, type, default, range, mapping and one doc line.

The scene reader takes each key's type, default and choices from here
(:meth:`castline.scene.table.SceneTable.key`), the key reference in
``docs/scene-keys.md`` is written from here (:func:`reference_markdown`), and
the contract tests check the reader against it, so a key added or changed
changes the contract in one place.

Tables are named by where the keys sit in a file: ``camera``, ``render``,
``lights``, ``materials`` (keys of every model), ``materials.classic`` and
``materials.<model>`` (one per model of :mod:`castline.shading.models`; their
parameters are declared by the model modules' ``PARAMETERS``),
``environment``, ``texture`` (an image texture's table), ``procedural`` (a
procedural texture's table), ``bump``, ``objects``, ``primitive.<name>`` (one
per primitive of :mod:`castline.meshes`), ``cells`` and ``portals``.
"""

import numpy as np

from castline.camera import HANDEDNESS
from castline.orbit import MAX_FRAMES, TARGETS as ORBIT_TARGETS
from castline.filters import FILTERS as RECONSTRUCTION_FILTERS
from castline.meshes import MAX_COORDINATE, MAX_SIZE, MIN_SIZE, PRIMITIVE_LIMITS, PRIMITIVE_PARAMETERS
from castline.records import record
from castline.shading.models import MODELS, NAMES as MODEL_NAMES
from castline.shading.procedural import PROCEDURALS
from castline.shading.texture_slots import FILTERS as TEXTURE_FILTERS, MAX_ANISOTROPY, SPACES
from castline.shading.textures import ADDRESSES, WRAPS

REQUIRED = "required"
"""The default of a key a file must give."""
ABSENT = None
"""The default of a key whose absence means "not given" (the Scene holds None, or what ``computed`` says)."""

PIPELINES = ("raycast", "scanline", "both")
RASTERS = ("scanline", "lee")
VISIBILITIES = ("zbuffer", "painter", "warnock", "bsp")  # castline.raster.visibility.VISIBILITY
WIREFRAMES = ("off", "overlay", "only")
ENVIRONMENT_MODES = ("lookup", "trace")
ENVIRONMENT_FILTERS = ("nearest", "bilinear", "mip")
SHADINGS = ("flat", "gouraud", "phong")
EYES = ("per_point", "constant")
PROFILES = ("gz", "modern")  # castline.scene.profiles.PROFILES
DEPTH_TIES = ("first", "last")
QUANTIZATIONS = ("none", "gz")
COVERAGES = ("fixed", "float")
TEXTURE_QUIRKS = ("gz-skeleton",)
MAX_IMAGE_SIZE = 32768
MAX_SPP = 4096
MAX_THREADS = 1024
MAX_COLOR = 1e12
MAX_WEIGHT = 1e3  # environment weights
MIN_NEAR = 1e-12
FOV_RANGE = (0.001, 179.9)
MAX_TRACE_DEPTH = 64
MAX_SEED = 2**63 - 1
MAX_FREQUENCY = 1e6  # procedural scales and frequencies, bump scales
MAX_OCTAVES = 16
MAX_INTENSITY = 1e6
IOR_RANGE = (0.1, 10.0)


@record
class Key:
    """One scene key.

    Attributes
    ----------
    table : str
        Where the key sits (see the module docstring).
    name : str
    kind : str
        ``"number"``, ``"int"``, ``"bool"``, ``"str"``, ``"vec2"``, ``"vec3"``, ``"color"`` (a vec3 in
        [0, 1e12]), ``"weight"`` (a number or an rgb list), ``"names"``, ``"table"`` or ``"list"``.
    default : object
        The value a file that leaves the key out gets; :data:`REQUIRED`; or :data:`ABSENT`.
    low, high : float or None
        The valid range of a number or of each component (inclusive unless ``open_high``).
    choices : tuple of str
        The values a string key takes.
    maps_to : str
        What the renderer receives when that is not the value itself (``alpha = roughness^2``).
    computed : str
        How an :data:`ABSENT` default is decided (``1 for tent, 2 for gaussian``).
    doc : str
        One line for the key reference.
    """

    table: str
    name: str
    kind: str
    default: object
    doc: str
    low: float | None = None
    high: float | None = None
    choices: tuple = ()
    maps_to: str = ""
    computed: str = ""
    open_high: bool = False
    clamped: bool = False


def _keys():
    K = Key
    camera = [
        K("camera", "position", "vec3", REQUIRED, "the eye c, world space", -MAX_COORDINATE, MAX_COORDINATE),
        K("camera", "look_at", "vec3", REQUIRED, "the point l the camera looks at", -MAX_COORDINATE, MAX_COORDINATE),
        K("camera", "up", "vec3", (0.0, 1.0, 0.0), "the world's up; image y is its part orthogonal to the view",
          -MAX_COORDINATE, MAX_COORDINATE),
        K("camera", "fov", "number", 35.0, "field of view in degrees, across image x", *FOV_RANGE),
        K("camera", "width", "int", 256, "image width in pixels; width x height <= 2**26 pixels", 1, MAX_IMAGE_SIZE),
        K("camera", "height", "int", 256, "image height in pixels; width x height <= 2**26 pixels", 1, MAX_IMAGE_SIZE),
        K("camera", "projection", "str", "gz", "the note's gz projection or a pinhole with near and far",
          choices=("gz", "pinhole")),
        K("camera", "pixel_center", "str", "integer", "pixel (i, j)'s centre at (i, j) or (i + 0.5, j + 0.5)",
          choices=("integer", "half")),
        K("camera", "depth", "str", "int", "the z-buffer: 31-bit integers or float32", choices=("int", "float")),
        K("camera", "handedness", "str", "left", "image x = up x forward (the course's) or forward x up "
          "(OpenGL's gluLookAt, Mitsuba, glTF): the two are left-right mirrors", choices=HANDEDNESS),
        K("camera", "near", "number", ABSENT, "pinhole only: the near plane's distance", MIN_NEAR, MAX_COORDINATE,
          computed="required with projection = \"pinhole\", refused with \"gz\""),
        K("camera", "far", "number", ABSENT, "pinhole only: the far plane's distance, far / near <= 1e6",
          MIN_NEAR, MAX_COORDINATE, computed="required with projection = \"pinhole\", refused with \"gz\""),
    ]
    render = [
        K("render", "pipeline", "str", "raycast", "which pipeline renders: image order, object order or both",
          choices=PIPELINES),
        K("render", "raster", "str", "scanline", "the object-order traversal: spans or LEE edge equations",
          choices=RASTERS),
        K("render", "spp", "int", ABSENT, "samples per pixel; samples per frame are not capped (frames over 2**20 samples are drawn in "
          "bands of tile rows), except where a render needs every sample at once (--gzpixel, transparency, "
          "traced rays, wireframe, painter, Warnock, the rasterizer's texture footprints): 2**26", 1, MAX_SPP,
          computed="1"),
        K("render", "pattern", "str", ABSENT, "sample positions in a pixel",
          choices=("centre", "grid", "jitter", "gz6"), computed="\"centre\" at 1 spp, else \"grid\""),
        K("render", "seed", "int", 0, "the jitter pattern's seed", 0, MAX_SEED),
        K("render", "background", "color", (0.0, 0.0, 0.0), "the colour where no object is (and the environment "
          "without an [environment] table)", 0.0, MAX_COLOR),
        K("render", "filter", "str", "box", "the reconstruction filter", choices=RECONSTRUCTION_FILTERS),
        K("render", "filter_radius", "number", ABSENT, "tent and gaussian only: the radius in pixels",
          computed="1 for tent, 2 for gaussian"),
        K("render", "interpolation", "str", "perspective", "perspective-correct or screen-linear attributes",
          choices=("perspective", "screen")),
        K("render", "lighting_space", "str", "image", "the space lighting is computed in (the same image in each)",
          choices=("image", "world", "model")),
        K("render", "threads", "int", 0, "worker threads, 0 = one per core; results never depend on it", 0, MAX_THREADS),
        K("render", "wireframe", "str", "off", "midpoint lines through the depth buffer",
          choices=WIREFRAMES),
        K("render", "wire_color", "color", (1.0, 1.0, 1.0), "the lines' colour", 0.0, MAX_COLOR),
        K("render", "line_depth_offset", "number", 1e-3, "fraction of the depth range lines are pulled forward",
          0.0, 1.0, open_high=True),
        K("render", "fill_rule", "str", "top-left", "the rasterizer's rule for samples on an edge",
          choices=("top-left", "none")),
        K("render", "environment", "str", "lookup", "environment lookups, or traced reflection and refraction",
          choices=ENVIRONMENT_MODES),
        K("render", "trace_depth", "int", 8, "bounces of traced rays", 1, MAX_TRACE_DEPTH),
        K("render", "visibility", "str", "zbuffer", "the object-order hidden-surface algorithm",
          choices=VISIBILITIES),
        K("render", "profile", "str", ABSENT, "a preset of keys: the course's GzRender or today's GL/Mitsuba "
          "conventions; a key the file sets wins", choices=PROFILES, computed="no preset"),
        K("render", "depth_ties", "str", "first", "the z-buffer's equal depths: the first drawn keeps the sample "
          "(z < stored) or the last drawn takes it (z <= stored)", choices=DEPTH_TIES),
        K("render", "coverage", "str", "fixed", "the rasterizer's edge test: fixed point on corners snapped to "
          "1/256 px, or float64 at the exact sample positions (the course's); top-left rule under both",
          choices=COVERAGES),
        K("render", "quantization", "str", "none", "colours as stored: float (8-bit files rounded) or GzRender's "
          "12-bit (int)(c * 4095) after clamping, 8-bit files by dropping its low 4 bits", choices=QUANTIZATIONS),
    ]
    orbit = [
        K("orbit", "center", "vec3", (0.0, 0.0, 0.0), "the point the orbit turns about, world space",
          -MAX_COORDINATE, MAX_COORDINATE),
        K("orbit", "axis", "vec3", (0.0, 1.0, 0.0), "the turn's axis (any length but 0); counter-clockwise seen "
          "from its tip", -MAX_COORDINATE, MAX_COORDINATE),
        K("orbit", "frames", "int", 36, "frames of one full turn: frame k is turned by 360 k / frames degrees",
          1, MAX_FRAMES),
        K("orbit", "target", "str", "camera", "what turns: the camera (position, look_at, up) or every object",
          choices=ORBIT_TARGETS),
    ]
    lights = [
        K("lights", "type", "str", REQUIRED, "a distant light, or the one ambient light",
          choices=("directional", "ambient")),
        K("lights", "color", "color", REQUIRED, "the light's colour c (irradiance pi c on a surface facing it)",
          0.0, MAX_COLOR, maps_to="irradiance pi c"),
        K("lights", "direction", "vec3", REQUIRED, "directional only: towards the light, any length but 0",
          maps_to="the unit vector, rotated into the world when space = \"image\""),
        K("lights", "space", "str", "image", "directional only: the direction's space (image: moves with the camera)",
          choices=("image", "world")),
    ]
    materials = [
        K("materials", "model", "str", "classic", "the shading model", choices=MODEL_NAMES),
        K("materials", "shading", "str", "phong", "per sample, per vertex or per face", choices=SHADINGS),
        K("materials", "eye", "str", "per_point", "the eye vector: towards the eye, or (0, 0, -1) in image space",
          choices=EYES),
        K("materials", "opacity", "number", 1.0, "1 opaque; below 1 blended over what lies behind", 0.0, 1.0),
        K("materials", "texture", "table", ABSENT, "a colour texture: a file name or a texture table",
          computed="no texture"),
        K("materials", "bump", "table", ABSENT, "a height map: a texture table with scale", computed="no bump map"),
        K("materials", "normal_map", "table", ABSENT, "a tangent-space normal map (n = 2 rgb - 1)",
          computed="no normal map"),
        K("materials", "reflect", "weight", 0.0, "weight of env(R)", 0.0, MAX_WEIGHT),
        K("materials", "refract", "weight", 0.0, "weight of env(T)", 0.0, MAX_WEIGHT),
        K("materials", "ior", "weight", 1.5, "index of refraction, or one per channel", *IOR_RANGE,
          maps_to="eta = 1 / ior entering"),
        K("materials", "blur", "number", 0.0, "angular width (radians) of pre-filtered lookups", 0.0, float(np.pi)),
        K("materials", "fresnel", "bool", False, "Schlick's F weighs reflect F and refract (1 - F)"),
        K("materials", "irradiance", "weight", 0.0, "weight of E(N) / pi", 0.0, MAX_WEIGHT,
          maps_to="irradiance E(N) / pi"),
    ]
    classic = [
        K("materials.classic", "ka", "color", (0.1, 0.1, 0.1), "ambient coefficient", 0.0, MAX_COLOR),
        K("materials.classic", "kd", "color", (0.7, 0.7, 0.7), "diffuse coefficient", 0.0, MAX_COLOR),
        K("materials.classic", "ks", "color", (0.3, 0.3, 0.3), "specular coefficient", 0.0, MAX_COLOR),
        K("materials.classic", "spec", "number", 32.0, "specular exponent s of (R.E)^s", 0.0, np.inf),
    ]
    physical = []
    for model, module in MODELS.items():
        for p in module.PARAMETERS:
            physical.append(K(f"materials.{model}", p.name, "str" if p.choices else ("color" if p.size == 3
                                                                                   else "number"),
                              p.default, getattr(module, "DOCS", {}).get(p.name, f"{model} parameter {p.name}"),
                              None if p.choices else p.low, None if p.choices else p.high, p.choices,
                              clamped=not p.choices))
        for alias, (target, _, mapping, (low, high)) in getattr(module, "ALIASES", {}).items():
            physical.append(K(f"materials.{model}", alias, "number", ABSENT, f"stands for {target}", low, high,
                              maps_to=mapping, computed=f"{target} is read", clamped=True))
    physical.append(K("materials.mirror", "reflect", "weight", ABSENT, "the mirror's environment weight",
                      0.0, MAX_WEIGHT, computed="specular_reflectance"))
    texture = [
        K("texture", "file", "str", REQUIRED, "an image file, relative to the scene file"),
        K("texture", "srgb", "bool", ABSENT, "8- and 16-bit files are sRGB-decoded",
          computed="true for texture, false for roughness, bump and normal_map"),
        K("texture", "wrap", "str", "repeat", "outside [0, 1]", choices=WRAPS),
        K("texture", "filter", "str", "bilinear", "the lookup filter", choices=TEXTURE_FILTERS),
        K("texture", "address", "str", "gz", "texel addressing: the note's (u (w - 1), v (h - 1)) or OpenGL's",
          choices=ADDRESSES),
        K("texture", "quirk", "str", ABSENT, "gz-skeleton: the texels as the course skeleton's fscanf header read "
          "gets them from a P6 PPM (shifted by one texel)", choices=TEXTURE_QUIRKS, computed="no quirk"),
        K("texture", "max_anisotropy", "int", 16, "the most probes an anisotropic lookup takes", 1, MAX_ANISOTROPY),
    ]
    procedural = [
        K("procedural", "procedural", "str", REQUIRED, "the pattern", choices=PROCEDURALS),
        K("procedural", "scale", "vec2", (8.0, 8.0), "checks per unit of (u, v), non-zero", -MAX_FREQUENCY, MAX_FREQUENCY),
        K("procedural", "colors", "list", ((0.9, 0.9, 0.9), (0.1, 0.1, 0.1)), "the two colours", 0.0, MAX_COLOR),
        K("procedural", "frequency", "number", 4.0, "the noise's base frequency (above 0)", 0.0, MAX_FREQUENCY),
        K("procedural", "octaves", "int", ABSENT, "noise octaves", 1, MAX_OCTAVES,
          computed="1 for checker and perlin, 5 otherwise"),
        K("procedural", "seed", "int", 1, "the noise's seed", 0, MAX_SEED),
        K("procedural", "space", "str", "uv", "where the pattern is evaluated: (u, v) or object space",
          choices=SPACES),
    ]
    bump = [K("bump", "scale", "number", 1.0, "the height's scale in world units (non-zero)", -MAX_FREQUENCY, MAX_FREQUENCY)]
    environment = [
        K("environment", "latlong", "str", ABSENT, "a lat-long image file", computed="one of latlong or cube"),
        K("environment", "cube", "table", ABSENT, "six faces px, nx, py, ny, pz, nz of one square size",
          computed="one of latlong or cube"),
        K("environment", "transform", "list", (), "entries as for objects"),
        K("environment", "intensity", "number", 1.0, "radiance scale", 0.0, MAX_INTENSITY),
        K("environment", "filter", "str", "bilinear", "lookups", choices=ENVIRONMENT_FILTERS),
    ]
    objects = [
        K("objects", "name", "str", ABSENT, "the object's name", computed="object0, object1, ... by position"),
        K("objects", "material", "str", REQUIRED, "a key of [materials]"),
        K("objects", "mesh", "str", ABSENT, "a mesh file (OBJ, PLY, STL, glTF/GLB or GzRender .asc)",
          computed="one of mesh or primitive"),
        K("objects", "primitive", "str", ABSENT, "a built-in primitive", choices=tuple(PRIMITIVE_PARAMETERS),
          computed="one of mesh or primitive"),
        K("objects", "transform", "list", (), "scale, rotate_x/y/z, translate or matrix entries, the first leftmost"),
        K("objects", "closed", "bool", False, "back faces are culled (closed objects only)"),
        K("objects", "normal_transform", "str", "inverse_transpose", "(M^-1)^T, or the note's HW4 shortcut",
          choices=("inverse_transpose", "hw4")),
    ]
    primitives = []
    for primitive, parameters in PRIMITIVE_PARAMETERS.items():
        for name, default in parameters.items():
            low, high = PRIMITIVE_LIMITS.get(name, (MIN_SIZE, MAX_SIZE))
            kind = "int" if name in PRIMITIVE_LIMITS else ("vec3" if isinstance(default, list) and len(default) == 3
                                                           else "vec2" if isinstance(default, list) else "number")
            primitives.append(K(f"primitive.{primitive}", name, kind, tuple(default) if isinstance(default, list)
                                else default, f"the {primitive}'s {name.replace('_', ' ')}", low, high))
    cells = [
        K("cells", "name", "str", REQUIRED, "the cell's name"),
        K("cells", "objects", "names", REQUIRED, "names of the objects inside"),
        K("cells", "bounds", "list", ABSENT, "low and high corners", computed="the box of its objects"),
        K("portals", "cells", "names", REQUIRED, "the two cells the opening joins"),
        K("portals", "polygon", "list", REQUIRED, "a planar polygon in world space, at least 3 corners"),
    ]
    return (camera + render + lights + materials + classic + physical + texture + procedural + bump + environment
            + objects + primitives + cells + orbit)


KEYS = tuple(_keys())
SCHEMA = {(k.table, k.name): k for k in KEYS}


def key(table, name):
    """The :class:`Key` ``name`` of ``table``."""
    return SCHEMA[table, name]


def default(table, name):
    """The default of a key as the reader hands it on: a (3,) float64 array for vectors, else the value."""
    value = SCHEMA[table, name].default
    return np.array(value, np.float64) if isinstance(value, tuple) and value and not isinstance(value[0], tuple) \
        else value


def _shown(value):
    if value is REQUIRED:
        return "required"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, tuple):
        return "[" + ", ".join(_shown(v) for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _range(k):
    if k.choices:
        return ", ".join(f'"{c}"' for c in k.choices)
    if k.low is None:
        return ""
    close = ")" if k.open_high else "]"
    text = f"[{_shown(float(k.low)) if k.kind != 'int' else k.low}, {_shown(float(k.high)) if k.kind != 'int' else k.high}{close}"
    return text + (" (clamped)" if k.clamped else "")


def reference_markdown():
    """The key reference (``docs/scene-keys.md``): one table per scene table, from :data:`KEYS`."""
    lines = ["# Scene keys", "",
             "Every key a scene file may hold, written from `castline/scene/schema.py` (the scene reader reads "
             "each key's type, default and choices from there); `comparisons/write_scene_keys.py` writes this page "
             "and a test checks that it is current. Unknown keys are errors. A range is inclusive; values outside "
             "it are errors, except where it says clamped (clamped with one warning line per material).", ""]
    tables = dict.fromkeys(k.table for k in KEYS)
    for table in tables:
        lines += [f"## `{table}`", "", "| key | type | default | range or choices | the renderer receives | meaning |",
                  "|---|---|---|---|---|---|"]
        for k in (k for k in KEYS if k.table == table):
            shown = k.computed if k.default is ABSENT else _shown(k.default)
            lines.append(f"| `{k.name}` | {k.kind} | {shown} | {_range(k)} | {k.maps_to} | {k.doc} |")
        lines.append("")
    return "\n".join(lines)

"""The ``[environment]`` table and a material's environment keys (``reflect``, ``refract``, ``ior``, ``blur``, ...).

Image files are named relative to the scene file; a missing or unreadable
file, a cube face of another size, or a non-square face is an error naming
the file and the field.  Without an ``[environment]`` table the environment
is the constant ``render.background`` colour: background pixels, reflection
and refraction lookups all see it.
"""

from dataclasses import field

import numpy as np

from castline.camera import IDENTITY
from castline.records import record
from castline.scene.schema import IOR_RANGE, MAX_INTENSITY, MAX_WEIGHT
from castline.shading.environment import FACES
from castline.shading.environment_response import NO_RESPONSE, EnvironmentResponse

MIN_IOR, MAX_IOR = IOR_RANGE
MAX_BLUR = np.pi


@record
class Environment:
    """A distant environment: a lat-long map or six cube faces, seen through ``world_from_environment``.

    Attributes
    ----------
    kind : {"latlong", "cube"}
    files : tuple of Path
        One lat-long file, or the six faces in the order of :data:`FACES`.
    world_from_environment : camera.Transform
        The ``transform`` entries (as for objects); lookups use its inverse on directions.
    intensity : float
        Radiance scale.
    filter : {"nearest", "bilinear", "mip"}
    texels : tuple of (h, w, 3) float64, or None
        The files' linear texels as the scene reader checked them (negatives read as 0), so renders and
        references do not read the files again; None: read them from ``files`` when needed.
    """

    kind: str
    files: tuple
    world_from_environment: object = IDENTITY
    intensity: float = 1.0
    filter: str = "bilinear"
    texels: tuple = field(default=None, compare=False, repr=False)


RESPONSE_KEYS = ("reflect", "refract", "ior", "blur", "fresnel", "irradiance")


def read_response(m):
    """The :class:`EnvironmentResponse` of material table ``m`` (a :class:`castline.scene.table.SceneTable`); NO_RESPONSE without keys."""
    if not any(key in m.data for key in RESPONSE_KEYS):
        return NO_RESPONSE
    reflect, refract, irradiance = (_weight(m, key) for key in ("reflect", "refract", "irradiance"))
    ior = m.data.get("ior")
    ior = m.vector("ior", ior, 3) if isinstance(ior, list) else np.full(3, m.key("ior"))
    m.used.add("ior")
    if not ((ior >= MIN_IOR) & (ior <= MAX_IOR)).all():
        m.fail("ior", f"must be in [{MIN_IOR:g}, {MAX_IOR:g}], got {ior.tolist()}")
    blur = m.key("blur")
    if not 0.0 <= blur <= MAX_BLUR:
        m.fail("blur", f"must be in [0, pi] (an angular width in radians), got {blur}")
    return EnvironmentResponse(reflect, refract, ior, blur, m.key("fresnel"), irradiance)


def _weight(m, key):
    """A colour weight: a number (grey) or an rgb list, components in [0, MAX_WEIGHT]."""
    value = m.data.get(key)
    m.used.add(key)
    weight = m.vector(key, value, 3) if isinstance(value, list) else np.full(3, m.key(key))
    if not ((weight >= 0.0) & (weight <= MAX_WEIGHT)).all():
        m.fail(key, f"components must be in [0, 1000], got {weight.tolist()}")
    return weight


def read_environment(t, read_transform):
    """The :class:`Environment` of the ``[environment]`` table ``t``.

    ``read_transform(t, key, entries)`` is the scene reader's transform parser.
    """
    if ("latlong" in t.data) == ("cube" in t.data):
        t.fail("latlong", "give exactly one of latlong = \"file\" or cube = { px = ..., nx = ..., ... }")
    if "latlong" in t.data:
        kind, files = "latlong", (_image(t, "latlong", t.get("latlong", "str")),)
    else:
        kind, faces = "cube", t.table("cube")
        files = tuple(_image(faces, face, faces.get(face, "str")) for face in FACES)
        faces.finish()
        _check_faces(faces, files)
    t.used.add("transform")
    transform = read_transform(t, "transform", t.data.get("transform", []))
    intensity = t.key("intensity")
    if not 0.0 <= intensity <= MAX_INTENSITY:
        t.fail("intensity", f"must be in [0, {MAX_INTENSITY:g}], got {intensity}")
    filter_name = t.key("filter")
    t.finish()
    return Environment(kind, files, transform, intensity, filter_name,
                       _checked_texels(t, kind, files, intensity))


def _checked_texels(t, kind, files, intensity):
    """The files' texels: finite, within the radiance cap at this intensity (the error names the field)."""
    from castline.errors import CastlineError
    from castline.shading.environment_table import checked_texels
    from castline.shading.textures import load_texture

    fields = ["latlong"] if kind == "latlong" else [f"cube.{face}" for face in FACES]
    texels = []
    for key, path in zip(fields, files):
        try:
            texels.append(checked_texels(load_texture(path), path, intensity))
        except CastlineError as error:
            t.fail(key, str(error))
    return tuple(texels)


def _image(t, key, name):
    from castline.shading.textures import image_size

    path = t.source.parent / name
    if not path.is_file():
        t.fail(key, f"environment file not found: {path}")
    try:
        image_size(path)
    except Exception as error:  # noqa: BLE001 -- OpenImageIO's reason goes into the message
        t.fail(key, f"cannot read environment image {path}: {error}")
    return path


def _check_faces(t, files):
    """Six square faces of one size."""
    from castline.shading.textures import image_size

    sizes = [image_size(path) for path in files]
    for face, (width, height) in zip(FACES, sizes):
        if width != height:
            t.fail(face, f"a cube face must be square, got {width} x {height} ({files[FACES.index(face)]})")
        if (width, height) != sizes[0]:
            t.fail(face, f"every cube face must be {sizes[0][0]} x {sizes[0][1]} like px, got {width} x {height}")

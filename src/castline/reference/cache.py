"""Mitsuba references, rendered once and kept on disk.

A reference is keyed by a SHA-256 of everything the translated scene
contains (camera matrices and film, world geometry, the normals and uvs
Mitsuba gets, each object's BSDF dict, environment response and the bytes
of its texture files, lights, the environment's files, transform and
intensity), the variant, the Mitsuba version, the sample count and the
integrator, so any change renders anew.  Files live in the
user cache directory (``$XDG_CACHE_HOME/castline``, else
``~/.cache/castline``) as EXR, written and checked by
:mod:`castline.cache_files` (an entry that is cut short, garbled or does not
match its checksum is rendered again).
"""

import hashlib
import json
import time
from pathlib import Path

import numpy as np

from castline.cache_files import ENTRY_FORMAT, read_image_entry, write_image_entry
from castline.records import record
from castline.user_cache import cache_dir


@record(frozen=False)
class Reference:
    """A Mitsuba render of a castline scene.

    Attributes
    ----------
    image : (h, w, 3) float32, castline's orientation
    variant, integrator : str
    spp : int
    seconds : float
        Render time (0 when read from the cache); Dr.Jit's compilation included.
    cached : bool
    """

    image: np.ndarray
    variant: str
    integrator: str
    spp: int
    seconds: float
    cached: bool


def reference_key(mi, variant, scene, world, integrator, spp):
    """SHA-256 hex digest of what a reference render depends on."""
    from castline.reference.materials import bsdf_dict
    from castline.reference.mitsuba import sensor_dict

    h = hashlib.sha256()
    sensor = sensor_dict(mi, scene)
    sensor["to_world"] = np.array(scene.camera.image_from_world.matrix).tolist()
    described = {"sensor": sensor, "entry": ENTRY_FORMAT, "variant": variant, "mitsuba": mi.__version__, "spp": int(spp),
                 "integrator": {k: (list(v) if not isinstance(v, (str, bool, int, float)) else v)
                                for k, v in integrator.items()},
                 "lights": [[light.direction.tolist(), light.color.tolist()] for light in scene.lights],
                 "materials": [[bsdf_dict(scene.materials[o.material]), scene.materials[o.material].shading,
                                scene.materials[o.material].environment.key()] for o in scene.objects],
                 "texture_files": _texture_digests(scene), "environment": _environment_description(scene.environment)}
    h.update(json.dumps(described, sort_keys=True, default=str).encode())
    for array in (world.positions, world.faces, world.normals, world.face_offset, world.uvs):
        h.update(np.ascontiguousarray(array).tobytes())
    return h.hexdigest()


def _texture_digests(scene):
    """SHA-256 of every image file a material reads (an edited texture renders anew)."""
    files = sorted({str(t.file) for m in scene.materials.values() for _, t in m.textures.textures()
                    if hasattr(t, "file")})
    return {f: hashlib.sha256(Path(f).read_bytes()).hexdigest() for f in files}


def _environment_description(environment):
    """The environment's kind, filter, file digests, transform and intensity (None without one)."""
    if environment is None:
        return None
    return {"kind": environment.kind, "filter": environment.filter, "intensity": float(environment.intensity),
            "to_world": np.asarray(environment.world_from_environment.matrix).tolist(),
            "files": [hashlib.sha256(Path(f).read_bytes()).hexdigest() for f in environment.files]}


def integrator_dict(mi, scene, integrator):
    """The Mitsuba integrator dict of ``integrator`` for ``scene``.

    ``path`` gets ``max_depth = render.trace_depth + 1`` where a material refracts
    (castline's traced bounces, then the escape to the environment), else
    Mitsuba's default depth.
    """
    from castline.reference.local import local_integrator

    if integrator == "local":
        return local_integrator(mi, scene)
    description = {"type": integrator}
    if integrator == "path" and any(m.environment.refract.any() for m in scene.materials.values()):
        description["max_depth"] = int(scene.render.trace_depth) + 1
    return description


def mitsuba_reference(scene, world, *, integrator="local", spp=None, use_cache=True):
    """Render (or read back) the Mitsuba reference of ``scene``.

    Parameters
    ----------
    integrator : {"local", "direct", "path"}
        castline's local integrator (exact for the classic diffuse model) or
        Mitsuba's own.
    spp : int, optional
        Default: the scene's sample count (its pattern as a k x k grid).
    """
    from castline.reference.mitsuba import load_mitsuba, render_mitsuba

    mi, variant = load_mitsuba()
    spp = int(spp or scene.render.pattern.count)
    description = integrator_dict(mi, scene, integrator)
    key = reference_key(mi, variant, scene, world, description, spp)
    path = cache_dir() / f"{key}.exr"
    stored = read_image_entry(path) if use_cache else None
    if stored is not None:
        return Reference(stored[..., :3], variant, integrator, spp, 0.0, True)
    start = time.perf_counter()
    image = render_mitsuba(mi, scene, world, integrator=description, spp=spp)[..., :3]
    seconds = time.perf_counter() - start
    if use_cache:
        write_image_entry(path, image)
    return Reference(np.ascontiguousarray(image, np.float32), variant, integrator, spp, seconds, False)

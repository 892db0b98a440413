"""``castline export``: the Mitsuba translation of a scene as files Mitsuba's own tools render.

The scene is :func:`castline.reference.mitsuba.scene_dict`'s, changed only
where a file needs it:

* each object's in-memory mesh is written as a PLY file beside the output
  (positions, and the normals and uvs Mitsuba gets in memory) and loaded by
  Mitsuba's ``ply`` shape, with ``face_normals`` where the in-memory mesh has
  no vertex normals (the ``ply`` shape would otherwise compute smooth ones);
* image textures and the environment map are copied beside it;
* the sensor is mirrored in its own x (``to_world`` times ``scale(-1, 1, 1)``,
  and the principal point's x offset negated with it), so Mitsuba's image *is*
  castline's: the in-memory render needs castline's column flip
  (:func:`castline.reference.mitsuba.render_mitsuba`), the exported one none;
* only built-in plugins: castline's ``castline_local`` integrator becomes
  Mitsuba's ``direct``, and the file says so.

Every "not in the reference" note of ``castline compare`` is written into the file as a comment;
the one on colour clamping depends on the rendered reference, so a scene with classic materials
has its reference rendered (or read from the cache, as ``compare`` would).
"""

import re
import shutil
from pathlib import Path

from castline.errors import CastlineError
from castline.records import record

INTEGRATORS = ("local", "direct", "path")
LOCAL_COMMENT = ("castline's local integrator (castline_local: every light summed at the first hit, plus Kd La "
                 "and the background) is not one of Mitsuba's plugins: exported as Mitsuba's direct")


@record
class FileRef:
    """A file the exported scene names, written or copied beside it.

    ``name`` is its file name there; ``source`` a file to copy, or ``mesh`` an ``mi.Mesh`` to write as PLY.
    """

    name: str
    source: Path = None
    mesh: object = None

    def write(self, folder):
        target = folder / self.name
        if self.mesh is not None:
            self.mesh.write_ply(str(target))
        elif Path(self.source).resolve() != target.resolve():
            shutil.copyfile(self.source, target)


@record(frozen=False)
class Export:
    """The exported scene: a tree of plain values, the files it names, and its comments.

    Attributes
    ----------
    tree : dict
        Mitsuba's scene dict with :class:`FileRef` for every file and ``mi.ScalarTransform4f`` transforms.
    files : list of FileRef
    comments : list of str
        The header, the integrator's comment where it changed, every "not in the reference" note.
    """

    tree: dict
    files: list
    comments: list


def exported_integrator(integrator):
    """The built-in integrator written for castline's ``integrator`` ("local" has none: ``direct``)."""
    if integrator not in INTEGRATORS:
        raise CastlineError(f"--integrator {integrator}: choose one of {', '.join(INTEGRATORS)}")
    return "direct" if integrator == "local" else integrator


def export_tree(mi, scene, world, *, integrator="local", stem="scene"):
    """The :class:`Export` of ``scene``, its files named ``<stem>-...``.

    Parameters
    ----------
    mi : mitsuba module, a variant set
    scene : Scene
    world : World
        ``castline.world.build_world(scene)``.
    integrator : {"local", "direct", "path"}
        As ``castline compare --integrator``; "local" is written as ``direct``.
    """
    from castline.reference.cache import integrator_dict, mitsuba_reference
    from castline.reference.materials import bsdf_dict
    from castline.reference.mitsuba import clamped_materials, clamping_notes, scene_dict, translation_notes

    builtin = exported_integrator(integrator)
    tree = scene_dict(mi, scene, world, integrator=integrator_dict(mi, scene, builtin))
    files = []
    for k, obj in enumerate(scene.objects):
        mesh = tree[f"shape{k}"]
        ref = FileRef(f"{stem}-{k}-{re.sub(r'[^A-Za-z0-9_.-]+', '_', obj.name)}.ply", mesh=mesh)
        files.append(ref)
        tree[f"shape{k}"] = {"type": "ply", "filename": ref, "face_normals": not mesh.has_vertex_normals(),
                             "bsdf": bsdf_dict(scene.materials[obj.material], mi)}
    _mirror_sensor(mi, tree["sensor"])
    _refer_files(tree, stem, files)
    comments = [f"castline export of {scene.source}: {scene.camera.width}x{scene.camera.height}, "
                f"{scene.render.pattern.count} spp, Mitsuba's {builtin} integrator; the sensor is mirrored in x, "
                "so the image is castline's as rendered (no column flip)"]
    if integrator == "local":
        comments.append(LOCAL_COMMENT)
    notes = translation_notes(scene, integrator)
    notes += [note for note in translation_notes(scene, builtin) if note not in notes]
    if clamped_materials(scene):  # compare's clamping note needs its reference: rendered once, then cached
        notes += clamping_notes(scene, mitsuba_reference(scene, world, integrator=integrator).image)
    comments += [f"not in the reference: {note}" for note in notes]
    return Export(tree, files, comments)


def _mirror_sensor(mi, sensor):
    """Mirror the sensor in its own x: Mitsuba's image becomes castline's without the column flip."""
    sensor["to_world"] = sensor["to_world"] @ mi.ScalarTransform4f().scale([-1.0, 1.0, 1.0])
    if "principal_point_offset_x" in sensor:
        sensor["principal_point_offset_x"] = -sensor["principal_point_offset_x"]


def _refer_files(node, stem, files):
    """Replace every ``filename`` string in the tree by a :class:`FileRef` to a copy beside the export."""
    for key, value in node.items():
        if isinstance(value, dict):
            _refer_files(value, stem, files)
        elif key == "filename" and isinstance(value, str):
            existing = next((f for f in files if f.source is not None and Path(f.source) == Path(value)), None)
            if existing is None:
                name = f"{stem}-{Path(value).name}"
                taken = {f.name for f in files}
                n = 1
                while name in taken:
                    n += 1
                    name = f"{stem}-{n}-{Path(value).name}"
                existing = FileRef(name, source=Path(value))
                files.append(existing)
            node[key] = existing

"""The shader both pipelines hand their samples to: the material table and the three shading modes.

Every material, classic or physically based, is shaded in one of three modes:

* flat: one colour per face, shaded at the face centroid with the geometric
  normal (turned to the side of the vertex normals when the mesh has them);
* gouraud: shaded at each face corner with the vertex normal (the geometric
  normal for meshes without normals), colours interpolated per sample;
* phong: normals interpolated and shaded per sample.

Only faces that some sample sees are shaded in flat and Gouraud modes, and
only objects of a mode run that mode's kernel.  The model itself is chosen
at one dispatch point (the core's ``shade_point``, ``src/core/shading/physical.cpp``); the per-sample
work is the core's (``src/core/shading/samples.h``), this module packs its tables.
"""

from dataclasses import replace

import numpy as np

from castline import _core
from castline.camera import IDENTITY
from castline.rays import AIM_DEPTH
from castline.shading import classic, models
from castline.shading.environment_shading import response_rows
from castline.shading.frame import face_uv_derivatives
from castline.shading.texture_slots import COLOR_PARAMETER
from castline.shading.texture_table import TextureTable
from castline.shading.interpolate import clip_w
from castline.shading.lights import frames_for_objects
from castline.threads import run_chunks

MODES = {"flat": 0, "gouraud": 1, "phong": 2}


def material_row(material):
    """The (ROW_WIDTH,) parameter row of a material: the classic ``ka, kd, ks, spec``, or the model's own."""
    return classic.row(material) if material.model == "classic" else material.row


def unit_color_row(material):
    """The row a colour-textured material's corners are shaded with under Gouraud or flat shading: colour = 1.

    The classic model sets Ka = Kd = Ks = 1 (the note's K = 1); the others set
    the parameter the texture replaces.  Each sample's colour is then
    multiplied by the texture's.
    """
    if material.model == "classic":
        row = classic.row(material)
        row[classic.KA:classic.KS + 3] = 1.0
        return row
    values = dict(material.values, **{COLOR_PARAMETER[material.model]: np.ones(3)})
    return replace(material, values=values).row


def is_anisotropic(material):
    """Whether the material needs a tangent frame."""
    return material.model == "disney" and material.values["anisotropic"] > 0.0


class ShadingTables:
    """The scene's material table, lights and lighting frames as flat arrays for the kernels.

    The material table is built once per scene: ``model`` (M,) int32 (ids of
    :mod:`castline.shading.models`; None when every material is classic, so
    the kernels run the classic model only), ``params``
    (M, ROW_WIDTH) float64 (each model's column layout) and ``constant_eye``
    (M,) float64.  ``textures`` reuses a :class:`TextureTable` of the same
    scene (else one is built).
    """

    def __init__(self, scene, textures=None):
        names = list(scene.materials)
        materials = [scene.materials[n] for n in names]
        model = np.array([models.MODEL_IDS[m.model] for m in materials], np.int32)
        self.model = None if (model == models.CLASSIC).all() else model
        self.params = np.stack([material_row(m) for m in materials])
        self.constant_eye = np.array([float(m.eye == "constant") for m in materials])
        self.anisotropic = any(is_anisotropic(m) for m in materials)
        frames = frames_for_objects(scene)
        self.objects = np.array([[names.index(o.material), *f.eye_point, *f.eye_direction,
                                  float(f.space_from_world is IDENTITY)]
                                 for o, f in zip(scene.objects, frames)])
        self.space_from_world = np.stack([f.space_from_world.matrix for f in frames])
        self.normal_matrix = np.stack([f.space_from_world.normal_matrix() for f in frames])
        n_lights = len(scene.lights)
        self.light_dirs = np.stack([f.light_dirs.reshape(n_lights, 3) for f in frames])
        self.light_colors = frames[0].light_colors.reshape(n_lights, 3)
        self.ambient = frames[0].ambient
        self.object_mode = np.array([MODES[scene.materials[o.material].shading] for o in scene.objects],
                                    dtype=np.int32)
        self.textures = textures if textures is not None else TextureTable(scene)
        colored = self.textures.slots[:, 0] >= 0
        self.corner_params = np.stack([unit_color_row(m) if t else material_row(m)
                                       for m, t in zip(materials, colored)])
        self.needs_frames = self.anisotropic or bool((self.textures.slots[:, 2:4] >= 0).any())

    def args(self, params=None):
        """The kernels' material and light arguments; ``params`` replaces the material rows (corner shading)."""
        return (self.model, self.params if params is None else params, self.constant_eye, self.objects,
                self.space_from_world, self.normal_matrix, self.light_dirs, self.light_colors, self.ambient)

    def core(self, params=None):
        """The tables as the core takes them (``castline._core.Lighting``: views of these arrays)."""
        model, *arrays = self.args(params)
        return _core.Lighting(model, *(np.ascontiguousarray(a, np.float64) for a in arrays))


class Shader:
    """Shades samples of one scene with its materials.

    Flat and Gouraud objects need the set of visible faces before any sample
    can be shaded (their colours are computed per face or corner, once); a
    scene of Phong objects only does not, so its samples can be shaded in
    independent ranges as soon as visibility delivers them (``streamable``).
    """

    def __init__(self, scene, world, textures=None, environment=None, *, traced=False):
        """``environment``: the scene's :class:`EnvironmentTable` where the plan runs the environment pass, else
        None; ``traced``: the ray caster traces reflection and refraction, so the maps leave them out (and
        flat and Gouraud colours are shaded for every face, since traced rays see faces the camera does not)."""
        self.world = world
        self.tables = ShadingTables(scene, textures)
        # dp/du, dp/dv per face, only for anisotropic materials (their tangent) and bump and normal maps
        self.frames = face_uv_derivatives(world) if self.tables.needs_frames else np.zeros((0, 6))
        self.face_tangent = np.ascontiguousarray(self.frames[:, :3])
        # texture footprints: a pixel's derivatives shrunk to one sample's share (as pbrt scales ray differentials)
        self.footprint = 1.0 / np.sqrt(scene.render.pattern.count)
        self.screen = scene.render.interpolation == "screen"
        self.w_vertex = clip_w(world, scene.camera) if self.screen else np.ones(1)
        self.background = np.asarray(scene.render.background, float)
        self.threads = scene.render.threads
        self.per_face_modes = sorted(set(self.tables.object_mode.tolist()) - {MODES["phong"]})
        self.all_faces = traced  # traced rays may see faces the camera does not
        self.face_slot = np.zeros(0, np.int64)
        self.corner_colors = np.zeros((0, 3, 3))
        # the environment pass (background along each ray, reflection and refraction maps), where the plan runs it
        self.environment = environment
        self.responses = response_rows(scene, traced=traced)
        camera = scene.camera
        self.rays = (camera.width, camera.height, *scene.render.pattern.kernel_arguments(camera.pixel_center),
                     np.ascontiguousarray(camera.screen_from_world.inverse), AIM_DEPTH)
        # the core's views of the tables, built once
        self.mesh = _core.ShadingMesh(self.tables.object_mode, world.face_offset, world.faces, world.normals,
                                      world.face_normals, self.frames, world.uvs, self.w_vertex, self.screen)
        self.lighting = self.tables.core()
        self.texture_table = self.tables.textures.core() if self.tables.textures.specs else None
        self.environment_table = environment.core() if environment is not None else None

    @property
    def streamable(self):
        return not self.per_face_modes

    def shade(self, samples, out):
        """Colour every sample (background where nothing was hit) into ``out`` (n, 3)."""
        if self.per_face_modes:  # shade the visible faces (flat) or their corners (Gouraud) first
            self._shade_visible_faces(samples)
        run_chunks(lambda lo, hi: self._run(samples, out, lo, hi), samples.count, threads=self.threads)

    def shade_every_face(self):
        """Shade the faces (flat) or corners (Gouraud) of every face of those modes, not only the visible ones,
        so :meth:`shade_range` colours any samples of them (a frame drawn in bands, :mod:`castline.bands`)."""
        if self.per_face_modes:
            self._shade_visible_faces(None)

    def shade_range(self, samples, out, lo, hi, *, first=0):
        """Colour samples ``lo:hi`` on the calling thread (``streamable`` scenes only); ``samples`` are the
        frame's from sample ``first`` on (a band of it, :mod:`castline.bands`)."""
        self._run(samples, out, lo, hi, first=first)

    def shade_rays(self, samples, directions, eye_points, out):
        """Colour the hits of secondary rays (the ray caster's traced reflections and refractions) into ``out``.

        Parameters
        ----------
        samples : SurfaceSamples
            Hits of (k,) rays (misses are the caller's).
        directions, eye_points : (k, 3) float64
            Each ray's unit direction and its origin, the eye its hit is shaded for.
        out : (k, 3) float64
        """
        self._run(samples, out, 0, samples.count, directions=directions, eye_points=eye_points)

    def _run(self, samples, out, lo, hi, *, directions=np.zeros((0, 3)), eye_points=np.zeros((0, 3)), first=0):
        derivatives = samples.bary_derivatives
        # without textures (texture_table None) no texture code runs; eye_points (0, 3): camera samples
        _core.shade_samples(self.mesh, self.lighting, self.texture_table, self.footprint, samples.object_id[lo:hi],
                            samples.prim_id[lo:hi], samples.bary[lo:hi], samples.world_position[lo:hi], eye_points,
                            derivatives[lo:hi] if len(derivatives) else derivatives, self.face_slot,
                            self.corner_colors, self.background, out[lo:hi])
        if self.environment is not None:
            _core.add_environment(self.mesh, self.tables.objects, self.responses, self.environment_table, first + lo,
                                  samples.object_id[lo:hi], samples.prim_id[lo:hi], samples.bary[lo:hi], directions,
                                  *self.rays, out[lo:hi])

    def _shade_visible_faces(self, samples):
        world, tables = self.world, self.tables
        self.face_slot = np.full(len(world.faces), -1, np.int64)
        blocks = []
        for mode in self.per_face_modes:
            visible = (np.flatnonzero(tables.object_mode[world.face_object] == mode)
                       if self.all_faces or samples is None else _visible_faces(samples, tables, world, mode))
            self.face_slot[visible] = np.arange(len(visible)) + sum(len(b) for b in blocks)
            blocks.append(_flat_colors(world, tables, visible, self.face_tangent) if mode == MODES["flat"]
                          else _corner_colors(world, tables, visible, self.face_tangent))
        self.corner_colors = np.concatenate(blocks)


def shade_scene(scene, world, samples, out):
    """Write the colour of every sample (the background where nothing was hit) into ``out``.

    Parameters
    ----------
    scene : Scene
    world : WorldMesh
    samples : SurfaceSamples
    out : (n, 3) float32 or float64
    """
    Shader(scene, world).shade(samples, out)


def _visible_faces(samples, tables, world, mode):
    marked = np.zeros(len(world.faces), np.bool_)
    _core.mark_faces(samples.object_id, samples.prim_id, tables.object_mode, world.face_offset, mode, marked)
    return np.flatnonzero(marked)


def _shade(tables, points, normals, tangents, obj):
    """Corner or face colours; colour-textured materials with their colour set to 1 (see :func:`unit_color_row`)."""
    colors = np.empty((len(points), 3))
    _core.shade_points(tables.core(tables.corner_params), np.ascontiguousarray(points, np.float64),
                       np.ascontiguousarray(normals, np.float64), np.ascontiguousarray(tangents, np.float64),
                       np.ascontiguousarray(obj, np.int32), colors)
    return colors


def _tangents(face_tangent, faces, repeat=1):
    """Tangent guesses for points of ``faces`` (each repeated): dp/du, or zeros when none is needed."""
    if len(face_tangent) == 0:
        return np.zeros((len(faces) * repeat, 3))
    return np.repeat(face_tangent[faces], repeat, axis=0)


def _flat_colors(world, tables, faces, face_tangent):
    """(m, 3, 3): one colour per face at its centroid, repeated for the three corners."""
    corners = world.faces[faces]
    normal = world.face_normals[faces].copy()
    flip = np.einsum("ij,ij->i", normal, world.normals[corners].sum(axis=1)) < 0
    normal[flip] *= -1.0  # the geometric normal on the side of the vertex normals
    colors = _shade(tables, world.positions[corners].mean(axis=1), normal, _tangents(face_tangent, faces),
                    world.face_object[faces])
    return np.repeat(colors[:, None, :], 3, axis=1)


def _corner_colors(world, tables, faces, face_tangent):
    """(m, 3, 3): each face corner shaded with its vertex normal (geometric if none)."""
    corners = world.faces[faces].ravel()
    normals = world.normals[corners]
    missing = ~np.repeat(world.has_normals[world.face_object[faces]], 3)
    normals[missing] = np.repeat(world.face_normals[faces], 3, axis=0)[missing]
    obj = np.repeat(world.face_object[faces], 3)
    return _shade(tables, world.positions[corners], normals, _tangents(face_tangent, faces, 3), obj).reshape(-1, 3, 3)

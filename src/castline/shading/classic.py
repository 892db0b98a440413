"""The classic model of the note (HW4) in its three modes: flat, Gouraud, Phong.

* flat: one colour per face, shaded at the face centroid with the geometric
  normal (turned to the side of the vertex normals when the mesh has them);
* gouraud: shaded at each face corner with the vertex normal, colours
  interpolated per sample;
* phong: normals interpolated and shaded per sample.

Only the faces, corners or samples that are actually visible are shaded.
"""

import numpy as np

from castline.shading import _kernels
from castline.shading.interpolate import interpolate, interpolate_normals
from castline.shading.lights import frames_for_objects


def _material_table(scene):
    names = list(scene.materials)
    ms = [scene.materials[n] for n in names]
    return {
        "ka": np.array([m.ka for m in ms]), "kd": np.array([m.kd for m in ms]),
        "ks": np.array([m.ks for m in ms]), "spec": np.array([m.spec for m in ms], dtype=np.float64),
        "eye_constant": np.array([m.eye == "constant" for m in ms]),
        "object_material": np.array([names.index(o.material) for o in scene.objects], dtype=np.int32),
    }


def _shade(frame, table, points, normals, material):
    out = np.empty((len(points), 3))
    _kernels.classic_model(
        np.ascontiguousarray(frame.points(points)), np.ascontiguousarray(frame.normals(normals)),
        material, table["ka"], table["kd"], table["ks"], table["spec"], table["eye_constant"],
        frame.eye_point, frame.eye_direction, frame.light_dirs, frame.light_colors, frame.ambient, out)
    return out


def shade_classic(scene, world, samples, face, weights, *, frames=None):
    """Colours of the visible samples.

    Parameters
    ----------
    scene : Scene
    world : WorldMesh
    samples : SurfaceSamples
    face : (h,) int64
        Global face of each *visible* sample (``samples.hit`` order).
    weights : (h, 3) float64
        Attribute weights of those samples (see ``attribute_weights``).
    frames : list of LightingFrame, optional
        Per object; computed from the scene when omitted.

    Returns
    -------
    (h, 3) float64 colours in [0, 1].
    """
    frames = frames or frames_for_objects(scene)
    table = _material_table(scene)
    object_id = samples.object_id[samples.hit]
    points = samples.world_position[samples.hit]
    colors = np.zeros((len(face), 3))
    shading_of_object = [scene.materials[o.material].shading for o in scene.objects]
    # Objects sharing a lighting frame and a shading mode are shaded in one call.
    groups = {}
    for k, mode in enumerate(shading_of_object):
        groups.setdefault((id(frames[k]), mode), []).append(k)
    for (_, mode), members in groups.items():
        select = np.isin(object_id, members)
        if not select.any():
            continue
        frame = frames[members[0]]
        f, w = face[select], weights[select]
        material = table["object_material"][object_id[select]]
        if mode == "phong":
            normals = interpolate_normals(world, f, w)
            colors[select] = _shade(frame, table, points[select], normals, material)
        elif mode == "flat":
            unique, inverse = np.unique(f, return_inverse=True)
            centroid = world.positions[world.faces[unique]].mean(axis=1)
            normal = world.face_normals[unique].copy()
            vertex_mean = world.normals[world.faces[unique]].sum(axis=1)
            flip = np.einsum("ij,ij->i", normal, vertex_mean) < 0
            normal[flip] *= -1.0
            face_material = table["object_material"][world.face_object[unique]]
            colors[select] = _shade(frame, table, centroid, normal, face_material)[inverse]
        else:  # gouraud: shade each visible face's three corners, blend per sample
            unique, inverse = np.unique(f, return_inverse=True)
            corner_vertex = world.faces[unique].ravel()
            corner_normal = world.normals[corner_vertex]
            has = world.has_normals[world.face_object[unique]]
            missing = np.repeat(~has, 3)
            corner_normal[missing] = np.repeat(world.face_normals[unique], 3, axis=0)[missing]
            corner_material = np.repeat(table["object_material"][world.face_object[unique]], 3)
            corner_color = _shade(frame, table, world.positions[corner_vertex], corner_normal,
                                  corner_material)
            local_faces = np.arange(3 * len(unique), dtype=np.int32).reshape(-1, 3)
            colors[select] = interpolate(corner_color, local_faces, inverse, w)
    return colors

"""All objects' triangles in world space, concatenated once per render.

Both pipelines read this: Embree builds its meshes from it, the rasterizer
projects it, shading interpolates its attributes.  A global face index is
``face_offset[object_id] + prim_id``.

Two conventions both pipelines take from here, so they cannot drift apart:

* Winding: the front side of a face is where ``cross(p1 - p0, p2 - p0)`` of
  its *world* corners points.  A mirroring transform (det < 0) would turn a
  closed mesh inside out, so its faces are stored with corners 1 and 2
  swapped: front stays outside.
* Dropped faces (:func:`dropped_faces`): a face with no area, and a back face
  of a closed object (the eye on the back side of its plane), are removed
  before either pipeline sees them.  Seen from one centre of projection a
  face's side is the same for every ray, so this per-face test is exactly
  back-face culling, in world space and in float64, shared by the Embree
  scene and the rasterizer's vertex stage.  With the eye inside a closed
  object, both pipelines therefore see none of its faces.
"""

import numpy as np

from castline import _core
from castline.records import record
from castline.threads import thread_count

# A face whose doubled area is below this fraction of its longest edge squared has no area: its
# corners are collinear up to float64 rounding (aspect ratio beyond 1e12).
DEGENERATE_AREA = 1e-12


@record
class WorldMesh:
    """Concatenated world-space geometry of a scene.

    Attributes
    ----------
    positions : (V, 3) float64
    faces : (F, 3) int32
        Global vertex indices.
    normals : (V, 3) float64
        Unit vertex normals; for objects without normals, zeros (the shading
        code falls back to the geometric normal).
    face_normals : (F, 3) float64
        Unit geometric normals ``cross(p1 - p0, p2 - p0)``; zero for degenerate faces.
    degenerate : (F,) bool
        Faces with no area (see ``DEGENERATE_AREA``).
    face_object : (F,) int32
        Object index of each face.
    face_offset : (O + 1,) int64
        First global face of each object.
    vertex_offset : (O + 1,) int64
        First global vertex of each object.
    has_normals : (O,) bool
    uvs : (V, 2) float64
        Texture coordinates; zeros for objects without them.
    has_uvs : (O,) bool
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    face_normals: np.ndarray
    face_object: np.ndarray
    face_offset: np.ndarray
    vertex_offset: np.ndarray
    has_normals: np.ndarray
    degenerate: np.ndarray
    uvs: np.ndarray
    has_uvs: np.ndarray

    def object_faces(self, k):
        """(m, 3) int32 faces of object ``k`` with *local* vertex indices."""
        lo, hi = self.face_offset[k], self.face_offset[k + 1]
        return self.faces[lo:hi] - self.vertex_offset[k]

    def object_positions(self, k):
        return self.positions[self.vertex_offset[k]:self.vertex_offset[k + 1]]

    def global_face(self, object_id, prim_id):
        """(n,) int64 global face index of hits; -1 where ``object_id < 0``."""
        index = self.face_offset[np.maximum(object_id, 0)] + prim_id
        return np.where(object_id >= 0, index, -1)


def build_world(scene):
    """Transform every object of ``scene`` to world space and concatenate."""
    positions, faces, normals, face_object, has_normals, uvs = [], [], [], [], [], []
    vertex_offset, face_offset = [0], [0]
    for k, obj in enumerate(scene.objects):
        p = obj.world_positions()
        n = obj.world_normals()
        positions.append(p)
        normals.append(np.zeros_like(p) if n is None else n)
        has_normals.append(n is not None)
        uvs.append(np.zeros((len(p), 2)) if obj.mesh.uvs is None else obj.mesh.uvs)
        local = obj.mesh.faces.astype(np.int64)
        if np.linalg.det(obj.world_from_model.matrix[:3, :3]) < 0:  # a mirror: keep the front outside
            local = local[:, [0, 2, 1]]
        faces.append(local + vertex_offset[-1])
        face_object.append(np.full(len(obj.mesh.faces), k, dtype=np.int32))
        vertex_offset.append(vertex_offset[-1] + len(p))
        face_offset.append(face_offset[-1] + len(obj.mesh.faces))
    # row-major, as the core's kernels take them (a mirrored object's reordered faces come column-major)
    positions = np.ascontiguousarray(np.concatenate(positions), np.float64)
    faces = np.ascontiguousarray(np.concatenate(faces), np.int32)
    face_normals, degenerate = np.empty((len(faces), 3)), np.empty(len(faces), np.bool_)
    _core.face_geometry(positions, faces, DEGENERATE_AREA, face_normals, degenerate, thread_count())
    return WorldMesh(positions, faces, np.concatenate(normals), face_normals,
                     np.concatenate(face_object), np.array(face_offset), np.array(vertex_offset),
                     np.array(has_normals), degenerate, np.concatenate(uvs),
                     np.array([o.mesh.uvs is not None for o in scene.objects]))


def dropped_faces(world, camera, closed):
    """Faces neither pipeline draws: no area, or a back face of a closed object.

    Parameters
    ----------
    world : WorldMesh
    camera : CameraModel
        Its centre of projection decides which side of each face is seen.
    closed : (O,) bool
        Objects whose back faces are culled.

    Returns
    -------
    (F,) bool
    """
    out = np.empty(len(world.faces), np.bool_)
    _core.dropped_faces(world.positions, world.faces, world.face_normals, world.degenerate, world.face_object,
                        np.ascontiguousarray(closed, np.bool_), np.ascontiguousarray(camera.eye_world, np.float64), out,
                        thread_count())
    return out

"""All objects' triangles in world space, concatenated once per render.

Both pipelines read this: Embree builds its meshes from it, the rasterizer
projects it, shading interpolates its attributes.  A global face index is
``face_offset[object_id] + prim_id``.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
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
    face_object : (F,) int32
        Object index of each face.
    face_offset : (O + 1,) int64
        First global face of each object.
    vertex_offset : (O + 1,) int64
        First global vertex of each object.
    has_normals : (O,) bool
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    face_normals: np.ndarray
    face_object: np.ndarray
    face_offset: np.ndarray
    vertex_offset: np.ndarray
    has_normals: np.ndarray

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
    positions, faces, normals, face_object, has_normals = [], [], [], [], []
    vertex_offset, face_offset = [0], [0]
    for k, obj in enumerate(scene.objects):
        p = obj.world_positions()
        n = obj.world_normals()
        positions.append(p)
        normals.append(np.zeros_like(p) if n is None else n)
        has_normals.append(n is not None)
        faces.append(obj.mesh.faces.astype(np.int64) + vertex_offset[-1])
        face_object.append(np.full(len(obj.mesh.faces), k, dtype=np.int32))
        vertex_offset.append(vertex_offset[-1] + len(p))
        face_offset.append(face_offset[-1] + len(obj.mesh.faces))
    positions = np.concatenate(positions)
    faces = np.concatenate(faces).astype(np.int32)
    v0, v1, v2 = (positions[faces[:, i]] for i in range(3))
    cross = np.cross(v1 - v0, v2 - v0)
    length = np.linalg.norm(cross, axis=1, keepdims=True)
    face_normals = np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)
    return WorldMesh(positions, faces, np.concatenate(normals), face_normals,
                     np.concatenate(face_object), np.array(face_offset), np.array(vertex_offset),
                     np.array(has_normals))

"""Traced reflection and refraction (``[render] environment = "trace"``): the exact counterpart of the maps.

From every hit of a material that reflects or refracts, rays follow R and T
through the scene with Embree, so objects reflect each other and light
refracts through a mesh and out again.  At each interface the rules of
:mod:`castline.shading.environment_shading` hold, with the medium tracked by
the side of the hit: a ray arriving against the interpolated normal enters
(eta = 1 / ior), one arriving along it leaves (eta = ior); total internal
reflection sends the refracted share along R (Schlick's F is then 1).  Each
hit adds its throughput times its own shading (the model, for the ray's
origin as the eye, and its irradiance term), each miss env(d).  A ray stops
after ``render.trace_depth`` bounces, or when its throughput falls below
:data:`MIN_THROUGHPUT` (both bound the error: the dropped share is at most
the throughput left).  Different indices per channel split the refracted
ray into one ray per channel (chromatic aberration).

New rays start :data:`OFFSET` x the scene's size off the surface, on the
side they leave, so they do not hit the face they start on (Embree works in
float32).
"""

import numpy as np

from castline._numba import kernel
from castline.raycast.trace import camera_rays
from castline.sampling import sample_positions
from castline.shading.context import MATERIAL
from castline.shading.environment import reflect, refract
from castline.shading.environment_shading import FRESNEL, IOR, REFLECT, REFRACT, response_rows, schlick
from castline.surface import SurfaceSamples
from castline.threads import run_chunks

MIN_THROUGHPUT = 1e-4
OFFSET = 1e-5
FLAT = 0  # the shader's mode id of flat shading


@kernel
def spawn_rays(points, directions, normals, rows, throughput, owner, offset, origins_out, directions_out,
               throughput_out, owner_out):
    """The reflected and refracted rays of (m,) hits; returns how many of the 4 m output rows it wrote.

    ``normals`` are the unit interpolated normals (not turned), ``rows`` each
    hit's response row; ``throughput`` (m, 3) and ``owner`` (m,) (the camera
    sample) carry over, multiplied by the interface's weights.
    """
    count = 0
    for q in range(points.shape[0]):
        ex, ey, ez = -directions[q, 0], -directions[q, 1], -directions[q, 2]
        nx, ny, nz = normals[q, 0], normals[q, 1], normals[q, 2]
        c = nx * ex + ny * ey + nz * ez
        entering = c >= 0.0
        if not entering:
            nx, ny, nz, c = -nx, -ny, -nz, -c
        row = rows[q]
        rx, ry, rz = reflect(ex, ey, ez, nx, ny, nz)
        fresnel = row[FRESNEL] != 0.0
        weights = np.zeros(3)
        for k in range(3):
            n_from, n_to = (1.0, row[IOR + k]) if entering else (row[IOR + k], 1.0)
            weights[k] = row[REFLECT + k] * (schlick(c, n_from, n_to) if fresnel else 1.0)
        count = _emit(points[q], rx, ry, rz, nx, ny, nz, offset, throughput[q], weights, owner[q], origins_out,
                      directions_out, throughput_out, owner_out, count)
        for k in range(3):
            if row[REFRACT + k] == 0.0 or (k > 0 and row[IOR + k] == row[IOR + k - 1]):
                continue
            n_from, n_to = (1.0, row[IOR + k]) if entering else (row[IOR + k], 1.0)
            tx, ty, tz, transmitted = refract(ex, ey, ez, nx, ny, nz, n_from / n_to)
            weights[:] = 0.0
            for j in range(k, 3):  # the channels sharing this index
                if row[IOR + j] == row[IOR + k]:
                    weights[j] = row[REFRACT + j] * ((1.0 - schlick(c, n_from, n_to)) if fresnel else 1.0)
            side = 1.0 if not transmitted else -1.0  # a transmitted ray leaves from the far side
            count = _emit(points[q], tx, ty, tz, side * nx, side * ny, side * nz, offset, throughput[q], weights,
                          owner[q], origins_out, directions_out, throughput_out, owner_out, count)
    return count


@kernel
def _emit(point, dx, dy, dz, sx, sy, sz, offset, carried, weights, owner, origins, directions, throughput, owners,
          count):
    """Append one ray from ``point`` + offset (sx, sy, sz) along d with throughput carried x weights."""
    tr, tg, tb = carried[0] * weights[0], carried[1] * weights[1], carried[2] * weights[2]
    if max(tr, tg, tb) < MIN_THROUGHPUT:
        return count
    origins[count, 0], origins[count, 1], origins[count, 2] = (point[0] + offset * sx, point[1] + offset * sy,
                                                               point[2] + offset * sz)
    length = np.sqrt(dx * dx + dy * dy + dz * dz)
    directions[count, 0], directions[count, 1], directions[count, 2] = dx / length, dy / length, dz / length
    throughput[count, 0], throughput[count, 1], throughput[count, 2] = tr, tg, tb
    owners[count] = owner
    return count + 1


class TracedEnvironment:
    """Adds traced reflection and refraction to the camera samples' colours (ray caster, ``trace`` mode).

    Parameters
    ----------
    scene : Scene
    prepared : Prepared
        Its ``embree_all`` (every face, none culled) traces the secondary rays.
    shader : Shader
        Built with ``traced = True`` (its own maps leave reflection and refraction out).
    """

    def __init__(self, scene, prepared, shader):
        self.scene, self.world, self.shader = scene, prepared.world, shader
        self.embree = prepared.embree_all
        self.environment = shader.environment
        self.responses = response_rows(scene)
        self.material = shader.tables.objects[:, MATERIAL].astype(np.int64)
        extent = self.world.positions.max(axis=0) - self.world.positions.min(axis=0)
        self.offset = OFFSET * max(float(np.linalg.norm(extent)), 1e-30)

    def add(self, samples, colors):
        """Add the traced share of every camera sample to ``colors`` (n, 3)."""
        scene = self.scene
        camera = scene.camera
        hits = np.flatnonzero(samples.object_id >= 0)
        rows = self.responses[self.material[samples.object_id[hits]]]
        hits = hits[rows[:, REFLECT:REFRACT + 3].any(axis=1)]
        if not len(hits):
            return
        positions = sample_positions(scene.render.pattern, camera.width, camera.height, camera.pixel_center).reshape(-1, 2)
        _, directions = camera_rays(camera, positions[hits])
        face = self.world.face_offset[samples.object_id[hits]] + samples.prim_id[hits]
        rays = self._spawn(samples.world_position[hits], directions, self._normals(face, samples.bary[hits]),
                           samples.object_id[hits], np.ones((len(hits), 3)), hits)
        total = np.zeros((len(colors), 3))
        for _ in range(scene.render.trace_depth):
            if not len(rays[0]):
                break
            rays = self._bounce(rays, total)
        colors += total

    def _bounce(self, rays, total):
        """Trace one generation of rays in chunks on worker threads; add what they see (x throughput) to ``total``.

        Returns the next generation, in the order of the rays that spawned it (independent of the thread count).
        """
        origins, directions, throughput, owner = rays
        seen = np.empty((len(origins), 3))
        spawned = {}

        def task(lo, hi):
            seen[lo:hi], spawned[lo] = self._trace(origins[lo:hi], directions[lo:hi], throughput[lo:hi],
                                                   owner[lo:hi])

        run_chunks(task, len(origins), threads=self.scene.render.threads, chunk=1 << 14)
        for c in range(3):
            total[:, c] += np.bincount(owner, weights=throughput[:, c] * seen[:, c], minlength=len(total))
        parts = [spawned[lo] for lo in sorted(spawned)]
        return tuple(np.concatenate([part[k] for part in parts]) for k in range(4))

    def _trace(self, origins, directions, throughput, owner):
        """(k, 3) radiance each ray sees (env on a miss, the hit's own shading), and the rays its hits spawn."""
        world = self.world
        geom, prim, u, v = self.embree.intersect(np.ascontiguousarray(origins - self.embree.origin, np.float32),
                                                 np.ascontiguousarray(directions, np.float32))
        seen = np.empty((len(origins), 3))
        miss = geom < 0
        seen[miss] = self.environment.lookup(directions[miss])
        hit = ~miss
        obj, prim = geom[hit].astype(np.int32), prim[hit].astype(np.int32)
        b1, b2 = u[hit].astype(np.float64), v[hit].astype(np.float64)
        bary = np.stack([1.0 - b1 - b2, b1, b2], axis=1)
        face = world.face_offset[obj] + prim
        points = np.einsum("ni,nij->nj", bary, world.positions[world.faces[face]])
        samples = SurfaceSamples(shape=(len(obj),), hit=np.ones(len(obj), bool), object_id=obj, prim_id=prim,
                                 bary=bary, screen_z=np.zeros(0, np.float32), world_position=points)
        local = np.zeros((len(obj), 3))
        self.shader.shade_rays(samples, np.ascontiguousarray(directions[hit]), np.ascontiguousarray(origins[hit]),
                               local)
        seen[hit] = local
        going = self.responses[self.material[obj]][:, REFLECT:REFRACT + 3].any(axis=1)
        return seen, self._spawn(points[going], directions[hit][going], self._normals(face[going], bary[going]),
                                 obj[going], throughput[hit][going], owner[hit][going])

    def _normals(self, face, bary):
        """(m, 3) unit interpolated vertex normals at the hits; the face normal for flat shading, or where they
        cancel or are missing."""
        world = self.world
        normals = np.einsum("ni,nij->nj", bary, world.normals[world.faces[face]])
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        obj = world.face_object[face]
        smooth = (length[:, 0] > 1e-12) & world.has_normals[obj] & (self.shader.tables.object_mode[obj] != FLAT)
        return np.where(smooth[:, None], normals / np.where(length > 0, length, 1.0), world.face_normals[face])

    def _spawn(self, points, directions, normals, obj, throughput, owner):
        m = len(points)
        origins, new_directions, new_throughput = np.empty((4 * m, 3)), np.empty((4 * m, 3)), np.empty((4 * m, 3))
        new_owner = np.empty(4 * m, np.int64)
        count = spawn_rays(np.ascontiguousarray(points), np.ascontiguousarray(directions, np.float64),
                           np.ascontiguousarray(normals), self.responses[self.material[obj]],
                           np.ascontiguousarray(throughput), np.ascontiguousarray(owner, np.int64), self.offset,
                           origins, new_directions, new_throughput, new_owner)
        return origins[:count], new_directions[:count], new_throughput[:count], new_owner[:count]

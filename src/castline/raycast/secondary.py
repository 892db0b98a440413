"""Traced reflection and refraction (``[render] environment = "trace"``): the exact counterpart of the maps.

From every hit of a material that reflects or refracts, rays follow R and T
through the scene with Embree, so objects reflect each other and light
refracts through a mesh and out again.  At each interface the weights of
:func:`castline.shading.environment_shading.interface_weights` hold, with the
medium told by the side of the geometric normal the ray arrives on: against
it the ray enters (eta = 1 / ior), along it the ray leaves (eta = ior).  R and
T take the shading normal (interpolated, the face's under flat shading).
Under total internal reflection T falls back to R: without ``fresnel`` the
refract weight goes along R; with it F = 1, so the reflect weight carries it
all.  Each hit adds its throughput times its own shading (the model with the
ray's origin as its eye -- flat and Gouraud faces keep the colours shaded for
the camera, textures are read at their finest level -- and its irradiance
term), each miss env(d) at the blur of the material it left.  A ray stops
after ``render.trace_depth`` bounces, or when its throughput falls below
:data:`MIN_THROUGHPUT`; throughputs above :data:`MAX_THROUGHPUT` (weights
above 1 compound over the bounces) are clipped there, so images stay finite.
Different indices per channel split the refracted ray into one ray per
channel (chromatic aberration).

New rays start off the surface, on the side they leave, by :data:`OFFSET`
times the hit's distance from the camera (Embree works in float32 relative
to it, so its rounding scales with that distance), so they do not hit the
face they start on.
"""

import numpy as np

from castline._numba import kernel
from castline.raycast.trace import camera_rays
from castline.sampling import offsets_at
from castline.shading._kernels import normal_rows
from castline.shading.context import MATERIAL
from castline.shading.shader import MODES
from castline.shading.environment import reflect, refract
from castline.shading.environment_shading import BLUR, IOR, REFLECT, REFRACT, interface_weights, response_rows
from castline.surface import SurfaceSamples
from castline.threads import run_chunks

MIN_THROUGHPUT = 1e-4
MAX_THROUGHPUT = 1e12
OFFSET = 1e-5
CHUNK = 1 << 14  # rays per task of a bounce


@kernel
def spawn_rays(points, directions, normals, geometric, rows, throughput, owner, camera, offset_floor, origins_out,
               directions_out, throughput_out, blur_out, owner_out):
    """The reflected and refracted rays of (m,) hits; returns how many of the 4 m output rows it wrote.

    ``points``, ``directions`` (m, 3): the hits and the unit directions of
    the rays that made them; ``normals`` their unit shading normals and
    ``geometric`` their face normals (neither turned); ``rows`` (m,
    RESPONSE_WIDTH) their materials' responses; ``throughput`` (m, 3) and
    ``owner`` (m,) (the camera sample) carry over, times the interface's
    weights.  Outputs: origins, directions, throughputs (4 m, 3), the blur of
    each new ray's lookup and its owner (4 m,).
    """
    weights = np.zeros(3)
    count = 0
    for q in range(points.shape[0]):
        ex, ey, ez = -directions[q, 0], -directions[q, 1], -directions[q, 2]
        gx, gy, gz = geometric[q, 0], geometric[q, 1], geometric[q, 2]
        entering = gx * ex + gy * ey + gz * ez >= 0.0
        if not entering:  # the outside of the face is where the ray came from: turn it there
            gx, gy, gz = -gx, -gy, -gz
        nx, ny, nz = normals[q, 0], normals[q, 1], normals[q, 2]
        c = nx * ex + ny * ey + nz * ez
        if c < 0.0:
            nx, ny, nz, c = -nx, -ny, -nz, -c
        p = points[q]
        offset = max(OFFSET * max(abs(p[0] - camera[0]), abs(p[1] - camera[1]), abs(p[2] - camera[2])),
                     offset_floor)
        row = rows[q]
        rx, ry, rz = reflect(ex, ey, ez, nx, ny, nz)
        for k in range(3):
            weights[k] = interface_weights(row, k, c, entering)[0]
        count = _emit(p, rx, ry, rz, gx, gy, gz, offset, throughput[q], weights, row[BLUR], owner[q], origins_out,
                      directions_out, throughput_out, blur_out, owner_out, count)
        for k in range(3):
            if row[REFRACT + k] == 0.0 or (k > 0 and row[IOR + k] == row[IOR + k - 1]):
                continue
            eta = 1.0 / row[IOR + k] if entering else row[IOR + k]
            tx, ty, tz, transmitted = refract(ex, ey, ez, nx, ny, nz, eta)
            weights[:] = 0.0
            for j in range(k, 3):  # the channels sharing this index
                if row[IOR + j] == row[IOR + k]:
                    weights[j] = interface_weights(row, j, c, entering)[1]
            side = -1.0 if transmitted else 1.0  # a transmitted ray leaves from the far side
            count = _emit(p, tx, ty, tz, side * gx, side * gy, side * gz, offset, throughput[q], weights, row[BLUR],
                          owner[q], origins_out, directions_out, throughput_out, blur_out, owner_out, count)
    return count


@kernel
def _emit(point, dx, dy, dz, sx, sy, sz, offset, carried, weights, blur, owner, origins, directions, throughput,
          blurs, owners, count):
    """Append one ray from ``point`` + offset (sx, sy, sz) along d with throughput carried x weights."""
    tr = min(carried[0] * weights[0], MAX_THROUGHPUT)
    tg = min(carried[1] * weights[1], MAX_THROUGHPUT)
    tb = min(carried[2] * weights[2], MAX_THROUGHPUT)
    if max(tr, tg, tb) < MIN_THROUGHPUT:
        return count
    origins[count, 0], origins[count, 1], origins[count, 2] = (point[0] + offset * sx, point[1] + offset * sy,
                                                               point[2] + offset * sz)
    length = np.sqrt(dx * dx + dy * dy + dz * dz)
    directions[count, 0], directions[count, 1], directions[count, 2] = dx / length, dy / length, dz / length
    throughput[count, 0], throughput[count, 1], throughput[count, 2] = tr, tg, tb
    blurs[count] = blur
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
        self.flat = shader.tables.object_mode == MODES["flat"]
        extent = self.world.positions.max(axis=0) - self.world.positions.min(axis=0)
        # the least offset: float32 rounding of a scene's coordinates near the camera
        self.offset_floor = OFFSET * 1e-6 * max(float(np.linalg.norm(extent)), 1e-30)

    def add(self, samples, colors):
        """Add the traced share of every camera sample to ``colors`` (n, 3)."""
        scene = self.scene
        camera = scene.camera
        hits = np.flatnonzero(samples.object_id >= 0)
        rows = self.responses[self.material[samples.object_id[hits]]]
        hits = hits[rows[:, REFLECT:REFRACT + 3].any(axis=1)]
        if not len(hits):
            return
        # the screen positions of the hit samples only (ordered (k, row, col)): grid point + offset
        per_frame = camera.width * camera.height
        sample, row, col = hits // per_frame, (hits % per_frame) // camera.width, hits % camera.width
        positions = np.stack([col, row], axis=1) + offsets_at(scene.render.pattern, camera.pixel_center, sample, col,
                                                              row, camera.width)
        _, directions = camera_rays(camera, positions)
        rays = self.spawn(samples.object_id[hits], samples.prim_id[hits], samples.bary[hits],
                           samples.world_position[hits], directions, np.ones((len(hits), 3)), hits)
        total = np.zeros((len(colors), 3))
        for _ in range(scene.render.trace_depth):
            if not len(rays[0]):
                break
            rays = self._bounce(rays, total)
        colors += total

    def _bounce(self, rays, total):
        """Trace one generation of rays in chunks on worker threads; add what they see (x throughput) to ``total``.

        ``rays`` = origins, directions, throughputs (k, 3), blurs and owners (k,).  Returns the next
        generation, in the order of the rays that spawned it (independent of the thread count).
        """
        throughput, owner = rays[2], rays[4]
        seen = np.empty((len(owner), 3))
        spawned = {}

        def task(lo, hi):
            seen[lo:hi], spawned[lo] = self._trace(*(r[lo:hi] for r in rays))

        run_chunks(task, len(owner), threads=self.scene.render.threads, chunk=CHUNK)
        for c in range(3):
            total[:, c] += np.bincount(owner, weights=throughput[:, c] * seen[:, c], minlength=len(total))
        parts = [spawned[lo] for lo in sorted(spawned)]
        return tuple(np.concatenate([part[k] for part in parts]) for k in range(5))

    def _trace(self, origins, directions, throughput, blur, owner):
        """(k, 3) radiance each ray sees (env on a miss, the hit's own shading), and the rays its hits spawn."""
        world = self.world
        geom, prim, u, v = self.embree.intersect(np.ascontiguousarray(origins - self.embree.origin, np.float32),
                                                 np.ascontiguousarray(directions, np.float32))
        seen = np.empty((len(origins), 3))
        miss = geom < 0
        seen[miss] = self.environment.lookup(directions[miss], blur[miss])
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
        return seen, self.spawn(obj[going], prim[going], bary[going], points[going], directions[hit][going],
                                 throughput[hit][going], owner[hit][going])

    def spawn(self, obj, prim, bary, points, directions, throughput, owner):
        """The next rays of (m,) hits (objects, primitives, barycentrics, points, arriving directions)."""
        world, shader = self.world, self.shader
        m = len(points)
        face = world.face_offset[obj] + prim
        normals = np.empty((m, 3))
        normal_rows(face, bary, self.flat[obj], world.faces, world.normals, world.face_normals, shader.w_vertex,
                    shader.screen, normals)
        out = (np.empty((4 * m, 3)), np.empty((4 * m, 3)), np.empty((4 * m, 3)), np.empty(4 * m),
               np.empty(4 * m, np.int64))
        count = spawn_rays(np.ascontiguousarray(points), np.ascontiguousarray(directions, np.float64), normals,
                           np.ascontiguousarray(world.face_normals[face]), self.responses[self.material[obj]],
                           np.ascontiguousarray(throughput), np.ascontiguousarray(owner, np.int64),
                           self.embree.origin, self.offset_floor, *out)
        return tuple(array[:count] for array in out)

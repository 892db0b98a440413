"""Both pipelines on one scene: images, a difference image, and where and why they differ.

A sample where the two visibility results disagree (hit or primitive) is an
*edge tie* when its position lies within :data:`TIE_PIXELS` of an edge of
either candidate triangle: the rasterizer snaps corners to 1/256 pixel (so
its edges move by up to 1/512 pixel) and Embree has no fill rule, so such
samples may legitimately go either way.
"""

from dataclasses import dataclass

import numpy as np

from castline.render import Prepared, render
from castline.sampling import sample_positions

TIE_PIXELS = 1.0 / 256.0
# A pixel "differs" when it would differ in an 8-bit image: by more than half a step.
PIXEL_THRESHOLD = 0.5 / 255.0


@dataclass
class Comparison:
    """Two renders of one scene and their differences.

    Attributes
    ----------
    raycast, raster : RenderResult
    difference : (height, width, 3) float32
        ``|raster - raycast|`` per pixel.
    differing_samples : int
        Samples whose hit or (object, primitive) differ.
    tie_samples : int
        Of those, samples within TIE_PIXELS of an edge of either triangle.
    differing_pixels : int
        Pixels whose difference exceeds PIXEL_THRESHOLD in some channel.
    max_difference : float
    """

    raycast: object
    raster: object
    difference: np.ndarray
    differing_samples: int
    tie_samples: int
    differing_pixels: int
    max_difference: float

    @property
    def tie_share(self):
        return self.tie_samples / self.differing_samples if self.differing_samples else 1.0

    def summary(self):
        total = self.raycast.samples.count
        return (f"{self.differing_samples} of {total} samples differ in visibility "
                f"({self.tie_samples} edge ties, {self.tie_share:.0%}); "
                f"{self.differing_pixels} pixels differ by more than half an 8-bit step, max difference {self.max_difference:.4g}")


def edge_distance(world, camera, face, positions):
    """Screen distance (pixels) from each position to the nearest edge of its face.

    Parameters
    ----------
    face : (m,) int64 global faces; -1 gives inf
    positions : (m, 2) float64 screen positions

    Returns
    -------
    (m,) float64; inf where the face is -1 or has a corner behind the eye.
    """
    out = np.full(len(face), np.inf)
    valid = face >= 0
    if not valid.any():
        return out
    corners = world.positions[world.faces[face[valid]]]                  # (m, 3, 3)
    m = camera.screen_from_world.matrix
    h = corners @ m[[0, 1, 3], :3].T + m[[0, 1, 3], 3]                   # (m, 3, 3): x, y, w
    in_front = (h[..., 2] > 0).all(axis=1)
    xy = h[..., :2] / np.where(h[..., 2:3] > 0, h[..., 2:3], 1.0)
    p = positions[valid][:, None, :]
    a, b = xy, np.roll(xy, -1, axis=1)
    ab = b - a
    t = np.clip(np.einsum("mij,mij->mi", p - a, ab) / np.maximum(np.einsum("mij,mij->mi", ab, ab), 1e-300), 0, 1)
    dist = np.linalg.norm(p - (a + t[..., None] * ab), axis=2).min(axis=1)
    out[valid] = np.where(in_front, dist, np.inf)
    return out


def compare_pipelines(scene, *, progress=None):
    """Render ``scene`` with the ray caster and a rasterizer and measure the difference.

    Parameters
    ----------
    scene : Scene
        Its ``render.raster`` picks the rasterizer's traversal.

    Returns
    -------
    Comparison
    """
    prepared = Prepared(scene)
    ray = render(scene, pipeline="raycast", prepared=prepared, progress=progress)
    ras = render(scene, pipeline="scanline", prepared=prepared)
    a, b = ray.samples, ras.samples
    world = prepared.world
    differ = (a.hit != b.hit) | (a.object_id != b.object_id) | (a.prim_id != b.prim_id)
    index = np.flatnonzero(differ)
    camera = scene.camera
    positions = sample_positions(scene.render.pattern, camera.width, camera.height,
                                 camera.pixel_center).reshape(-1, 2)[index]
    near_edge = np.minimum(
        edge_distance(world, camera, world.global_face(a.object_id[index], a.prim_id[index]), positions),
        edge_distance(world, camera, world.global_face(b.object_id[index], b.prim_id[index]), positions))
    difference = np.abs(ras.image - ray.image)
    return Comparison(ray, ras, difference, int(differ.sum()), int((near_edge <= TIE_PIXELS).sum()),
                      int((difference.max(axis=2) > PIXEL_THRESHOLD).sum()), float(difference.max()))

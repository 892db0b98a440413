"""The note's "orbit a model about a point": ``[orbit]`` and ``castline render --orbit N``.

Frame ``k`` of ``frames`` turns the camera (``target = "camera"``: its
position, look-at point and up vector) or every object (``"model"``: each
``world_from_model`` composed with the turn, so the turn acts in world space
after the object's own stack) by ``360 k / frames`` degrees about the line
through ``center`` along ``axis``, counter-clockwise seen from the axis' tip
(the right-hand rule, as ``rotate_x/y/z`` turn).  Image-space lights keep
their place in image space, world-space lights stay put.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np

from castline.camera import Transform, translation
from castline.records import record

TARGETS = ("camera", "model")
MAX_FRAMES = 3600


@record
class Orbit:
    """``[orbit]``: centre (3,), unit axis (3,), number of frames, what turns."""

    center: np.ndarray
    axis: np.ndarray
    frames: int = 36
    target: str = "camera"


def read_orbit(t):
    """The :class:`Orbit` of ``[orbit]`` table ``t`` (a SceneTable), validated."""
    axis = t.key("axis")
    length = float(np.linalg.norm(axis))
    if not length > 0.0:
        t.fail("axis", f"must not be the zero vector, got {axis.tolist()}")
    frames = t.key("frames")
    if not 1 <= frames <= MAX_FRAMES:
        t.fail("frames", f"must be in 1..{MAX_FRAMES}, got {frames}")
    orbit = Orbit(t.key("center"), axis / length, frames, t.key("target"))
    t.finish()
    return orbit


def turn(orbit, degrees):
    """The world-space turn by ``degrees`` about the orbit's line: ``T(c) R T(-c)`` (Rodrigues' R)."""
    k = orbit.axis
    theta = np.radians(degrees)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    rotation = np.eye(4)
    rotation[:3, :3] = np.eye(3) + np.sin(theta) * cross + (1.0 - np.cos(theta)) * (cross @ cross)
    inverse = np.eye(4)
    inverse[:3, :3] = rotation[:3, :3].T
    return translation(orbit.center) @ Transform(rotation, inverse) @ translation(-orbit.center)


def frame(scene, orbit, k):
    """The scene of frame ``k`` (0 .. frames - 1): the camera or every object turned by 360 k / frames degrees."""
    motion = turn(orbit, 360.0 * k / orbit.frames)
    if orbit.target == "model":
        objects = [replace(o, world_from_model=motion @ o.world_from_model) for o in scene.objects]
        return replace(scene, objects=objects)
    s = scene.camera_settings
    return scene.with_camera(position=motion.apply_points(np.asarray(s["position"], float)[None])[0],
                             look_at=motion.apply_points(np.asarray(s["look_at"], float)[None])[0],
                             up=motion.apply_vectors(np.asarray(s["up"], float)[None])[0])


def frame_paths(image, frames):
    """``{stem}-orbit-000{suffix}`` ... beside ``image``, one per frame (three digits, more when needed)."""
    image = Path(image)
    digits = max(3, len(str(frames - 1)))
    return [image.with_name(f"{image.stem}-orbit-{k:0{digits}d}{image.suffix}") for k in range(frames)]

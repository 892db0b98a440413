"""Lights and the eye expressed in the space where lighting is computed.

Lighting may run in world, image or model space.  The classic model only uses
dot products of unit vectors, which a rotation, translation and uniform
scale preserve, so all three give the same image; model space therefore
requires each object's transform to be such a similarity.
"""

import numpy as np

from castline.camera import IDENTITY
from castline.errors import SceneError
from castline.meshes import unit_rows
from castline.records import record


@record
class LightingFrame:
    """Everything the classic kernel needs, in one lighting space.

    Attributes
    ----------
    space_from_world : Transform
    light_dirs : (L, 3) float64
        Unit vectors towards each directional light.
    light_colors : (L, 3) float64
    ambient : (3,) or (0,) float64
        Empty when the scene has no ambient light (the term is skipped).
    eye_point : (3,) float64
        The centre of projection.
    eye_direction : (3,) float64
        The constant eye vector of ``eye = "constant"``: image-space (0, 0, -1).
    """

    space_from_world: object
    light_dirs: np.ndarray
    light_colors: np.ndarray
    ambient: np.ndarray
    eye_point: np.ndarray
    eye_direction: np.ndarray


def lighting_frame(scene, space_from_world):
    """Express the scene's lights and eye in the space ``space_from_world`` maps to."""
    camera = scene.camera
    if scene.lights:
        dirs = np.stack([light.direction for light in scene.lights])
        colors = np.stack([light.color for light in scene.lights])
    else:
        dirs, colors = np.zeros((0, 3)), np.zeros((0, 3))
    eye_direction = -camera.view_direction_world
    if space_from_world is not IDENTITY:
        dirs = unit_rows(space_from_world.apply_vectors(dirs)) if len(dirs) else dirs
        eye_direction = unit_rows(space_from_world.apply_vectors(eye_direction[None]))[0]
    eye_point = camera.eye_world if space_from_world is IDENTITY else \
        space_from_world.apply_points(camera.eye_world[None])[0]
    ambient = scene.ambient if scene.ambient is not None else np.zeros(0)  # empty: no ambient term
    return LightingFrame(space_from_world, dirs, colors, ambient, eye_point, eye_direction)


def frames_for_objects(scene):
    """One :class:`LightingFrame` per object for the scene's ``lighting_space``.

    Raises
    ------
    SceneError
        ``lighting_space = "model"`` with an object whose transform is not a
        similarity (dot products would not be preserved).
    """
    space = scene.render.lighting_space
    if space == "world":
        frame = lighting_frame(scene, IDENTITY)
        return [frame] * len(scene.objects)
    if space == "image":
        frame = lighting_frame(scene, scene.camera.image_from_world)
        return [frame] * len(scene.objects)
    frames = []
    for k, obj in enumerate(scene.objects):
        if not obj.world_from_model.is_similarity():
            raise SceneError(scene.source, f"objects[{k}].transform",
                             "lighting_space 'model' needs a rotation/translation/uniform-scale transform "
                             "(non-uniform scale does not preserve the angles lighting uses)")
        frames.append(lighting_frame(scene, obj.world_from_model.inverted()))
    return frames

"""The convention mistakes ``castline validate`` looks for, each one a way to make castline's render wrong.

A :class:`Mistake` changes the scene before castline renders it (a sample
shift, another interpolation, no fill rule, lights in the other space) or
changes castline's image afterwards (an sRGB curve, a flip); a hypothesis of
several mistakes applies every scene change, renders once, then applies every
image change.  Mistakes of one ``family`` exclude each other: a hypothesis
holds at most one of each (one shift, one transfer curve).

Shifts are given as how *their* image moved relative to castline's, in pixels,
+x to the right and +y down: sampling ``(dx, dy)`` away from castline's
sample positions moves the picture by ``(-dx, -dy)``.
"""

import dataclasses
from typing import Callable

import numpy as np

from castline.colour import srgb_decode, srgb_encode
from castline.records import record

SHIFTS = (-1.0, -0.5, 0.0, 0.5, 1.0)  # sample offsets tried on each axis, in pixels


@record
class Mistake:
    """One convention mistake.

    Attributes
    ----------
    name : str
        What it is, in the words a user searches for ("half-pixel shift", ...).
    detail : str
        What exactly was wrong, with its numbers.
    family : str
        Mistakes of one family exclude each other.
    scene_change : callable(Scene) -> Scene, or None
    image_change : callable((h, w, 3) array) -> (h, w, 3) array, or None
    moves_camera : bool
        The scene change moves the camera (the other handedness), so the
        renders' shared world and accelerators do not serve it.
    """

    name: str
    detail: str
    family: str
    scene_change: Callable = None
    image_change: Callable = None
    moves_camera: bool = False


def signed(value):
    """``value`` as ``+0.5``, ``-1``, ``0``: never ``-0``."""
    return "0" if value == 0 else f"{value:+g}"


def moved(dx, dy):
    """``"(+1, 0) px (+x right, +y down)"``: how far their image moved relative to castline's."""
    return f"({signed(dx)}, {signed(dy)}) px (+x right, +y down)"


def with_render(scene, **changes):
    """``scene`` with the given ``[render]`` fields replaced."""
    return dataclasses.replace(scene, render=dataclasses.replace(scene.render, **changes))


def shifted(scene, dx, dy):
    """The scene sampled (dx, dy) pixels away from castline's sample positions."""
    return with_render(scene, pattern=scene.render.pattern.shifted(dx, dy))


def lights_in_the_other_space(scene):
    """Image-space lights read as world directions, and world lights as image-space ones."""
    image_from_world = scene.camera.image_from_world
    swapped = []
    for light in scene.lights:
        if light.space == "image":  # the file's vector, taken as a world direction
            direction = image_from_world.apply_vectors(light.direction[None])[0]
        else:  # the file's world vector, taken as an image-space direction
            direction = image_from_world.inverted().apply_vectors(light.direction[None])[0]
        swapped.append(dataclasses.replace(light, direction=direction / np.linalg.norm(direction)))
    return dataclasses.replace(scene, lights=swapped)


def toggled_texture_quirk(scene):
    """The scene with the skeleton's texture quirk on each P6 PPM image texture that lacks it, off where set.

    None when no material has such a texture (there is nothing to diagnose).
    """
    from castline.shading.texture_slots import ImageTexture

    def toggled(texture):
        if not isinstance(texture, ImageTexture):
            return texture
        with open(texture.file, "rb") as f:
            if not f.read(64).lstrip().startswith(b"P6"):
                return texture
        return dataclasses.replace(texture, quirk=None if texture.quirk else "gz-skeleton")

    materials, changed = {}, False
    for name, material in scene.materials.items():
        t = material.textures
        slots = dataclasses.replace(t, color=toggled(t.color), roughness=toggled(t.roughness),
                                    normal_map=toggled(t.normal_map))
        changed |= slots != t
        materials[name] = dataclasses.replace(material, textures=slots)
    return dataclasses.replace(scene, materials=materials) if changed else None


def texture_quirk_mistake(scene):
    """The course skeleton's texture-reading quirk, added where the scene's PPM textures lack it (removed where
    they have it); None without such a texture."""
    quirked = toggled_texture_quirk(scene)
    if quirked is None:
        return None
    adds = any(getattr(t, "quirk", None) for m in quirked.materials.values() for _, t in m.textures.textures())
    detail = ("every texel is its left neighbour's, as the course skeleton's fscanf(\"%s %d %d %c\") header read "
              "leaves them (render with [texture] quirk = \"gz-skeleton\")" if adds else
              "the texels are as the file holds them, not shifted by the skeleton's quirk")
    return Mistake("gz-skeleton texture quirk", detail, "texture quirk", scene_change=toggled_texture_quirk)


def shift_mistake(scene, dx, dy):
    """The mistake of sampling (dx, dy) px from castline's positions, named for what it is."""
    picture = moved(-dx, -dy)
    other = "half" if scene.camera.pixel_center == "integer" else "integer"
    centre_step = 0.5 if other == "half" else -0.5
    if dx == dy == centre_step:
        name = "half-pixel shift"
        detail = (f"their image is castline's moved by {picture}: it uses the '{other}' pixel-centre convention, "
                  f"the scene '{scene.camera.pixel_center}'")
    else:
        name = "one-pixel shift" if 1.0 in (abs(dx), abs(dy)) else "half-pixel shift"
        detail = f"their image is castline's moved by {picture}"
    return Mistake(name, detail, "shift", scene_change=lambda s: shifted(s, dx, dy))


def catalogue(scene, pipeline):
    """Every mistake looked for in an image of ``scene`` compared with castline's ``pipeline`` render.

    Returns
    -------
    list of Mistake
    """
    mistakes = [shift_mistake(scene, dx, dy) for dx in SHIFTS for dy in SHIFTS if (dx, dy) != (0, 0)]
    mistakes += [
        Mistake("gamma mismatch", "their image is sRGB-encoded where castline's is linear", "transfer curve",
                image_change=srgb_encode),
        Mistake("gamma mismatch", "their image is sRGB-decoded (linearised) where castline's is as displayed",
                "transfer curve", image_change=srgb_decode),
    ]
    other = "screen" if scene.render.interpolation == "perspective" else "perspective"
    mistakes.append(Mistake(
        "screen-linear interpolation" if other == "screen" else "perspective-correct interpolation",
        "attributes are interpolated screen-linearly" if other == "screen"
        else "attributes are interpolated perspective-correctly",
        "interpolation", scene_change=lambda s: with_render(s, interpolation=other)))
    if pipeline == "scanline" and scene.render.fill_rule == "top-left":
        mistakes.append(Mistake("missing top-left rule", "samples exactly on a shared edge went to the first "
                                                         "triangle drawn (doubled or missing edge pixels)",
                                "fill rule", scene_change=lambda s: with_render(s, fill_rule="none")))
    other_hand = "right" if scene.camera.handedness == "left" else "left"
    mistakes += [Mistake("y flipped", "row 0 is the bottom of their image", "rows", image_change=lambda i: i[::-1]),
                 Mistake("x flipped", f"column 0 is the right of their image: a {other_hand}-handed camera "
                                      f"([camera] handedness = {other_hand!r} renders it)", "columns",
                         scene_change=lambda s: s.with_handedness(other_hand), moves_camera=True),
                 Mistake("x flipped", f"column 0 is the right of their image: castline's image mirrored (likely a "
                                      f"{other_hand}-handed camera, lit as in the file's spaces)", "columns",
                         image_change=lambda i: i[:, ::-1])]
    if scene.lights:
        spaces = sorted({light.space for light in scene.lights})
        mistakes.append(Mistake(
            "lights in world instead of image space" if spaces == ["image"] else "lights in the other space",
            f"light directions given in {'/'.join(spaces)} space were used in the other", "light space",
            scene_change=lights_in_the_other_space))
    quirk = texture_quirk_mistake(scene)
    if quirk is not None:
        mistakes.append(quirk)
    return mistakes

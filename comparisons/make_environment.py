"""Write the environment maps of ``scenes/`` (a procedural sky: lat-long EXR and cube map) and its smooth teapot.

    python comparisons/make_environment.py

The sky has orientation marks, so a rotated or mirrored lookup shows: a red
post towards +X, a green one towards -Z and a blue one towards +Z on the
horizon, a sun (radiance 6) up at azimuth 60 degrees from -Z towards +X, and
a checkered ground.  The cube faces are the lat-long map converted by
:func:`castline.shading.environment_maps.cube_from_latlong`, clipped to [0, 1]
and sRGB-encoded (the sun saturates there).

``scenes/teapot.obj`` is Newell's Utah teapot (tests/data, public domain
via alecjacobson/common-3d-test-models) with its duplicate vertices merged
and area-weighted vertex normals added by trimesh, so a mirror teapot
reflects smoothly.
"""

from pathlib import Path

import numpy as np

import trimesh

from castline.film import write_image
from castline.shading.environment import FACES
from castline.shading.environment_maps import cube_from_latlong
from castline.shading.environment_table import latlong_directions

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "scenes" / "environments"


def sky(height, width):
    """(height, width, 3) linear radiance at Mitsuba's lat-long texel directions."""
    d = latlong_directions(height, width)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    azimuth = np.arctan2(x, -z)  # 0 towards -Z, pi/2 towards +X
    up = np.clip(y, 0.0, 1.0)[..., None]
    image = (1.0 - up) * np.array([0.85, 0.88, 0.95]) + up * np.array([0.15, 0.35, 0.85])
    sun = np.array([np.sin(np.radians(60)) * np.cos(np.radians(35)), np.sin(np.radians(35)),
                    -np.cos(np.radians(60)) * np.cos(np.radians(35))])
    angle = np.arccos(np.clip(d @ sun, -1.0, 1.0))
    image += 6.0 * np.clip((np.radians(4.0) - angle) / np.radians(1.0), 0.0, 1.0)[..., None]
    checks = ((np.floor(azimuth / (np.pi / 8)) + np.floor(np.arccos(np.clip(y, -1, 1)) / (np.pi / 16))) % 2)[..., None]
    ground = checks * np.array([0.55, 0.5, 0.4]) + (1.0 - checks) * np.array([0.25, 0.18, 0.12])
    image = np.where((y < 0.0)[..., None], ground, image)
    for centre, color in ((np.pi / 2, (0.9, 0.1, 0.1)), (0.0, (0.1, 0.8, 0.1)), (np.pi, (0.1, 0.2, 0.9))):
        post = (np.abs(np.angle(np.exp(1j * (azimuth - centre)))) < np.radians(6)) & (y > -0.05) & (y < 0.3)
        image[post] = color
    return image


def srgb(linear):
    """The sRGB encoding of linear values clipped to [0, 1]."""
    c = np.clip(linear, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def main():
    texels = sky(256, 512)
    write_image(OUT / "sky.exr", texels)
    for name, face in zip(FACES, cube_from_latlong(texels, 128)):
        write_image(OUT / "sky-cube" / f"{name}.png", srgb(face))
    print(f"wrote {OUT / 'sky.exr'} and {OUT / 'sky-cube'}/{{{','.join(FACES)}}}.png")
    teapot = trimesh.load(ROOT / "tests" / "data" / "teapot.obj", process=True)  # merges duplicate vertices
    teapot.export(ROOT / "scenes" / "teapot.obj", include_normals=True, header=None)
    print(f"wrote {ROOT / 'scenes' / 'teapot.obj'} ({len(teapot.faces)} triangles, vertex normals)")


if __name__ == "__main__":
    main()

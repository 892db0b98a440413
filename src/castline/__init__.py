"""castline: one scene, two renderers (Embree ray casting and scan-line/LEE
rasterization) sharing one camera, one sampler and one shading library.

The public API::

    scene = castline.load_scene("scenes/default.toml")
    result = castline.render(scene)            # RenderResult: image + samples
    castline.write_image("out.png", result.image)
"""

from castline.errors import CastlineError, SceneError
from castline.film import write_image
from castline.plan import build_plan
from castline.render import RenderResult, render
from castline.scene import Scene, load_scene

__all__ = [
    "CastlineError",
    "SceneError",
    "Scene",
    "load_scene",
    "build_plan",
    "render",
    "RenderResult",
    "write_image",
]

"""What a material's texture keys ask for: validated texture specs, no texels.

A material has up to four texture slots:

* ``texture``: the colour.  With Phong shading it replaces the colour
  parameter per sample (the classic model's Kd and Ka, Lambert's ``albedo``,
  ``kd`` of Phong and Blinn-Phong, Disney's ``base_color``, the mirror's
  ``specular_reflectance``).  With Gouraud (or flat) shading the corners (the
  face) are shaded with that parameter set to 1 (the classic model: Ka = Kd =
  Ks = 1, the note's "K = 1") and each sample's colour is multiplied by the
  texture's.
* a textured ``roughness`` (Disney; GGX's alpha = roughness^2): the first channel.
* ``bump``: a height map, the first channel times ``scale`` (world units).
* ``normal_map``: a tangent-space normal map, ``n = 2 rgb - 1``.

Roughness, bump and normal maps act per sample, so they need Phong shading.
"""

from pathlib import Path

from castline.records import record

FILTERS = ("nearest", "bilinear", "trilinear", "anisotropic", "sat")
NEAREST, BILINEAR, TRILINEAR, ANISOTROPIC, SAT = range(5)
PYRAMID_FILTERS = ("trilinear", "anisotropic")  # they read mip levels
FOOTPRINT_FILTERS = ("trilinear", "anisotropic", "sat")  # they need screen-space uv derivatives
SPACES = ("uv", "object")
MAX_ANISOTROPY = 64
# The parameter a colour texture replaces, per model (GGX, a conductor, has none).
COLOR_PARAMETER = {"classic": "kd", "lambert": "albedo", "phong": "kd", "blinn_phong": "kd", "disney": "base_color",
                   "mirror": "specular_reflectance"}
ROUGH_MODELS = ("disney", "ggx")  # models with a roughness a scalar texture may drive


@record
class ImageTexture:
    """An image file looked up at (u, v).

    Attributes
    ----------
    file : Path
    wrap : {"repeat", "clamp", "mirror"}
    filter : one of :data:`FILTERS`
    srgb : bool
        8- and 16-bit files are sRGB-decoded unless False.
    address : {"gz", "gl"}
    max_anisotropy : int
        The most probes an ``anisotropic`` lookup takes along its footprint.
    quirk : str or None
        ``"gz-skeleton"``: the texels as the course skeleton's reader gets them
        (:mod:`castline.shading.skeleton_texture`); None: as the file holds them.
    """

    file: Path
    wrap: str = "repeat"
    filter: str = "bilinear"
    srgb: bool = True
    address: str = "gz"
    max_anisotropy: int = 16
    quirk: str | None = None

    def describe(self):
        quirk = f", quirk {self.quirk}" if self.quirk else ""
        return f"{Path(self.file).name} ({self.filter}, {self.wrap}, {self.address}{quirk})"


@record
class ProceduralTexture:
    """A procedural texture of :mod:`castline.shading.procedural`, blending ``colors[0]`` into ``colors[1]``.

    ``space = "uv"`` evaluates it at (u, v) (2-D); ``"object"`` at the model-space point (3-D noise, solid textures).
    """

    procedural: str
    scale: tuple = (8.0, 8.0)
    colors: tuple = ((0.9, 0.9, 0.9), (0.1, 0.1, 0.1))
    frequency: float = 4.0
    octaves: int = 1
    seed: int = 1
    space: str = "uv"
    filter: str = "nearest"  # point-sampled: what the course's checkerboard demo shows

    def describe(self):
        return f"procedural {self.procedural} ({self.space})"


@record
class BumpMap:
    texture: object  # ImageTexture or ProceduralTexture
    scale: float = 1.0


@record
class MaterialTextures:
    """The texture slots of one material (None: not textured)."""

    color: object = None
    roughness: object = None
    bump: BumpMap = None
    normal_map: ImageTexture = None

    @property
    def any(self):
        return any(t is not None for t in (self.color, self.roughness, self.bump, self.normal_map))

    def textures(self):
        """(slot name, ImageTexture or ProceduralTexture) of every filled slot."""
        slots = (("texture", self.color), ("roughness", self.roughness),
                 ("bump", self.bump.texture if self.bump else None), ("normal_map", self.normal_map))
        return tuple((name, t) for name, t in slots if t is not None)

    @property
    def per_sample(self):
        """Whether a slot needs Phong shading (roughness, bump, normal map)."""
        return any(t is not None for t in (self.roughness, self.bump, self.normal_map))


NO_TEXTURES = MaterialTextures()

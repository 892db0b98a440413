"""The shared camera model: every matrix both pipelines use, each with its inverse.

Spaces (CONVENTIONS.md)::

    model --world_from_model--> world --image_from_world--> image
          --ndc_from_image--> NDC --screen_from_ndc--> screen

Image space is left-handed by default (``handedness = "left"``, the course's):
camera at the origin looking down +Z, Y up, X = Y x Z to the right.
``handedness = "right"`` is OpenGL's ``gluLookAt`` (and Vulkan's, Mitsuba's,
glTF's): X = Z x Y, so screen right is forward x up and the image is the
left-right mirror of the left-handed one.  Only the X row of
``image_from_world`` changes; every later matrix, the rays that invert them,
world-space back-face culling and the rasterizer's orientation-free edge
setup follow from it, so winding and culling are right under both.  Screen space has its origin at the upper left, x
right, y down, z in [0, MAXINT].

Choices written down here (the conventions leave them open):

* Aspect ratio: FOV spans X; ``ndc_from_image`` scales Y by ``width/height``
  so pixels are square.  For square images this is the note's X_pi exactly.
* ``projection = "pinhole"``: the eye is at ``c``; ``x_ndc = X/(Z tan(FOV/2))``
  and ``z_ndc = f (Z - n) / (Z (f - n))`` maps ``near -> 0``, ``far -> 1``.
* Clip space (before the divide) has ``z_clip >= 0`` exactly on the visible
  side of the near plane for both projections; near-plane clipping uses that.
* Depth: ``z_screen = MAXINT * z_ndc`` (affine in screen space).  ``depth =
  "int"`` stores ``floor(z_screen)`` as int32 (the note casts to int; floor
  equals truncation on [0, MAXINT]); ``depth = "float"`` stores
  float32(z_screen).  Both buffers start at MAXINT and a sample is visible
  only below it, which is also what removes geometry beyond a pinhole
  camera's far plane.  Both pipelines' kernels apply exactly this rule.
"""

import numpy as np

from castline.records import record

MAXINT = 2**31 - 1


@record
class Transform:
    """A 4x4 homogeneous transform stored with its inverse.

    Compose right to left: ``screen_from_world = screen_from_image @ image_from_world``.
    """

    matrix: np.ndarray
    inverse: np.ndarray

    @staticmethod
    def from_matrix(matrix):
        matrix = np.asarray(matrix, dtype=np.float64)
        return Transform(matrix, np.linalg.inv(matrix))

    def __matmul__(self, other):
        return Transform(self.matrix @ other.matrix, other.inverse @ self.inverse)

    def inverted(self):
        return Transform(self.inverse, self.matrix)

    def apply_points(self, points):
        """Transform points with the homogeneous divide.

        Parameters
        ----------
        points : (n, 3) float

        Returns
        -------
        (n, 3) float64
        """
        homogeneous = self.apply_homogeneous(points)
        return homogeneous[:, :3] / homogeneous[:, 3:4]

    def apply_homogeneous(self, points):
        """(n, 3) points with w = 1 -> (n, 4) homogeneous results, no divide."""
        points = np.asarray(points, dtype=np.float64)
        return points @ self.matrix[:, :3].T + self.matrix[:, 3]

    def apply_vectors(self, vectors):
        """Transform directions by the linear part (no translation): (n, 3) -> (n, 3)."""
        return np.asarray(vectors, dtype=np.float64) @ self.matrix[:3, :3].T

    def normal_matrix(self):
        """The inverse transpose of the linear part, for normals: (3, 3)."""
        return self.inverse[:3, :3].T

    def is_similarity(self, rtol=1e-9):
        """True when the linear part is a rotation times a uniform scale."""
        linear = self.matrix[:3, :3]
        gram = linear.T @ linear
        scale = np.trace(gram) / 3.0
        return bool(np.allclose(gram, scale * np.eye(3), rtol=0.0, atol=rtol * scale))


IDENTITY = Transform(np.eye(4), np.eye(4))


def translation(offset):
    """Translate by ``offset`` (3,)."""
    m = np.eye(4)
    m[:3, 3] = offset
    return Transform.from_matrix(m)


def scaling(factors):
    """Scale by a scalar or per axis (3,)."""
    m = np.diag(np.append(np.broadcast_to(np.asarray(factors, float), 3), 1.0))
    return Transform.from_matrix(m)


def rotation(axis, degrees):
    """The note's GzRotXMat/GzRotYMat/GzRotZMat: rotate about ``axis`` in "xyz"."""
    t = np.radians(degrees)
    c, s = np.cos(t), np.sin(t)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m = np.eye(4)
    # Rotation in the (i, j) plane: i -> j is positive (right-handed formula of the note).
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return Transform.from_matrix(m)


def compose_stack(transforms):
    """GzPushMatrix order: the first pushed is leftmost, so the last acts first.

    Parameters
    ----------
    transforms : sequence of Transform

    Returns
    -------
    Transform
        ``transforms[0] @ transforms[1] @ ... @ transforms[-1]``.
    """
    result = IDENTITY
    for transform in transforms:
        result = result @ transform
    return result


HANDEDNESS = ("left", "right")


def image_from_world(position, look_at, up, handedness="left"):
    """X_iw: rows ``[X, -X.c]``, ``[Y, -Y.c]``, ``[Z, -Z.c]`` with ``X = Y x Z`` (left) or ``Z x Y`` (right).

    Raises
    ------
    ValueError
        When ``up`` is parallel to the view direction or ``position == look_at``.
    """
    c = np.asarray(position, dtype=np.float64)
    view = np.asarray(look_at, dtype=np.float64) - c
    length = np.linalg.norm(view)
    if length == 0.0:
        raise ValueError("position equals look_at: no view direction")
    z = view / length
    up = np.asarray(up, dtype=np.float64)
    up_perp = up - np.dot(up, z) * z
    if np.linalg.norm(up_perp) <= 1e-9 * max(np.linalg.norm(up), 1e-300):
        raise ValueError(f"up {up.tolist()} is parallel to the view direction {z.tolist()}")
    y = up_perp / np.linalg.norm(up_perp)
    x = np.cross(y, z) if handedness == "left" else np.cross(z, y)
    m = np.eye(4)
    m[:3, :3] = np.stack([x, y, z])
    m[:3, 3] = -m[:3, :3] @ c
    inverse = np.eye(4)
    inverse[:3, :3] = m[:3, :3].T
    inverse[:3, 3] = c
    return Transform(m, inverse)


def ndc_from_image_gz(fov_degrees, aspect):
    """The note's X_pi with ``1/d = tan(FOV/2)``, Y scaled by ``aspect = width/height``."""
    inv_d = np.tan(np.radians(fov_degrees) / 2.0)
    m = np.array([[1.0, 0, 0, 0], [0, aspect, 0, 0], [0, 0, inv_d, 0], [0, 0, inv_d, 1.0]])
    return Transform.from_matrix(m)


def ndc_from_image_pinhole(fov_degrees, aspect, near, far):
    """Pinhole at the image-space origin; depth 0 at ``near``, 1 at ``far``."""
    t = np.tan(np.radians(fov_degrees) / 2.0)
    a = far * t / (far - near)
    m = np.array([[1.0, 0, 0, 0], [0, aspect, 0, 0], [0, 0, a, -near * a], [0, 0, t, 0]])
    return Transform.from_matrix(m)


def screen_from_ndc(width, height):
    """X_sp: NDC [-1, 1]^2 to pixels (origin upper left, y down), z to [0, MAXINT]."""
    m = np.array(
        [
            [width / 2.0, 0, 0, width / 2.0],
            [0, -height / 2.0, 0, height / 2.0],
            [0, 0, float(MAXINT), 0],
            [0, 0, 0, 1.0],
        ]
    )
    return Transform.from_matrix(m)


@record
class CameraModel:
    """All camera matrices of one view, shared by both pipelines.

    Attributes
    ----------
    width, height : int
        Image size in pixels.
    projection : str
        ``"gz"`` or ``"pinhole"``.
    pixel_center : str
        ``"integer"`` (pixel (i, j) sampled at screen (i, j)) or ``"half"``.
    depth : str
        ``"int"`` (int32 z-buffer) or ``"float"`` (float32 of the same screen z).
    handedness : str
        ``"left"`` (image X = up x forward, the course's) or ``"right"`` (forward x up, OpenGL's).
    image_from_world, ndc_from_image, screen_from_ndc : Transform
    eye_image : (3,) float
        Centre of projection in image space: ``(0, 0, -d)`` for gz, origin for pinhole.
    """

    width: int
    height: int
    projection: str
    pixel_center: str
    depth: str
    handedness: str
    image_from_world: Transform
    ndc_from_image: Transform
    screen_from_ndc: Transform
    eye_image: np.ndarray

    @property
    def ndc_from_world(self):
        return self.ndc_from_image @ self.image_from_world

    @property
    def screen_from_world(self):
        return self.screen_from_ndc @ self.ndc_from_image @ self.image_from_world

    @property
    def eye_world(self):
        return self.image_from_world.inverted().apply_points(self.eye_image[None])[0]

    @property
    def view_direction_world(self):
        """Unit +Z of image space in world coordinates: (3,)."""
        return self.image_from_world.matrix[2, :3].copy()


def make_camera(position, look_at, up, fov, width, height, *, projection="gz",
                near=None, far=None, pixel_center="integer", depth="int", handedness="left"):
    """Build the :class:`CameraModel` for one view (arguments as in the scene file)."""
    aspect = width / height
    if projection == "gz":
        ndc_from_image = ndc_from_image_gz(fov, aspect)
        eye = np.array([0.0, 0.0, -1.0 / np.tan(np.radians(fov) / 2.0)])
    else:
        ndc_from_image = ndc_from_image_pinhole(fov, aspect, near, far)
        eye = np.zeros(3)
    return CameraModel(
        width=int(width), height=int(height), projection=projection,
        pixel_center=pixel_center, depth=depth, handedness=handedness,
        image_from_world=image_from_world(position, look_at, up, handedness),
        ndc_from_image=ndc_from_image,
        screen_from_ndc=screen_from_ndc(width, height),
        eye_image=eye,
    )

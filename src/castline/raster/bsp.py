"""A view-independent BSP tree of world-space triangles: built once, it gives a depth order for any eye.

The tree is an autopartition: each node's plane is the plane of one of its
triangles.  A node keeps the fragments lying in its plane, the fragments in
front of the plane go to its front subtree, those behind it to its back
subtree, and a triangle crossing the plane is cut in two.  Drawing, at every
node from the root, the subtree on the far side of the eye, then the node's
fragments, then the near subtree paints back to front (the painter's
algorithm, without a per-view sort).

Epsilon policy: a point is on a plane when its signed distance is within
``epsilon``, by default ``EPSILON_RELATIVE`` (1e-9) times the diagonal of the
positions' bounding box, so the tree is the same at any scale or offset up
to rounding.  A triangle is in the plane when all three corners are on it
(a fragment of the face that defines the plane always is), in front when no
corner is below ``-epsilon``, behind when none is above ``+epsilon``, and
split otherwise.  Distances are taken from the centre of the scene's box,
so they round to ~1e-16 of the scene's size; ``epsilon`` must stay far above
that rounding (``RESOLUTION`` of the scene's size) and above that of the cut
points' world coordinates (``RESOLUTION_WORLD`` of the largest coordinate),
or rounding rather than it would decide sides.

Splitting is Sutherland-Hodgman against the plane: corners on the plane go to
both sides, and an edge with one corner beyond each side is cut at the point
computed from its endpoints in lexicographic order of their world coordinates,
so two triangles sharing the edge get bit-identical points.  Each side's
polygon (3 or 4 corners) is fan-triangulated from its first corner, which
keeps the source winding; a piece with exactly zero area is left out, which
loses no area.  The corners' barycentrics in the source face are interpolated
by the same arithmetic as their positions.

Plane choice: each node takes, among ``candidates`` of its fragments, the
plane minimising ``SPLIT_WEIGHT * splits + |front - back|`` (fragment counts;
the last candidate on ties).  Candidates are evenly spaced in the node's
fragment order from a per-node offset (the seed's first draw, then the golden
ratio added per node).  A node whose plane took only its own fragments (one
side empty, nothing cut) has a single child, which keeps the other candidates
with their counts less the fragments taken (still exact) and draws the missing
one at its parent's first rank, now the next fragment along the leaves: in a
convex part's chain, where all candidates tie, the fresh one wins, and its
boxes are still in cache for the split.

Speed: a node's fragments are held as a bounding-box tree (leaves of
``LEAF_SIZE`` fragments, built once along a Morton curve).  A box wholly on
one side of a plane is counted and moved whole, so the long chains of
autopartitions (a convex mesh is one chain: every face has all others
behind it) cost the boxes near the plane, not every fragment at every node.
Splitting the tree by a plane splits only the boxes the plane crosses.
"""

from dataclasses import dataclass

import numpy as np

from castline._numba import inline_kernel, kernel
from castline.world import DEGENERATE_AREA

EPSILON_RELATIVE = 1e-9  # default on-plane tolerance, relative to the bounding-box diagonal
RESOLUTION = 2.0**-44  # epsilon must be at least this times the box diagonal (~50 roundings of a distance)
RESOLUTION_WORLD = 2.0**-50  # and this times the largest coordinate (4 roundings of a cut point's coordinates)
SPLIT_WEIGHT = 8  # a plane's score: SPLIT_WEIGHT * splits + |front - back|
LEAF_SIZE = 8  # fragments in a leaf box of the initial box tree
GOLDEN = 0.6180339887498949  # the step of the candidates' offset from node to node
NO_SCORE = 1 << 62

# Sides of a fragment (or a box) with respect to a plane; SPLIT for a box: it has to be opened.
ON, FRONT, BACK, SPLIT = 0, 1, 2, 3
# Columns of box links: children (-1 for a leaf), a leaf's first item, the fragments under the box.
LEFT, RIGHT, FIRST, SIZE = 0, 1, 2, 3
# Rows of a box's bounds: axis-aligned box, summed doubled area vectors, the cylinder's unit axis (about the
# box's centre), and the cylinder's lowest and highest height along the axis and its radius.
LOW, HIGH, AREA, AXIS, SLAB = 0, 1, 2, 3, 4
# Counters of the build: boxes, items (leaf ranges), fragments, fragments listed at nodes, the largest leaf.
BOXES, ITEMS, FRAGMENTS, LISTED, LARGEST = 0, 1, 2, 3, 4


@dataclass(frozen=True)
class BSPTree:
    """A BSP tree of triangle fragments, see the module docstring.

    Attributes
    ----------
    fragment_face : (M,) int64
        Source face of each fragment (an index into the faces given to :func:`build_bsp`); fragments are
        sorted by it, the pieces of a split face in the order they were made.
    fragment_bary : (M, 3, 3) float64
        Row c: barycentrics of fragment corner c in its source face.
    fragment_positions : (M, 3, 3) float64
        World corners of each fragment (``fragment_bary @ source corners`` up to rounding), wound as the source.
    node_plane : (N, 4) float64
        Unit normal n and offset d of each node's plane ``n . p + d = 0``; its front is ``n . p + d > 0``.
    node_front, node_back : (N,) int64
        Child nodes, -1 for none.  Node 0 is the root.
    node_first, node_count : (N,) int64
        The fragments lying in a node's plane are ``node_fragments[node_first : node_first + node_count]``.
    node_fragments : (M,) int64
        Every fragment once.
    epsilon : float
        The absolute on-plane tolerance used.
    split_faces : int
        Source faces split at least once.
    depth : int
        The deepest node's level (the root's is 1; 0 for an empty tree).
    """

    fragment_face: np.ndarray
    fragment_bary: np.ndarray
    fragment_positions: np.ndarray
    node_plane: np.ndarray
    node_front: np.ndarray
    node_back: np.ndarray
    node_first: np.ndarray
    node_count: np.ndarray
    node_fragments: np.ndarray
    epsilon: float
    split_faces: int
    depth: int

    def order(self, eye, *, back_to_front=True):
        """Fragments in a depth order for ``eye``.

        Parameters
        ----------
        eye : (3,) float64
            World position of the eye.  An eye on a node's plane (within rounding) sees that node's
            fragments edge-on and the two subtrees apart: their order there is arbitrary.
        back_to_front : bool
            False: front to back, the exact reverse.

        Returns
        -------
        (M,) int64
            Fragment indices.
        """
        eye = np.asarray(eye, np.float64).reshape(3)
        order = _back_to_front(self.node_plane, self.node_front, self.node_back, self.node_first, self.node_count,
                               self.node_fragments, eye)
        return order if back_to_front else order[::-1].copy()


def build_bsp(positions, faces, *, skip=None, epsilon=None, candidates=8, seed=0):
    """Build the BSP tree of a triangle mesh or soup.

    Parameters
    ----------
    positions : (V, 3) float64
    faces : (F, 3) integer
        Vertex indices; a face's front is where ``cross(p1 - p0, p2 - p0)`` points.
    skip : (F,) bool, optional
        Faces left out.  Faces without area (see ``castline.world.DEGENERATE_AREA``) have no plane and are
        always left out.
    epsilon : float, optional
        Absolute on-plane tolerance; default ``EPSILON_RELATIVE`` times the bounding-box diagonal.
    candidates : int
        Planes tried at each node.
    seed : int
        Seeds the candidates' offsets.

    Returns
    -------
    BSPTree
    """
    positions = np.ascontiguousarray(positions, np.float64)
    faces = np.ascontiguousarray(faces, np.int64)
    _check_input(positions, faces, skip, candidates)
    corners = positions[faces]
    face_plane, degenerate = _face_planes(corners)
    kept = np.flatnonzero(~(degenerate | (False if skip is None else np.asarray(skip, np.bool_))))
    epsilon = _epsilon(positions, corners[kept], epsilon)
    # the fragments numbered along a Morton curve, so that a box's fragments lie together in memory
    kept = kept[_morton_order(corners[kept].mean(axis=1))]
    # a fragment's corners: world position (columns 0-2), then barycentrics in its source face (3-5)
    frag_corner = np.concatenate([corners[kept], np.broadcast_to(np.eye(3), (len(kept), 3, 3))], axis=2)
    links, bounds, items, root, box_depth = _initial_boxes(frag_corner, LEAF_SIZE)
    start = float(np.random.default_rng(seed).random())
    frag_face, frag_corner, node_face, node_links, listed, depth = _build(
        links, bounds, items, root, box_depth, kept, frag_corner, _local_planes(face_plane, corners, kept), epsilon,
        candidates, start)
    return _tree(frag_face, frag_corner, len(kept), face_plane[node_face], node_links, listed, epsilon, depth)


def _check_input(positions, faces, skip, candidates):
    """Raise ValueError on arrays of the wrong shape, vertex indices out of range or no candidates."""
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must be (V, 3), got {positions.shape}")
    if faces.ndim != 2 or faces.shape[1] != 3:
        raise ValueError(f"faces must be (F, 3), got {faces.shape}")
    if faces.size and (faces.min() < 0 or faces.max() >= len(positions)):
        raise ValueError(f"faces index vertices outside 0..{len(positions) - 1}")
    if skip is not None and np.shape(skip) != (len(faces),):
        raise ValueError(f"skip must be ({len(faces)},), got {np.shape(skip)}")
    if candidates < 1:
        raise ValueError(f"candidates must be at least 1, got {candidates}")


def _face_planes(corners):
    """Planes of faces and which faces have no area.

    Parameters
    ----------
    corners : (F, 3, 3) float64

    Returns
    -------
    plane : (F, 4) float64
        Unit ``cross(p1 - p0, p2 - p0)`` and offset through p0; zero for a face without area.
    degenerate : (F,) bool
        Doubled area not above ``DEGENERATE_AREA`` times the longest edge squared (NaN corners included).
    """
    edges = corners[:, [1, 2, 0]] - corners
    cross = np.cross(edges[:, 0], -edges[:, 2])
    length = np.linalg.norm(cross, axis=1)
    degenerate = ~(length > DEGENERATE_AREA * np.einsum("fij,fij->fi", edges, edges).max(axis=1, initial=0.0))
    normal = np.divide(cross, length[:, None], out=np.zeros_like(cross), where=~degenerate[:, None])
    return np.column_stack([normal, -np.einsum("fi,fi->f", normal, corners[:, 0])]), degenerate


def _local_planes(face_plane, corners, kept):
    """(F, 7) planes about the centre o of the kept faces' box: unit normal n, offset d, o.

    A point p's distance ``n . (p - o) + d`` rounds relative to the scene's size, not to its coordinates.

    Parameters
    ----------
    face_plane : (F, 4) float64
    corners : (F, 3, 3) float64
    kept : (K,) int64
    """
    origin = 0.5 * (corners[kept].min(axis=(0, 1)) + corners[kept].max(axis=(0, 1))) if len(kept) else np.zeros(3)
    offset = -np.einsum("fi,fi->f", face_plane[:, :3], corners[:, 0] - origin)
    return np.column_stack([face_plane[:, :3], offset, np.broadcast_to(origin, (len(face_plane), 3))])


def _epsilon(positions, used_corners, epsilon):
    """The on-plane tolerance: ``epsilon``, or the default; ValueError if float64 cannot resolve it.

    Parameters
    ----------
    positions : (V, 3) float64
    used_corners : (K, 3, 3) float64
        Corners of the faces kept.
    epsilon : float or None
    """
    extent = float(np.linalg.norm(np.ptp(positions, axis=0))) if len(positions) else 0.0
    epsilon = EPSILON_RELATIVE * extent if epsilon is None else float(epsilon)
    largest = float(np.abs(used_corners).max(initial=0.0))
    needed = max(RESOLUTION * extent, RESOLUTION_WORLD * largest) if len(used_corners) else 0.0
    if not epsilon >= needed:
        raise ValueError(f"epsilon {epsilon:g} is below what float64 resolves in a scene of size {extent:g} at "
                         f"coordinates up to {largest:g} (at least {needed:g}): rounding would decide sides of planes")
    return epsilon


def _morton_order(points):
    """(n,) int64 order of (n, 3) points along a Morton curve (10 bits an axis over their bounding box)."""
    if len(points) == 0:
        return np.zeros(0, np.int64)
    lo, extent = points.min(axis=0), np.ptp(points, axis=0)
    cell = np.floor((points - lo) / np.where(extent > 0, extent, 1.0) * 1023.0).astype(np.uint64)
    code = np.zeros(len(points), np.uint64)
    for axis in range(3):
        v = cell[:, axis]
        # spread the 10 bits of v to every third bit
        for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
            v = (v | (v << np.uint64(shift))) & np.uint64(mask)
        code |= v << np.uint64(axis)
    return np.argsort(code, kind="stable").astype(np.int64)


def _tree(frag_face, frag_corner, n_kept, node_plane, node_links, listed, epsilon, depth):
    """The BSPTree of the build's live fragments (those listed at nodes), renumbered by source face.

    Fragments ``n_kept`` and up were made by splits; the others are the kept faces themselves.
    """
    live = listed[np.lexsort((listed, frag_face[listed]))]
    renumber = np.empty(len(frag_face), np.int64)
    renumber[live] = np.arange(len(live))
    corner = frag_corner[live]
    return BSPTree(fragment_face=frag_face[live], fragment_bary=np.ascontiguousarray(corner[:, :, 3:]),
                   fragment_positions=np.ascontiguousarray(corner[:, :, :3]), node_plane=node_plane,
                   node_front=node_links[:, 0].copy(), node_back=node_links[:, 1].copy(),
                   node_first=node_links[:, 2].copy(), node_count=node_links[:, 3].copy(),
                   node_fragments=renumber[listed], epsilon=epsilon,
                   split_faces=int(np.unique(frag_face[live[live >= n_kept]]).size), depth=int(depth))


@kernel
def _reserve(a, rows):
    """``a``, or a copy of it grown (at least doubled) to hold ``rows`` rows."""
    if rows <= a.shape[0]:
        return a
    grown = np.empty((max(rows, 2 * a.shape[0]),) + a.shape[1:], a.dtype)
    grown[:a.shape[0]] = a
    return grown


@inline_kernel
def _plane(face_plane, face):
    """The plane of ``face`` as a tuple (nx, ny, nz, d, ox, oy, oz): ``n . (p - o) + d = 0``."""
    return (face_plane[face, 0], face_plane[face, 1], face_plane[face, 2], face_plane[face, 3], face_plane[face, 4],
            face_plane[face, 5], face_plane[face, 6])


@inline_kernel
def _distance(plane, frag_corner, f, c):
    """Signed distance of corner c of fragment f from the plane."""
    return plane[0] * (frag_corner[f, c, 0] - plane[4]) + plane[1] * (frag_corner[f, c, 1] - plane[5]) \
        + plane[2] * (frag_corner[f, c, 2] - plane[6]) + plane[3]


@inline_kernel
def _side(plane, own, epsilon, frag_face, frag_corner, f):
    """ON, FRONT, BACK or SPLIT: fragment f against the plane of face ``own``."""
    if frag_face[f] == own:  # a piece of the plane's own face lies in it whatever the rounding
        return ON
    above, below = 0, 0
    for c in range(3):
        s = _distance(plane, frag_corner, f, c)
        above += s > epsilon
        below += s < -epsilon
    if above == 0 and below == 0:
        return ON
    if below == 0:
        return FRONT
    if above == 0:
        return BACK
    return SPLIT


@inline_kernel
def _box_side(plane, epsilon, bounds, b):
    """FRONT or BACK when every point of box b is, by more than 2 epsilon, on that side (else SPLIT).

    Two bounds of the distance over the box, the tighter taken: its axis-aligned box, and its cylinder
    (a surface patch nearly tangent to the plane is far inside its box but clear of the plane by its
    cylinder).  The margin beyond each fragment's own test keeps their rounding from changing any side.
    """
    centre, radius, along = plane[3], 0.0, 0.0
    for k in range(3):
        centre += plane[k] * (0.5 * (bounds[b, LOW, k] + bounds[b, HIGH, k]) - plane[4 + k])
        radius += abs(plane[k]) * 0.5 * (bounds[b, HIGH, k] - bounds[b, LOW, k])
        along += plane[k] * bounds[b, AXIS, k]
    # |n x axis|: the sine between the plane's normal and the cylinder's axis, without cancellation
    across = _cross_norm(plane[0], plane[1], plane[2], bounds[b, AXIS, 0], bounds[b, AXIS, 1], bounds[b, AXIS, 2])
    low_a, high_a = along * bounds[b, SLAB, 0], along * bounds[b, SLAB, 1]
    disc = across * bounds[b, SLAB, 2]
    if min(radius, max(low_a, high_a) + disc) < -centre - 2.0 * epsilon:
        return BACK
    if min(radius, -min(low_a, high_a) + disc) < centre - 2.0 * epsilon:
        return FRONT
    return SPLIT


@inline_kernel
def _cross_norm(ax, ay, az, bx, by, bz):
    """|a x b| of two 3-vectors."""
    return np.sqrt((ay * bz - az * by) ** 2 + (az * bx - ax * bz) ** 2 + (ax * by - ay * bx) ** 2)


@inline_kernel
def _set_axis(bounds, b):
    """Box b's cylinder axis: the unit sum of its area vectors (any unit vector when they cancel)."""
    length = np.sqrt(bounds[b, AREA, 0] ** 2 + bounds[b, AREA, 1] ** 2 + bounds[b, AREA, 2] ** 2)
    for k in range(3):
        bounds[b, AXIS, k] = bounds[b, AREA, k] / length if length > 0.0 else (1.0 if k == 2 else 0.0)


@inline_kernel
def _leaf(b, start, count, links, bounds, items, frag_corner):
    """Make box b the leaf of ``items[start : start + count]``, bounding their corners."""
    links[b, LEFT], links[b, RIGHT], links[b, FIRST], links[b, SIZE] = -1, -1, start, count
    bounds[b, LOW, :], bounds[b, HIGH, :], bounds[b, AREA, :] = np.inf, -np.inf, 0.0
    for k in range(start, start + count):
        f = items[k]
        for axis in range(3):
            for c in range(3):
                bounds[b, LOW, axis] = min(bounds[b, LOW, axis], frag_corner[f, c, axis])
                bounds[b, HIGH, axis] = max(bounds[b, HIGH, axis], frag_corner[f, c, axis])
            # doubled area vector: cross(p1 - p0, p2 - p0), component ``axis``
            i, j = (axis + 1) % 3, (axis + 2) % 3
            bounds[b, AREA, axis] += ((frag_corner[f, 1, i] - frag_corner[f, 0, i])
                                      * (frag_corner[f, 2, j] - frag_corner[f, 0, j])
                                      - (frag_corner[f, 1, j] - frag_corner[f, 0, j])
                                      * (frag_corner[f, 2, i] - frag_corner[f, 0, i]))
    _set_axis(bounds, b)
    # the cylinder about the box's centre: every corner's height along the axis and distance from it
    low, high, radius = np.inf, -np.inf, 0.0
    for k in range(start, start + count):
        for c in range(3):
            height, rx, ry, rz = _split_offset(bounds, b, frag_corner[items[k], c, 0], frag_corner[items[k], c, 1],
                                               frag_corner[items[k], c, 2])
            low, high = min(low, height), max(high, height)
            radius = max(radius, np.sqrt(rx * rx + ry * ry + rz * rz))
    bounds[b, SLAB, 0], bounds[b, SLAB, 1], bounds[b, SLAB, 2] = low, high, radius


@inline_kernel
def _split_offset(bounds, b, x, y, z):
    """The offset of point (x, y, z) from box b's centre: its height along b's axis and the rest (a 3-vector)."""
    ox = x - 0.5 * (bounds[b, LOW, 0] + bounds[b, HIGH, 0])
    oy = y - 0.5 * (bounds[b, LOW, 1] + bounds[b, HIGH, 1])
    oz = z - 0.5 * (bounds[b, LOW, 2] + bounds[b, HIGH, 2])
    height = ox * bounds[b, AXIS, 0] + oy * bounds[b, AXIS, 1] + oz * bounds[b, AXIS, 2]
    return height, ox - height * bounds[b, AXIS, 0], oy - height * bounds[b, AXIS, 1], oz - height * bounds[b, AXIS, 2]


@inline_kernel
def _join(x, y, b, links, bounds):
    """Box tree x and y under box b; the other when one is empty (-1).  Returns the joined root.

    The cylinder of b holds its children's cylinders (tilted by the angle between the axes), and stays within
    the sphere around its axis-aligned box.
    """
    if x < 0:
        return y
    if y < 0:
        return x
    links[b, LEFT], links[b, RIGHT], links[b, FIRST], links[b, SIZE] = x, y, -1, links[x, SIZE] + links[y, SIZE]
    for axis in range(3):
        bounds[b, LOW, axis] = min(bounds[x, LOW, axis], bounds[y, LOW, axis])
        bounds[b, HIGH, axis] = max(bounds[x, HIGH, axis], bounds[y, HIGH, axis])
        bounds[b, AREA, axis] = bounds[x, AREA, axis] + bounds[y, AREA, axis]
    _set_axis(bounds, b)
    half = 0.5 * np.sqrt((bounds[b, HIGH, 0] - bounds[b, LOW, 0]) ** 2 + (bounds[b, HIGH, 1] - bounds[b, LOW, 1]) ** 2
                         + (bounds[b, HIGH, 2] - bounds[b, LOW, 2]) ** 2)
    low, high, radius = -half, half, half
    low_x, high_x, radius_x = _child_cylinder(bounds, b, x)
    low_y, high_y, radius_y = _child_cylinder(bounds, b, y)
    bounds[b, SLAB, 0] = max(low, min(low_x, low_y))
    bounds[b, SLAB, 1] = min(high, max(high_x, high_y))
    bounds[b, SLAB, 2] = min(radius, max(radius_x, radius_y))
    return b


@inline_kernel
def _child_cylinder(bounds, b, x):
    """Heights and distance from box b's axis that child x's cylinder spans: (low, high, radius)."""
    cos = bounds[b, AXIS, 0] * bounds[x, AXIS, 0] + bounds[b, AXIS, 1] * bounds[x, AXIS, 1] \
        + bounds[b, AXIS, 2] * bounds[x, AXIS, 2]
    sin = _cross_norm(bounds[b, AXIS, 0], bounds[b, AXIS, 1], bounds[b, AXIS, 2], bounds[x, AXIS, 0],
                      bounds[x, AXIS, 1], bounds[x, AXIS, 2])
    height, rx, ry, rz = _split_offset(bounds, b, 0.5 * (bounds[x, LOW, 0] + bounds[x, HIGH, 0]),
                                       0.5 * (bounds[x, LOW, 1] + bounds[x, HIGH, 1]),
                                       0.5 * (bounds[x, LOW, 2] + bounds[x, HIGH, 2]))
    low_x, high_x, radius_x = bounds[x, SLAB, 0], bounds[x, SLAB, 1], bounds[x, SLAB, 2]
    # a point of x: its centre + h axis_x + w (|w| <= radius_x, w normal to axis_x), seen from b's axis
    low = height + min(low_x * cos, high_x * cos) - radius_x * sin
    high = height + max(low_x * cos, high_x * cos) + radius_x * sin
    radius = np.sqrt(rx * rx + ry * ry + rz * rz) + max(abs(low_x), abs(high_x)) * sin + radius_x
    return low, high, radius


@kernel
def _initial_boxes(frag_corner, leaf_size):
    """A box tree over all fragments: leaves of ``leaf_size`` consecutive fragments, joined pairwise.

    Parameters
    ----------
    frag_corner : (n, 3, 6) float64
    leaf_size : int

    Returns
    -------
    links : (B, 4) int64
    bounds : (B, 5, 3) float64
        Rows LOW, HIGH, AREA, AXIS, SLAB of each box.
    items : (n,) int64
        The fragments of the leaves' ranges.
    root : int
        -1 for no fragments.
    depth : int
        Levels of the tree; splitting by planes never deepens it.
    """
    n = frag_corner.shape[0]
    leaves = (n + leaf_size - 1) // leaf_size
    links = np.empty((max(2 * leaves - 1, 0), 4), np.int64)
    bounds = np.empty((links.shape[0], 5, 3))
    items = np.arange(n)
    for b in range(leaves):
        _leaf(b, b * leaf_size, min(leaf_size, n - b * leaf_size), links, bounds, items, frag_corner)
    level, used, depth = np.arange(leaves), leaves, min(leaves, 1)
    while level.shape[0] > 1:
        upper = np.empty((level.shape[0] + 1) // 2, np.int64)
        for k in range(level.shape[0] // 2):
            upper[k] = _join(level[2 * k], level[2 * k + 1], used, links, bounds)
            used += 1
        if level.shape[0] % 2:
            upper[-1] = level[-1]
        level = upper
        depth += 1
    return links, bounds, items, level[0] if leaves else -1, depth


@inline_kernel
def _fragment_at(root, rank, links, items):
    """The fragment of rank ``rank`` (in leaf order) under box ``root``."""
    b = root
    while links[b, LEFT] >= 0:
        left = links[b, LEFT]
        if rank < links[left, SIZE]:
            b = left
        else:
            rank -= links[left, SIZE]
            b = links[b, RIGHT]
    return items[links[b, FIRST] + rank]


@kernel
def _score(root, plane, own, epsilon, best, links, bounds, items, frag_face, frag_corner, stack):
    """Count the fragments under box ``root`` on each side of a candidate plane, and what splitting by it takes.

    Returns
    -------
    counts : (4,) tuple of int
        Fragments ON, FRONT, BACK and SPLIT (indexed by side); ON is -1 and the rest incomplete once the
        plane's score is sure to exceed ``best``.
    opened, opened_items : int
        Boxes the plane crosses, fragments in the leaves among them.
    """
    on, front, back, splits, opened, opened_items = 0, 0, 0, 0, 0, 0
    stack[0] = root
    top = 1
    while top > 0:
        top -= 1
        b = stack[top]
        side = _box_side(plane, epsilon, bounds, b)
        if side == FRONT:
            front += links[b, SIZE]
        elif side == BACK:
            back += links[b, SIZE]
        elif links[b, LEFT] >= 0:
            opened += 1
            stack[top], stack[top + 1] = links[b, RIGHT], links[b, LEFT]
            top += 2
        else:
            opened += 1
            opened_items += links[b, SIZE]
            for k in range(links[b, FIRST], links[b, FIRST] + links[b, SIZE]):
                side = _side(plane, own, epsilon, frag_face, frag_corner, items[k])
                on += side == ON
                front += side == FRONT
                back += side == BACK
                splits += side == SPLIT
            if SPLIT_WEIGHT * splits > best:
                return (-1, front, back, splits), opened, opened_items
    return (on, front, back, splits), opened, opened_items


@inline_kernel
def _rank(cache_count, j):
    """Score of candidate j (``SPLIT_WEIGHT * splits + |front - back|``); NO_SCORE when its counts are incomplete."""
    if cache_count[j, ON] < 0:
        return NO_SCORE
    return SPLIT_WEIGHT * cache_count[j, SPLIT] + abs(cache_count[j, FRONT] - cache_count[j, BACK])


@kernel
def _choose(root, node, carried, first_rank, cache_face, cache_count, candidates, start, epsilon, face_plane, links,
            bounds, items, frag_face, frag_corner, stack):
    """Pick the plane of node ``node`` (its fragments under box ``root``) among its candidates.

    Entries ``0 .. carried - 1`` of ``cache_face`` (C,) and ``cache_count`` (C, 4) are candidates carried from
    the parent, with their counts for this node; fresh candidates fill the entries up to ``candidates``,
    evenly spaced in the leaves' order from rank ``first_rank`` (-1: from the node's offset).

    Returns
    -------
    pick : int
        The winner's entry: the last of the lowest scores (a fresh one on ties: its boxes are still in cache).
    entries : int
        Entries filled.
    opened, opened_items : int
        What splitting by the winner takes (-1 for a carried winner: not counted at this node).
    first_rank : int
        The first fresh candidate's rank.
    """
    size = links[root, SIZE]
    fresh = min(candidates - carried, size)
    if first_rank < 0:
        first_rank = int((start + node * GOLDEN) % 1.0 * size / fresh)
    best, pick, opened, opened_items = NO_SCORE, -1, -1, -1
    for j in range(carried):
        if _rank(cache_count, j) <= best:
            best, pick = _rank(cache_count, j), j
    for j in range(fresh):
        face = frag_face[_fragment_at(root, (first_rank + j * size // fresh) % size, links, items)]
        counts, boxes, leaf_items = _score(root, _plane(face_plane, face), face, epsilon, best, links, bounds, items,
                                           frag_face, frag_corner, stack)
        e = carried + j
        cache_face[e] = face
        cache_count[e, ON], cache_count[e, FRONT], cache_count[e, BACK], cache_count[e, SPLIT] = counts
        if _rank(cache_count, e) <= best and cache_count[e, ON] >= 0:
            best, pick, opened, opened_items = _rank(cache_count, e), e, boxes, leaf_items
    return pick, carried + fresh, opened, opened_items, first_rank


@kernel
def _carry(pick, entries, cache_face, cache_count, face_plane, epsilon, frag_face, frag_corner, removed):
    """Candidates for the one child of a node whose plane only took ``removed`` (M,) out of its fragments.

    The others' counts lose the removed fragments, which leaves them exact for the child.  Dropped: the
    winner, candidates with incomplete counts, and those with no fragment left in their plane.  Returns how
    many are kept, moved to the first entries.
    """
    kept = 0
    for j in range(entries):
        if j == pick or cache_count[j, ON] < 0:
            continue
        plane = _plane(face_plane, cache_face[j])
        for f in removed:
            cache_count[j, _side(plane, cache_face[j], epsilon, frag_face, frag_corner, f)] -= 1
        if cache_count[j, ON] > 0:
            cache_face[kept] = cache_face[j]
            cache_count[kept, :] = cache_count[j, :]
            kept += 1
    return kept


@inline_kernel
def _put(poly, side, n, frag_corner, f, c):
    """Append corner c of fragment f to polygon ``side``; returns its new corner count."""
    for k in range(6):
        poly[side, n, k] = frag_corner[f, c, k]
    return n + 1


@inline_kernel
def _has_area(poly, side, a, b, c):
    """Whether triangle (a, b, c) of polygon ``side`` has a nonzero cross product."""
    ux, uy, uz = poly[side, b, 0] - poly[side, a, 0], poly[side, b, 1] - poly[side, a, 1], \
        poly[side, b, 2] - poly[side, a, 2]
    vx, vy, vz = poly[side, c, 0] - poly[side, a, 0], poly[side, c, 1] - poly[side, a, 1], \
        poly[side, c, 2] - poly[side, a, 2]
    return uy * vz - uz * vy != 0.0 or uz * vx - ux * vz != 0.0 or ux * vy - uy * vx != 0.0


@inline_kernel
def _precedes(frag_corner, f, a, b):
    """Whether corner a of fragment f is lexicographically before corner b (world coordinates)."""
    for k in range(3):
        if frag_corner[f, a, k] != frag_corner[f, b, k]:
            return frag_corner[f, a, k] < frag_corner[f, b, k]
    return True


@inline_kernel
def _fan(poly, side, n, face, frag_face, frag_corner, g):
    """Fan-triangulate polygon ``side`` (n corners) into fragments g, g + 1, ...; returns how many."""
    made = 0
    for j in range(1, n - 1):
        if _has_area(poly, side, 0, j, j + 1):
            for c, corner in ((0, 0), (1, j), (2, j + 1)):
                for k in range(6):
                    frag_corner[g + made, c, k] = poly[side, corner, k]
            frag_face[g + made] = face
            made += 1
    return made


@kernel
def _cut(f, plane, epsilon, frag_face, frag_corner, g, poly):
    """Cut fragment f by the plane into new fragments g, g + 1, ..., the front pieces first.

    ``poly`` : (2, 4, 6) float64 scratch for the front and back polygons.  Returns the front and back piece counts.
    """
    d = (_distance(plane, frag_corner, f, 0), _distance(plane, frag_corner, f, 1),
         _distance(plane, frag_corner, f, 2))
    n_front, n_back = 0, 0
    for a in range(3):
        b = (a + 1) % 3
        if d[a] >= -epsilon:
            n_front = _put(poly, 0, n_front, frag_corner, f, a)
        if d[a] <= epsilon:
            n_back = _put(poly, 1, n_back, frag_corner, f, a)
        if (d[a] < -epsilon and d[b] > epsilon) or (d[a] > epsilon and d[b] < -epsilon):
            # the crossing from the canonical endpoint: the neighbour across the edge gets the same bits
            lo, hi = (a, b) if _precedes(frag_corner, f, a, b) else (b, a)
            t = d[lo] / (d[lo] - d[hi])
            for k in range(6):
                x = frag_corner[f, lo, k] + t * (frag_corner[f, hi, k] - frag_corner[f, lo, k])
                poly[0, n_front, k] = x
                poly[1, n_back, k] = x
            n_front += 1
            n_back += 1
    made_front = _fan(poly, 0, n_front, frag_face[f], frag_face, frag_corner, g)
    return made_front, _fan(poly, 1, n_back, frag_face[f], frag_face, frag_corner, g + made_front)


@inline_kernel
def _take(used, rows):
    """Start of ``rows`` new items at the end of the item array."""
    start = used[ITEMS]
    used[ITEMS] += rows
    return start


@kernel
def _split_leaf(b, plane, own, epsilon, links, bounds, items, frag_face, frag_corner, listed, used, poly, front,
                back):
    """Split leaf box b by the plane of face ``own``.

    Fragments in the plane are appended to ``listed``, cut ones replaced by their pieces.  Box b is reused
    for one leaf, and its item range for what fits in it.  ``front`` and ``back`` are scratch (at least twice
    the leaf's fragments).

    Returns
    -------
    front_leaf, back_leaf : int
        -1 for none.
    changed : bool
        False when the whole leaf went to one side as it was.
    """
    first, count = links[b, FIRST], links[b, SIZE]
    n_front, n_back, taken = 0, 0, 0
    for k in range(first, first + count):
        f = items[k]
        side = _side(plane, own, epsilon, frag_face, frag_corner, f)
        if side == ON:
            listed[used[LISTED]] = f
            used[LISTED] += 1
        elif side == FRONT:
            front[n_front] = f
            n_front += 1
        elif side == BACK:
            back[n_back] = f
            n_back += 1
        else:
            g = used[FRAGMENTS]
            made_front, made_back = _cut(f, plane, epsilon, frag_face, frag_corner, g, poly)
            for j in range(made_front):
                front[n_front + j] = g + j
            for j in range(made_back):
                back[n_back + j] = g + made_front + j
            n_front, n_back = n_front + made_front, n_back + made_back
            used[FRAGMENTS] = g + made_front + made_back
        taken += side == ON or side == SPLIT
    if taken == 0 and n_back == 0:
        return b, -1, False
    if taken == 0 and n_front == 0:
        return -1, b, False
    start_front = first if n_front <= count else _take(used, n_front)
    free = first + n_front if n_front <= count else first
    start_back = free if n_back <= first + count - free else _take(used, n_back)
    items[start_front:start_front + n_front] = front[:n_front]
    items[start_back:start_back + n_back] = back[:n_back]
    used[LARGEST] = max(used[LARGEST], n_front, n_back)
    leaf_front, leaf_back = -1, -1
    if n_front > 0:
        leaf_front = b
        _leaf(b, start_front, n_front, links, bounds, items, frag_corner)
    if n_back > 0:
        leaf_back = b if n_front == 0 else used[BOXES]
        used[BOXES] += leaf_back != b
        _leaf(leaf_back, start_back, n_back, links, bounds, items, frag_corner)
    return leaf_front, leaf_back, True


@kernel
def _partition(root, plane, own, epsilon, links, bounds, items, frag_face, frag_corner, listed, used, poly, stack,
               results, front, back):
    """Split the box tree at ``root`` by the plane of face ``own``: returns the front and back roots (-1: none).

    Post-order over the boxes the plane crosses (``~b`` on the stack: b's children are done); a box wholly on
    one side goes there whole, and so does one whose children went there unchanged.  ``results`` (k, 3) holds
    the finished subtrees' front and back roots and whether they changed; ``front``, ``back``: leaf scratch.
    """
    stack[0] = root
    top, done = 1, 0
    while top > 0:
        top -= 1
        b = stack[top]
        if b < 0:
            b, done = ~b, done - 2
            left, right = results[done], results[done + 1]
            if not left[2] and not right[2] and left[0] == right[0] == -1:
                results[done, 0], results[done, 1], results[done, 2] = -1, b, False
            elif not left[2] and not right[2] and left[1] == right[1] == -1:
                results[done, 0], results[done, 1], results[done, 2] = b, -1, False
            else:
                # join the children's front parts, and their back parts, reusing box b for one of them
                front_root = _join(left[0], right[0], b, links, bounds)
                spare = b if front_root != b else used[BOXES]
                back_root = _join(left[1], right[1], spare, links, bounds)
                used[BOXES] += back_root == spare and spare != b
                results[done, 0], results[done, 1], results[done, 2] = front_root, back_root, True
            done += 1
            continue
        side = _box_side(plane, epsilon, bounds, b)
        if side == FRONT:
            results[done, 0], results[done, 1], results[done, 2] = b, -1, False
        elif side == BACK:
            results[done, 0], results[done, 1], results[done, 2] = -1, b, False
        elif links[b, LEFT] < 0:
            results[done, 0], results[done, 1], results[done, 2] = _split_leaf(
                b, plane, own, epsilon, links, bounds, items, frag_face, frag_corner, listed, used, poly, front, back)
        else:
            stack[top], stack[top + 1], stack[top + 2] = ~b, links[b, RIGHT], links[b, LEFT]
            top += 3
            continue
        done += 1
    return results[0, 0], results[0, 1]


@kernel
def _build(links, bounds, items, root, box_depth, frag_face, frag_corner, face_plane, epsilon, candidates, start):
    """Build the BSP tree over the box tree at ``root``, depth first with an explicit stack.

    Parameters
    ----------
    links, bounds, items, root, box_depth
        The box tree of :func:`_initial_boxes`.
    frag_face : (n,) int64
    frag_corner : (n, 3, 6) float64
        The fragments (initially the kept faces): positions, then barycentrics.
    face_plane : (F, 7) float64
        Planes about an origin (:func:`_local_planes`).
    epsilon : float
    candidates : int
    start : float
        The root's candidate offset in [0, 1).

    Returns
    -------
    frag_face, frag_corner
        Every fragment made (the ones cut included).
    node_face : (N,) int64
        The face whose plane each node's is.
    node_links : (N, 4) int64
        Front child, back child, first and count of the node's fragments in ``listed``.
    listed : (M,) int64
    depth : int
    """
    n = frag_face.shape[0]
    used = np.array([links.shape[0], items.shape[0], n, 0, min(n, LEAF_SIZE)], np.int64)
    listed = np.empty(n, np.int64)
    node_face, node_links = np.empty(n, np.int64), np.empty((n, 4), np.int64)
    work = np.empty((max(n, 1), 3), np.int64)  # node, box tree and level of the subtrees still to build
    stack, results = np.empty(4 * box_depth + 8, np.int64), np.empty((4 * box_depth + 8, 3), np.int64)
    front_scratch, back_scratch = np.empty(0, np.int64), np.empty(0, np.int64)
    cache_face, cache_count = np.empty(candidates, np.int64), np.empty((candidates, 4), np.int64)
    poly = np.empty((2, 4, 6))
    nodes, top, depth, carried, carried_node, carried_rank = 0, 0, 0, 0, -1, -1
    if root >= 0:
        work[0, 0], work[0, 1], work[0, 2] = 0, root, 1
        nodes, top = 1, 1
    while top > 0:
        top -= 1
        node, box, level = work[top, 0], work[top, 1], work[top, 2]
        depth = max(depth, level)
        carry = node == carried_node
        pick, entries, opened, opened_items, first_rank = _choose(
            box, node, carried if carry else 0, carried_rank if carry else -1, cache_face, cache_count, candidates,
            start, epsilon, face_plane, links, bounds, items, frag_face, frag_corner, stack)
        own, plane = cache_face[pick], _plane(face_plane, cache_face[pick])
        splits = cache_count[pick, SPLIT]
        # one side empty, nothing cut (a convex part's chain): the one child is this node less the plane's fragments
        chain = splits == 0 and (cache_count[pick, FRONT] == 0 or cache_count[pick, BACK] == 0)
        if chain:  # it makes no box, item or fragment (the counts are exact: boxes' tests agree with fragments')
            opened, opened_items = 0, 0
        elif opened < 0:
            _, opened, opened_items = _score(box, plane, own, epsilon, NO_SCORE, links, bounds, items, frag_face,
                                             frag_corner, stack)
        # room for the worst case: a cut makes at most 3 pieces, an opened box at most one new box
        frag_face = _reserve(frag_face, used[FRAGMENTS] + 3 * splits)
        frag_corner = _reserve(frag_corner, used[FRAGMENTS] + 3 * splits)
        links, bounds = _reserve(links, used[BOXES] + opened), _reserve(bounds, used[BOXES] + opened)
        items = _reserve(items, used[ITEMS] + opened_items + 2 * splits)
        listed = _reserve(listed, used[LISTED] + cache_count[pick, ON])
        front_scratch = _reserve(front_scratch, 2 * used[LARGEST])
        back_scratch = _reserve(back_scratch, 2 * used[LARGEST])
        first = used[LISTED]
        front, back = _partition(box, plane, own, epsilon, links, bounds, items, frag_face, frag_corner, listed,
                                 used, poly, stack, results, front_scratch, back_scratch)
        if used[LISTED] == first:  # the plane's own face was not found: the build would never end
            raise RuntimeError("BSP build: a node's plane took none of its fragments (inconsistent plane tests)")
        node_face, node_links = _reserve(node_face, nodes + 2), _reserve(node_links, nodes + 2)
        work = _reserve(work, top + 2)
        node_face[node] = own
        node_links[node, 0], node_links[node, 1] = -1, -1
        node_links[node, 2], node_links[node, 3] = first, used[LISTED] - first
        for column, child in ((0, front), (1, back)):
            if child >= 0:
                node_links[node, column] = nodes
                work[top, 0], work[top, 1], work[top, 2] = nodes, child, level + 1
                nodes, top = nodes + 1, top + 1
        carried_node = -1
        if chain and max(front, back) >= 0:
            # the child is popped next: it takes the other candidates along, and draws the fresh one where this
            # node's first was (the next fragment along the leaves, as this node's are gone)
            carried = _carry(pick, entries, cache_face, cache_count, face_plane, epsilon, frag_face, frag_corner,
                             listed[first:used[LISTED]])
            carried_node, carried_rank = nodes - 1, first_rank
    return (frag_face[:used[FRAGMENTS]], frag_corner[:used[FRAGMENTS]], node_face[:nodes], node_links[:nodes],
            listed[:used[LISTED]], depth)


@kernel
def _back_to_front(node_plane, node_front, node_back, node_first, node_count, node_fragments, eye):
    """(M,) int64 fragments back to front from ``eye``: in-order, far subtree first (``~v``: node v's list)."""
    out = np.empty(node_fragments.shape[0], np.int64)
    if node_plane.shape[0] == 0:
        return out
    stack = np.empty(2 * node_plane.shape[0] + 1, np.int64)
    stack[0] = 0
    top, k = 1, 0
    while top > 0:
        top -= 1
        v = stack[top]
        if v < 0:
            for i in range(node_first[~v], node_first[~v] + node_count[~v]):
                out[k] = node_fragments[i]
                k += 1
            continue
        s = node_plane[v, 0] * eye[0] + node_plane[v, 1] * eye[1] + node_plane[v, 2] * eye[2] + node_plane[v, 3]
        # the eye in front: the back subtree is farther, drawn first (popped first: pushed last)
        near, far = (node_front[v], node_back[v]) if s > 0.0 else (node_back[v], node_front[v])
        if near >= 0:
            stack[top] = near
            top += 1
        stack[top] = ~v
        top += 1
        if far >= 0:
            stack[top] = far
            top += 1
    return out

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
plane minimising ``8 * splits + |front - back|`` (fragment counts;
the last candidate on ties).  Candidates are evenly spaced in the node's
fragment order from a per-node offset (the seed's first draw, then the golden
ratio added per node).  A node whose plane took only its own fragments (one
side empty, nothing cut) has a single child, which keeps the other candidates
with their counts less the fragments taken (still exact) and draws the missing
one at its parent's first rank, now the next fragment along the leaves: in a
convex part's chain, where all candidates tie, the fresh one wins, and its
boxes are still in cache for the split.

Speed: a node's fragments are held as a bounding-box tree (leaves of 8
fragments, built once along a Morton curve).  A box wholly on
one side of a plane is counted and moved whole, so the long chains of
autopartitions (a convex mesh is one chain: every face has all others
behind it) cost the boxes near the plane, not every fragment at every node.
Splitting the tree by a plane splits only the boxes the plane crosses.

The build and the traversal are ``castline._core``'s (``src/core/raster/bsp/``:
``plane`` the sides, ``cut`` the split, ``boxes`` the box tree, ``choice`` the
plane choice, ``partition`` and ``build`` the tree, ``order`` back to front);
this module computes the face planes, the epsilon and the Morton order, and
numbers the finished tree's fragments.
"""

import numpy as np

from castline import _core
from castline.records import record
from castline.world import DEGENERATE_AREA

EPSILON_RELATIVE = 1e-9  # default on-plane tolerance, relative to the bounding-box diagonal
RESOLUTION = 2.0**-44  # epsilon must be at least this times the box diagonal (~50 roundings of a distance)
RESOLUTION_WORLD = 2.0**-50  # and this times the largest coordinate (4 roundings of a cut point's coordinates)


@record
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
        eye = np.ascontiguousarray(eye, np.float64).reshape(3)
        order = np.empty(len(self.node_fragments), np.int64)
        _core.bsp_back_to_front(self.node_plane, self.node_front, self.node_back, self.node_first, self.node_count,
                                self.node_fragments, eye, order)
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
    start = float(np.random.default_rng(seed).random())
    built = _core.bsp_build(kept, np.ascontiguousarray(corners[kept]), _local_planes(face_plane, corners, kept),
                            epsilon, candidates, start)
    return _tree(built, len(kept), face_plane, epsilon)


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


def _tree(built, n_kept, face_plane, epsilon):
    """The BSPTree of the build's live fragments (those listed at nodes), renumbered by source face.

    ``built`` is ``castline._core.bsp_build``'s dict.  Fragments ``n_kept`` and up were made by splits; the
    others are the kept faces themselves.
    """
    frag_face, listed = built["fragment_face"], built["listed"]
    live = listed[np.lexsort((listed, frag_face[listed]))]
    renumber = np.empty(len(frag_face), np.int64)
    renumber[live] = np.arange(len(live))
    return BSPTree(fragment_face=frag_face[live], fragment_bary=built["fragment_bary"][live],
                   fragment_positions=built["fragment_positions"][live], node_plane=face_plane[built["node_face"]],
                   node_front=built["node_front"], node_back=built["node_back"], node_first=built["node_first"],
                   node_count=built["node_count"], node_fragments=renumber[listed], epsilon=epsilon,
                   split_faces=int(np.unique(frag_face[live[live >= n_kept]]).size), depth=int(built["depth"]))

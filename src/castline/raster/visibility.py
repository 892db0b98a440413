"""The object-order pipeline's hidden-surface stage: z-buffer, painter's algorithm, Warnock or a BSP tree.

Each algorithm resolves screen triangles into a winning triangle per sample,
so the same sample rebuild, shading and film follow.  Z-buffer, painter and
Warnock draw the vertex stage's triangles; the BSP tree draws its fragments
(source faces split by its planes), whose corners carry their barycentrics
in the source face, so a sample's barycentrics are still those of the source
face.
"""

import hashlib

import numpy as np

from castline.raster.clip import ScreenTriangles, vertex_stage
from castline.raster.traverse import tile_bins, traverse
from castline.records import record
from castline.scene.schema import VISIBILITIES as VISIBILITY  # the scene key's choices
from castline.world import WorldMesh, dropped_faces

_TREES = {}  # the last BSP trees built, by a digest of their world geometry (a tree is view-independent)
KEPT_TREES = 2


@record(frozen=False)
class Visibility:
    """What a hidden-surface algorithm produced.

    Attributes
    ----------
    tri_buf : (k, height, width) int32
        Index into ``triangles`` of the triangle each sample shows; -1: none.
    zbuf : (k, height, width) int32 or float32
        Depth of that triangle at the sample, in the camera's format.
    triangles : ScreenTriangles
    stats : dict
        The algorithm's own counts (see :func:`resolve_visibility`).
    report : PainterReport or None
        The painter's ambiguities.
    """

    tri_buf: np.ndarray
    zbuf: np.ndarray
    triangles: ScreenTriangles
    stats: dict
    report: object = None


def resolve_visibility(method, tris, camera, pattern, *, algorithm="lee", fill_rule="top-left", bsp=None,
                       depth_ties="first", coverage="fixed"):
    """The winning triangle of every sample by ``method``.

    Parameters
    ----------
    method : {"zbuffer", "painter", "warnock", "bsp"}
    tris : ScreenTriangles
        The vertex stage's triangles (BSP: unused, its fragments are drawn).
    camera : CameraModel
    pattern : SamplePattern
    algorithm : {"lee", "scanline"}
        Traversal of z-buffer, painter and BSP drawing (Warnock tests its regions itself).
    fill_rule : {"top-left", "none"}
    bsp : BSPFrame, optional
        The BSP tree's fragments as this camera sees them (``method`` "bsp").
    depth_ties : {"first", "last"}
        The z-buffer's equal depths (``method`` "zbuffer"; the others have their own order).
    coverage : {"fixed", "float"}
        The traversal's edge test (:func:`castline.raster.traverse.traverse`); Warnock's regions are fixed point.

    Returns
    -------
    Visibility
        ``stats``: painter ``ambiguous pairs``, ``misordered``, ``crossing``, ``cycles`` and the
        ``samples unlike the z-buffer`` (a second, z-buffered traversal counts them);
        Warnock ``regions``, ``deepest`` and its leaves; BSP ``fragments``, ``split faces``, ``tree depth``.
    """
    if method == "zbuffer":
        tri_buf, zbuf = traverse(tris, camera, pattern, algorithm=algorithm, fill_rule=fill_rule, depth_ties=depth_ties,
                                 coverage=coverage)
        return Visibility(tri_buf, zbuf, tris, {})
    if method == "painter":
        from castline.raster.painter import ambiguities, depth_order, reordered

        order = depth_order(tris)
        drawn = reordered(tris, order)
        tri_buf, zbuf = traverse(drawn, camera, pattern, algorithm=algorithm, fill_rule=fill_rule, overwrite=True,
                                 coverage=coverage)
        bins = tile_bins(tris, camera, pattern)
        report = ambiguities(tris, bins, camera, order)
        # the samples it gets wrong: those whose face differs from the z-buffer's
        depth_tested, _ = traverse(tris, camera, pattern, algorithm=algorithm, fill_rule=fill_rule, bins=bins,
                                   coverage=coverage)
        wrong = int((shown_faces(drawn, tri_buf) != shown_faces(tris, depth_tested)).sum())
        stats = {"ambiguous pairs": report.overlapping, "misordered": report.misordered,
                 "crossing": report.crossing, "cycles": report.cycles, "samples unlike the z-buffer": wrong}
        return Visibility(tri_buf, zbuf, drawn, stats, report)
    if method == "warnock":
        from castline.raster.warnock import warnock

        tri_buf, zbuf, stats = warnock(tris, camera, pattern, fill_rule=fill_rule)
        return Visibility(tri_buf, zbuf, tris, stats)
    if method == "bsp":
        tri_buf, zbuf = traverse(bsp.back_to_front, camera, pattern, algorithm=algorithm, fill_rule=fill_rule,
                                 overwrite=True, coverage=coverage)
        return Visibility(tri_buf, zbuf, bsp.back_to_front, bsp.stats)
    raise ValueError(f"unknown visibility {method!r} (choose from {', '.join(VISIBILITY)})")


def bsp_tree(world):
    """The BSP tree of ``world``'s faces (faces without area left out), built once per geometry.

    The tree does not depend on the camera, so the warm-up frame, the comparison and the render of one
    scene share it: the last ``KEPT_TREES`` trees are kept, keyed by a digest of the vertices and faces.
    """
    from castline.raster.bsp import build_bsp

    key = hashlib.blake2b(world.positions.tobytes() + world.faces.tobytes() + world.degenerate.tobytes(),
                          digest_size=16).digest()
    if key not in _TREES:
        while len(_TREES) >= KEPT_TREES:
            _TREES.pop(next(iter(_TREES)))
        _TREES[key] = build_bsp(world.positions, world.faces, skip=world.degenerate)
    return _TREES[key]


def shown_faces(tris, tri_buf):
    """The source face each sample of an id buffer over ``tris`` shows (-1: none), in ``tri_buf``'s shape."""
    return np.where(tri_buf >= 0, tris.face[np.maximum(tri_buf, 0)], -1)


@record
class BSPFrame:
    """A BSP tree's fragments projected for one camera, in both traversal orders.

    Attributes
    ----------
    back_to_front : ScreenTriangles
        The fragments the camera draws (culled and clipped like faces), with
        ``face`` the source face and ``clip_bary`` each corner's barycentrics
        in it.
    stats : dict
        ``fragments``, ``split faces``, ``tree depth``.
    """

    back_to_front: ScreenTriangles
    stats: dict

    @property
    def front_to_back(self):
        """``back_to_front`` reversed (a clipped fragment's pieces share its plane and do not overlap, so
        their own order is free)."""
        from castline.raster.painter import reordered

        return reordered(self.back_to_front, np.arange(len(self.back_to_front.face))[::-1])


def bsp_frame(tree, world, camera, closed):
    """Project ``tree``'s fragments of ``world`` for ``camera``, dropping those of dropped faces.

    Parameters
    ----------
    tree : BSPTree
        Built over ``world``'s faces.
    world : WorldMesh
    camera : CameraModel
    closed : (O,) bool

    Returns
    -------
    BSPFrame
    """
    dropped = dropped_faces(world, camera, closed)
    order = tree.order(camera.eye_world, back_to_front=True)
    back_to_front = _project_fragments(tree, order, world, camera, dropped)
    stats = {"fragments": int(len(tree.fragment_face)), "split faces": int(tree.split_faces),
             "tree depth": int(tree.depth)}
    return BSPFrame(back_to_front, stats)


def _project_fragments(tree, order, world, camera, dropped):
    """The vertex stage over fragments ``order`` as faces of their own; pieces mapped back to source faces."""
    source = tree.fragment_face[order]
    m = len(order)
    fragments = WorldMesh(
        positions=tree.fragment_positions[order].reshape(-1, 3), faces=np.arange(3 * m, dtype=np.int32).reshape(m, 3),
        normals=np.zeros((3 * m, 3)), face_normals=world.face_normals[source],
        face_object=np.zeros(m, np.int32), face_offset=np.array([0, m]), vertex_offset=np.array([0, 3 * m]),
        has_normals=np.zeros(1, bool), degenerate=dropped[source], uvs=np.zeros((3 * m, 2)),
        has_uvs=np.zeros(1, bool))
    # a fragment of a dropped face is dropped itself; no other rule applies (closed is all False)
    tris = vertex_stage(fragments, camera, np.zeros(1, bool))
    fragment = tris.face  # the fragment's position in ``order``
    pieces = np.repeat(np.eye(3)[None], len(fragment), axis=0)
    clipped = tris.clip_slot >= 0
    pieces[clipped] = tris.clip_bary[tris.clip_slot[clipped]]
    # corner barycentrics in the source face: (piece corner in fragment) @ (fragment corner in source)
    clip_bary = pieces @ tree.fragment_bary[order][fragment]
    return ScreenTriangles(tris.xy, tris.z, tris.inv_w, np.arange(len(fragment), dtype=np.int64), clip_bary,
                           source[fragment].astype(np.int64))

"""Painter's algorithm: triangles sorted by depth and drawn back to front, with its ambiguities found and reported.

The sort key is a triangle's farthest screen z (its largest corner z), so
the triangle reaching deepest is drawn first; equal keys keep submission
order.  Drawing overwrites without a depth test.  The order is right for a
pair of triangles unless their footprints overlap *and* their depth ranges
overlap: :func:`ambiguities` finds every such pair on screen, decides from
their planes which one is in front over the overlap (or that they cross, or
are coplanar), and reports the pairs the sort gets wrong and the cycles of
the "in front of" relation, which no order can draw.
"""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from castline import _core
from castline.raster.clip import ScreenTriangles
from castline.raster.traverse import TILE
from castline.records import record

# Relation of a pair (a, b), a < b (src/core/raster/painter.h): which one is in front over the whole overlap, both
# in turn, or neither (coplanar: a depth tie, which the z-buffer gives to the first drawn and the painter to the last).
A_FRONT, B_FRONT, CROSSING, TIED = _core.A_FRONT, _core.B_FRONT, _core.CROSSING, _core.TIED


def depth_order(tris):
    """(T,) int64 drawing order of :class:`ScreenTriangles`: farthest corner z first, ties in submission order."""
    return np.argsort(-tris.z.max(axis=1), kind="stable")


def reordered(tris, order):
    """``tris`` with its triangles in ``order`` (clipped pieces keep their slots in ``clip_bary``)."""
    return ScreenTriangles(tris.xy[order], tris.z[order], tris.inv_w[order], tris.clip_slot[order], tris.clip_bary,
                           tris.face[order], tris.culled)


@record
class PainterReport:
    """Where the painter's order is ambiguous, and where it is wrong.

    Attributes
    ----------
    candidates : int
        Pairs whose screen boxes and depth ranges overlap.
    overlapping : int
        Of those, pairs whose footprints overlap (intersection area > 0): the ambiguous pairs.
    misordered : int
        Ambiguous pairs with one triangle in front over the whole overlap, drawn first by the sort.
    crossing : int
        Ambiguous pairs whose planes cross inside the overlap: no order of whole triangles draws them right.
    tied : int
        Coplanar overlapping pairs (the z-buffer keeps the first drawn, the painter the last).
    cycles : int
        Cycles of the "in front of" relation (strongly connected groups of more than one triangle).
    largest_cycle : int
        Triangles in the largest such group (0 without cycles).
    suspect : list of (m, 2) float64
        Screen polygons (the overlaps of misordered and crossing pairs) where the painter can be wrong.
    """

    candidates: int
    overlapping: int
    misordered: int
    crossing: int
    tied: int
    cycles: int
    largest_cycle: int
    suspect: list

    def suspect_samples(self, positions):
        """(n,) bool: which screen positions (n, 2) lie inside a suspect polygon (its edges included)."""
        inside = np.zeros(len(positions), bool)
        for polygon in self.suspect:
            edges = np.roll(polygon, -1, axis=0) - polygon
            to_point = positions[:, None, :] - polygon[None]
            cross = edges[None, :, 0] * to_point[..., 1] - edges[None, :, 1] * to_point[..., 0]
            inside |= (cross >= 0).all(axis=1) | (cross <= 0).all(axis=1)
        return inside

    def summary(self):
        return (f"painter: {self.overlapping} ambiguous pairs (overlapping footprints and depth ranges), "
                f"{self.misordered} misordered by the sort, {self.crossing} crossing, {self.tied} coplanar; "
                f"{self.cycles} cycle(s)" + (f", the largest of {self.largest_cycle} triangles" if self.cycles else ""))


def ambiguities(tris, bins, camera, order):
    """The :class:`PainterReport` of drawing ``tris`` in ``order``.

    Parameters
    ----------
    tris : ScreenTriangles
    bins : TileBins
        ``tris`` binned to tiles (pairs are looked for within tiles).
    camera : CameraModel
    order : (T,) int64
        Drawing order.
    """

    pairs = _core.candidate_pairs(bins.start, bins.items, bins.tiles_x, TILE, camera.width, camera.height, tris.xy,
                                  tris.z)
    count = len(pairs)
    relation, overlap = np.empty(count, np.int8), np.empty(count)
    polygons, sizes = np.empty((count, _core.POLYGON_CORNERS, 2)), np.empty(count, np.int64)
    _core.pair_relations(pairs, tris.xy, tris.z, relation, overlap, polygons, sizes)
    rank = np.empty(len(order), np.int64)
    rank[order] = np.arange(len(order))
    ambiguous = overlap > 0
    a_front = relation == A_FRONT
    front = np.where(a_front, pairs[:, 0], pairs[:, 1])
    back = np.where(a_front, pairs[:, 1], pairs[:, 0])
    ordered = ambiguous & ((relation == A_FRONT) | (relation == B_FRONT))
    misordered = ordered & (rank[front] < rank[back])
    crossing = ambiguous & (relation == CROSSING)
    cycles, largest = _cycles(back[ordered], front[ordered], len(order))
    suspect = [polygons[q, :sizes[q]].copy() for q in np.flatnonzero(misordered | crossing)]
    return PainterReport(int(count), int(ambiguous.sum()), int(misordered.sum()), int(crossing.sum()),
                         int((ambiguous & (relation == TIED)).sum()), cycles, largest, suspect)


def _cycles(back, front, n):
    """Count the strongly connected groups (> 1 triangle) of the graph back -> front, and the largest's size."""
    if len(back) == 0:
        return 0, 0
    graph = coo_matrix((np.ones(len(back)), (back, front)), shape=(n, n)).tocsr()
    _, labels = connected_components(graph, directed=True, connection="strong")
    sizes = np.bincount(labels)
    groups = sizes[sizes > 1]
    return int(len(groups)), int(groups.max()) if len(groups) else 0

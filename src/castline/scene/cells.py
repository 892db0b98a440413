"""The ``[[cells]]`` and ``[[portals]]`` of a scene file: rooms and the openings between them, for portal culling.

A scene declares cells with the objects inside them, and portals as planar
polygons between two cells::

    [[cells]]
    name = "hall"
    objects = ["hall-walls", "statue"]
    bounds = [[-5, 0, -5], [5, 3, 5]]   # optional; default: the box of its objects

    [[portals]]
    cells = ["hall", "study"]
    polygon = [[5, 0, -1], [5, 0, 1], [5, 2, 1], [5, 2, -1]]

The camera's cell is the one whose bounds hold its position (the smallest,
where bounds nest); objects in no cell are never portal culled.
"""

import numpy as np

from castline.records import record
from castline.scene.table import SceneTable


@record
class Cell:
    """A room: ``objects`` are indices into ``Scene.objects``; ``low``, ``high`` (3,) its world-space bounds."""

    name: str
    objects: tuple
    low: np.ndarray
    high: np.ndarray

    def holds(self, point):
        return bool(((point >= self.low) & (point <= self.high)).all())


@record
class Portal:
    """An opening between cells ``cells`` (two indices into ``Scene.cells``): ``polygon`` (m, 3) world corners."""

    cells: tuple
    polygon: np.ndarray


def read_cells(root, objects):
    """Cells and portals of the scene file's root table ``root`` (a :class:`castline.scene.table.SceneTable`), checked.

    Returns
    -------
    cells : tuple of Cell
    portals : tuple of Portal
    """
    names = [o.name for o in objects]
    cells, owner = [], {}
    for k, entry in enumerate(_entries(root, "cells")):
        t = SceneTable(entry, root.source, f"cells[{k}]", "cells")
        name = t.key("name")
        if any(c.name == name for c in cells):
            t.fail("name", f"cell {name!r} is declared twice")
        members = _string_list(t, "objects")
        indices = []
        for member in members:
            if names.count(member) != 1:
                t.fail("objects", f"{member!r} names {'no' if member not in names else 'more than one'} object "
                                  f"(objects: {', '.join(names)})")
            if member in owner:
                t.fail("objects", f"object {member!r} is already in cell {owner[member]!r}")
            owner[member] = name
            indices.append(names.index(member))
        if "bounds" in entry:
            t.used.add("bounds")
            bounds = entry["bounds"]
            if not isinstance(bounds, list) or len(bounds) != 2:
                t.fail("bounds", f"expected [[x, y, z], [x, y, z]] (low and high corners), got {bounds!r}")
            low, high = t.vector("bounds", bounds[0], 3), t.vector("bounds", bounds[1], 3)
            if not (low <= high).all():
                t.fail("bounds", f"the low corner {low.tolist()} must not exceed the high corner {high.tolist()}")
        elif indices:
            points = np.concatenate([objects[i].world_positions() for i in indices])
            low, high = points.min(axis=0), points.max(axis=0)
        else:
            t.fail("bounds", "a cell without objects needs bounds")
        t.finish()
        cells.append(Cell(name, tuple(indices), low, high))
    portals = []
    for k, entry in enumerate(_entries(root, "portals")):
        t = SceneTable(entry, root.source, f"portals[{k}]")
        pair = _string_list(t, "cells")
        if len(pair) != 2 or pair[0] == pair[1]:
            t.fail("cells", f"expected two different cell names, got {pair!r}")
        known = [c.name for c in cells]
        for name in pair:
            if name not in known:
                t.fail("cells", f"{name!r} is not a declared cell (cells: {', '.join(known) or 'none'})")
        t.used.add("polygon")
        polygon = entry.get("polygon")
        if not isinstance(polygon, list) or len(polygon) < 3:
            t.fail("polygon", f"expected a list of at least 3 corners [x, y, z], got {polygon!r}")
        corners = np.stack([t.vector(f"polygon[{c}]", corner, 3) for c, corner in enumerate(polygon)])
        fan = corners[1:] - corners[0]
        span = np.cross(fan[:-1], fan[1:]).sum(axis=0)  # twice the polygon's vector area
        if not np.linalg.norm(span) > 0.0:
            t.fail("polygon", "the portal's corners are collinear: it has no area")
        t.finish()
        portals.append(Portal((known.index(pair[0]), known.index(pair[1])), corners))
    return tuple(cells), tuple(portals)


def _entries(root, key):
    root.used.add(key)
    entries = root.data.get(key, [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        root.fail(key, f"expected an array of tables ([[{key}]]), got {entries!r}")
    return entries


def _string_list(t, key):
    value = t.data.get(key)
    t.used.add(key)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        t.fail(key, f"expected a list of names, got {value!r}")
    return value


def camera_cell(cells, eye):
    """Index of the cell holding ``eye`` (the smallest where several do), or -1."""
    holding = [k for k, c in enumerate(cells) if c.holds(eye)]
    if not holding:
        return -1
    return min(holding, key=lambda k: float(np.prod(cells[k].high - cells[k].low)))

"""The HTML report: one self-contained file, every image embedded as a ``data:`` URI, no network needed.

A page is a title, :class:`Section` s (one per scene or case) and the machine
and versions it was made on.  A section with renders gets the viewer (swipe
or overlay of any two renders), a zoom down to single pixels applied to all
its images alike, scroll-synchronised frames (:mod:`castline.report.html_assets`),
and signed difference heat maps with their colour bars; then its tables,
notes, the error-against-time plot where there is one, and the render plan.
"""

from dataclasses import field
from html import escape
from pathlib import Path

import numpy as np

from castline.records import record
from castline.report.html_assets import SCRIPT, STYLE
from castline.report.png import data_uri, image_uri

BAR_HEIGHT = 200  # pixels of a colour bar's strip (drawn 14 px wide by the style sheet)
MAX_ZOOM = 5  # the zoom control's top: 2^5 = 32 screen pixels per image pixel
SHOWN_WIDTH = 256  # the zoom a section opens at draws its images at least this wide (or at MAX_ZOOM)


@record(frozen=False)
class Table:
    """A table: ``caption``, the ``header`` cells and ``rows`` of cells (already text)."""

    caption: str
    header: list
    rows: list


@record(frozen=False)
class Section:
    """What the report shows of one scene (or stress case).

    Attributes
    ----------
    title : str
    renders : dict of str -> (h, w, 3) float array
        Display values in [0, 1], all of one size: side by side, in the viewer, zoomed together.
    differences : list of (str, (h, w) float array)
        Signed differences, each drawn as a blue-white-red heat map symmetric about 0 with its colour bar.
    tables : list of Table
    notes : list of (str, list of str)
        Captioned lists of lines (visibility causes, diagnoses, "not in the reference" notes, ...).
    plot : bytes or None
        A PNG (error against time), embedded as it is.
    plan : str or None
        The render plan (:meth:`castline.plan.Plan.format`).
    """

    title: str
    renders: dict = field(default_factory=dict)
    differences: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    plot: bytes = None
    plan: str = None


def _figure(label, uri, extra=""):
    return (f'<figure><figcaption>{escape(label)}</figcaption><div class="scroll">'
            f'<img alt="{escape(label)}" src="{uri}"{extra}></div></figure>')


def _options(labels, chosen):
    return "".join(f'<option value="{k}"{" selected" if k == chosen else ""}>{escape(label)}</option>'
                   for k, label in enumerate(labels))


def opening_zoom(width):
    """The zoom step (a power of 2) a section of ``width``-pixel images opens at: the least reaching SHOWN_WIDTH."""
    step = 0
    while step < MAX_ZOOM and width * 2**step < SHOWN_WIDTH:
        step += 1
    return step


def _viewer(labels, width):
    """The swipe/overlay viewer and the zoom control of a section with renders ``labels``, ``width`` pixels wide."""
    second = 1 if len(labels) > 1 else 0
    zoom = opening_zoom(width)
    return (f'<div class="controls">'
            f'<label>A <select class="pick-a">{_options(labels, 0)}</select></label>'
            f'<label>B <select class="pick-b">{_options(labels, second)}</select></label>'
            f'<label><select class="mode"><option value="swipe" selected>swipe</option>'
            f'<option value="overlay">overlay</option></select></label>'
            f'<label>A | B <input class="mix" type="range" min="0" max="100" value="50"></label>'
            f'<label>zoom <input class="zoom" type="range" min="0" max="{MAX_ZOOM}" value="{zoom}">'
            f' <span class="zoom-label">{2**zoom}x</span></label></div>'
            f'<div class="scroll stage"><div class="frame"><img class="under" alt="B"><img class="over" alt="A">'
            f'</div></div>')


def _heat(label, values):
    """A signed heat map (blue below 0, red above, symmetric limit; NaN and inf green) with its colour bar."""
    from castline.report.panels import NONFINITE, heat_map

    values = np.asarray(values, np.float64)
    finite = np.isfinite(values)
    limit = max(float(np.abs(values[finite]).max()) if finite.any() else 0.0, 1e-12)
    coloured = heat_map(np.where(finite, values, 0.0), -limit, limit, "diverging")
    coloured[~finite] = NONFINITE
    ramp = np.linspace(limit, -limit, BAR_HEIGHT)[:, None]
    bar = image_uri(heat_map(ramp, -limit, limit, "diverging"))
    return (f'<div class="heat">{_figure(label, image_uri(coloured))}'
            f'<div class="bar"><img alt="colour bar of {escape(label)}" src="{bar}">'
            f'<div class="labels"><span>{limit:+.3g}</span><span>0</span><span>{-limit:+.3g}</span></div></div></div>')


def _table(table):
    head = "".join(f"<th>{escape(str(cell))}</th>" for cell in table.header)
    body = "".join("<tr>" + "".join(f"<td>{escape(str(cell))}</td>" for cell in row) + "</tr>" for row in table.rows)
    return f"<h3>{escape(table.caption)}</h3><table><tr>{head}</tr>{body}</table>"


def _notes(caption, lines):
    items = "".join(f"<li>{escape(line)}</li>" for line in lines)
    return f"<h3>{escape(caption)}</h3><ul>{items}</ul>"


def section_html(section):
    """One section's HTML."""
    parts = []
    if section.renders:
        labels = list(section.renders)
        parts.append(_viewer(labels, next(iter(section.renders.values())).shape[1]))
        parts.append('<h3>renders</h3><div class="row renders">'
                     + "".join(_figure(label, image_uri(image)) for label, image in section.renders.items())
                     + "</div>")
    if section.differences:
        parts.append('<h3>signed differences</h3><div class="row heats">'
                     + "".join(_heat(label, values) for label, values in section.differences) + "</div>")
    if section.plot is not None:
        parts.append(f'<h3>error against time</h3><img class="plot" alt="error against time" '
                     f'src="{data_uri(section.plot)}">')
    parts += [_table(table) for table in section.tables]
    parts += [_notes(caption, lines) for caption, lines in section.notes if lines]
    if section.plan:
        parts.append(f"<h3>render plan</h3><pre>{escape(section.plan)}</pre>")
    kind = ' class="scene"' if section.renders else ""
    return f"<section{kind}><h2>{escape(section.title)}</h2>{''.join(parts)}</section>"


def page_html(title, sections, machine):
    """The whole page: ``sections`` and the ``machine`` rows ((name, value) pairs, :mod:`castline.report.machine`)."""
    info = _table(Table("machine and versions", ["", ""], [list(row) for row in machine]))
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width\"><title>{escape(title)}</title>"
            f"<style>{STYLE}</style></head><body><h1>{escape(title)}</h1>"
            + "".join(section_html(s) for s in sections)
            + f"<section><h2>machine</h2>{info}</section><script>{SCRIPT}</script></body></html>\n")


def write_html(path, title, sections, *, machine_extra=()):
    """Write the report of ``sections`` to ``path`` (folders created); returns the path."""
    from castline.report.machine import machine_rows

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(page_html(title, sections, machine_rows(machine_extra)), encoding="utf-8")
    return path

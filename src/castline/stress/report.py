"""The report of a stress run: ``stress.md`` (a table, the bounds, thumbnails of the worst cases) and ``stress.json``."""

import json
from pathlib import Path

import numpy as np

THUMBNAILS = 4  # cases shown with their images: the largest errors against float64


def write_report(results, folder):
    """Write ``stress.md``, ``stress.json`` and thumbnails into ``folder``; return the two report paths."""
    from castline.film import write_image

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rows = [{"case": c.name, "group": c.group, "passed": o.passed, "failed": o.failed, "bound": c.bound,
             "metrics": {k: _plain(v) for k, v in o.metrics.items()}} for c, o in results]
    json_path = folder / "stress.json"
    json_path.write_text(json.dumps(rows, indent=1) + "\n")
    lines = ["# castline stress", "", f"{sum(o.passed for _, o in results)} of {len(results)} cases passed.", "",
             "| case | group | verdict | max error raycast / scanline vs float64 | bound |",
             "|---|---|---|---|---|"]
    for case, outcome in results:
        m = outcome.metrics
        errors = (f"{m['raycast_max_error']:.3g} / {m['scanline_max_error']:.3g}" if "raycast_max_error" in m
                  else "(direct call)")
        verdict = "pass" if outcome.passed else "**FAIL**: " + "; ".join(outcome.failed)
        lines.append(f"| {case.name} | {case.group} | {verdict} | {errors} | {case.bound} |")
    shown = sorted((r for r in results if r[1].images), key=lambda r: -r[1].worst)[:THUMBNAILS]
    if shown:
        lines += ["", "## The worst cases", "", "raycast, scanline, float64 (left to right)", ""]
    for case, outcome in shown:
        names = []
        for label, image in outcome.images.items():
            path = folder / f"{case.name}-{label}.png"
            write_image(path, np.clip(image, 0.0, 1.0))
            names.append(f"![{label}]({path.name})")
        lines += [f"**{case.name}** (max error {outcome.worst:.3g})", "", " ".join(names), ""]
    md_path = folder / "stress.md"
    md_path.write_text("\n".join(lines) + "\n")
    return md_path, json_path


def _plain(value):
    """JSON-ready numbers (numpy scalars become Python ones)."""
    return value.item() if isinstance(value, np.generic) else value

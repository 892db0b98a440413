"""The `castline stress` catalogue under pytest: every case within its documented bound.

Two cases fail today, each on a real finding, and are strict xfails (a fix turns them into failures
to remove the mark): they are listed in KNOWN with what was found.
"""

import json

import pytest

from castline.cli import main
from castline.stress import catalogue, select

KNOWN = {
    "uv-1e6": "the summed-area filter reads 1.3e-3 off at uv + 1e6 (nearest, bilinear, trilinear and "
              "anisotropic agree to 0)",
    "closed-mesh-holes": "with back faces culled (collapsed onto a corner), about 1 % of the rays aimed "
                         "exactly at vertices miss on the direct Embree path; none without culling",
}


def _marks(case):
    marks = [pytest.mark.slow] if case.slow else []
    if case.name in KNOWN:
        marks.append(pytest.mark.xfail(strict=True, reason=KNOWN[case.name]))
    return marks


@pytest.mark.parametrize("case", [pytest.param(c, id=c.name, marks=_marks(c)) for c in catalogue()])
def test_01_each_case_is_within_its_bound(case, tmp_path):
    outcome = case.run(tmp_path)
    assert outcome.passed, outcome.failed


def test_02_the_catalogue_covers_every_stage_with_unique_names():
    cases = catalogue()
    assert len({c.name for c in cases}) == len(cases)
    assert {c.group for c in cases} == {"geometry", "depth", "shading", "brdf", "texture", "raycast"}
    assert all(c.bound and "\n" not in c.bound for c in cases)


def test_03_the_command_writes_its_report_and_exits_by_the_verdict(tmp_path, capsys):
    assert main(["stress", "--case", "degenerate", "--case", "critical-angle", "-o", str(tmp_path),
                 "--no-progress"]) == 0
    rows = json.loads((tmp_path / "stress.json").read_text())
    assert [r["case"] for r in rows] == ["degenerate", "critical-angle"] and all(r["passed"] for r in rows)
    assert "2 of 2 cases within their bounds" in capsys.readouterr().out
    assert (tmp_path / "degenerate-float64.png").is_file()
    assert main(["stress", "--case", "uv-1e6", "-o", str(tmp_path), "--no-progress"]) == 1
    assert "FAIL uv-1e6" in capsys.readouterr().out


def test_04_an_unknown_case_is_a_one_line_error(capsys):
    assert main(["stress", "--case", "no-such-case"]) == 2
    err = capsys.readouterr().err
    assert "no-such-case" in err and "degenerate" in err and "Traceback" not in err


def test_05_a_broken_guard_is_caught(monkeypatch, tmp_path):
    """The float64 path must see what a pipeline gets wrong: an offset of the ray caster's barycentrics."""
    from castline.stress import measure

    real = measure.compare_pipelines

    def shifted(scene, **kw):
        comparison = real(scene, **kw)
        comparison.raycast.image[...] += 0.01
        return comparison
    monkeypatch.setattr(measure, "compare_pipelines", shifted)
    outcome = select(["scale-1e-4"])[0].run(tmp_path)
    assert not outcome.passed and any("raycast off float64" in f for f in outcome.failed)

"""``fcvr lines`` on the embedded sample: a .vtp of polylines and a JSON report."""

from __future__ import annotations

import json

import pyvista as pv

from fcvr_vtk.cli import main


def test_fcvr_lines_on_the_embedded_sample(tmp_path, capsys):
    out, report = tmp_path / "lines.vtp", tmp_path / "lines.json"
    rc = main(
        [
            "lines",
            "--sample",
            "ct-abdomen",
            "--azimuth",
            "30",
            "--elevation",
            "10",
            "-o",
            str(out),
            "--report",
            str(report),
        ]
    )
    assert rc == 0
    data = json.loads(report.read_text())
    for kind in ("contours", "suggestive"):
        assert data["kinds"][kind]["polylines"] > 0 and data["kinds"][kind]["length_mm"] > 0
    assert data["view_independent_s"] > 0 and data["view_dependent_s"] > 0
    lines = pv.read(out)
    assert lines.n_cells == sum(k["polylines"] for k in data["kinds"].values())
    assert set(lines.cell_data) >= {"kind"} and "strength" in lines.point_data
    assert "view-dependent" in capsys.readouterr().out


def test_fcvr_lines_reports_an_empty_isovalue_and_bad_output(tmp_path, capsys):
    assert (
        main(["lines", "--sample", "ct-abdomen", "--iso", "1e6", "-o", str(tmp_path / "a.vtp")])
        == 0
    )
    assert "outside the data range" in capsys.readouterr().out
    assert main(["lines", "--sample", "ct-abdomen", "-o", str(tmp_path / "a.png")]) == 2
    assert "give -o a name ending in .vtp" in capsys.readouterr().err


def test_scene_line_thresholds_default_to_the_extractor_defaults():
    from fcvr_vtk.lines import extract as ex
    from fcvr_vtk.scene import Scene

    lines = Scene().lines
    assert (lines.min_angle_deg, lines.min_strength) == (ex.MIN_ANGLE_DEG, ex.MIN_STRENGTH)

"""``fcvr render``: a PNG of the default sample and a JSON report."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fcvr_vtk.cli import main

pytestmark = pytest.mark.render


def test_render_the_default_sample_with_a_report(tmp_path) -> None:
    import matplotlib.image

    out, report = tmp_path / "out.png", tmp_path / "r.json"
    code = main(
        [
            "render",
            "--sample",
            "ct-abdomen",
            "--size",
            "128",
            "96",
            "--azimuth",
            "20",
            "--step",
            "1",
            "--shading",
            "tone",
            "-o",
            str(out),
            "--report",
            str(report),
        ]
    )
    assert code == 0
    image = matplotlib.image.imread(out)
    assert image.shape[:2] == (96, 128) and image[..., :3].max() > 0.5
    data = json.loads(report.read_text())
    for key in ("gl_renderer", "first_frame_s", "median_frame_s", "scene", "texture_bytes"):
        assert key in data
    assert data["scene"]["focus"]["shading"] == "tone" and data["scene"]["camera"]["azimuth"] == 20
    assert data["median_frame_s"] > 0 and np.isfinite(data["first_frame_s"])


def test_render_reports_bad_arguments(tmp_path, capsys) -> None:
    assert (
        main(
            ["render", "--sample", "ct-abdomen", "--preset", "nope", "-o", str(tmp_path / "x.png")]
        )
        == 2
    )
    assert "unknown preset" in capsys.readouterr().err


@pytest.fixture
def small_mha(tmp_path):
    """A 32³ float sphere (values 0..100) with one NaN voxel, which makes a load warning."""
    import SimpleITK as sitk

    z, y, x = np.mgrid[:32, :32, :32]
    values = (100 - 5 * np.sqrt((x - 16) ** 2 + (y - 16) ** 2 + (z - 16) ** 2)).astype(np.float32)
    values[0, 0, 0] = np.nan
    path = tmp_path / "sphere.mha"
    sitk.WriteImage(sitk.GetImageFromArray(values), str(path))
    return path


def _render(capsys, *args: str) -> tuple[int, str, str]:
    try:
        code = main(["render", *args])
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_load_warnings_are_one_line_each_and_in_the_report(tmp_path, small_mha, capsys) -> None:
    report = tmp_path / "r.json"
    code, out, err = _render(
        capsys, str(small_mha), "--size", "32", "32", "-o", str(tmp_path / "x.png"),
        "--report", str(report),
    )
    assert code == 0
    assert err.splitlines() == [
        line for line in err.splitlines() if line.startswith("fcvr render: warning: ")
    ]
    assert "1 NaN/infinite voxel(s)" in err and "LoadWarning" not in err
    assert any("NaN" in w for w in json.loads(report.read_text())["warnings"])


@pytest.mark.parametrize(
    "args, message",
    [
        (["-o", "{tmp}/no/x.png"], "cannot write {tmp}/no/x.png: there is no folder {tmp}/no"),
        (["-o", "{tmp}/x.png", "--report", "{tmp}/no/r.json"], "there is no folder {tmp}/no"),
        (["-o", "{tmp}", "--report", "{tmp}/r.json"], "give -o a name ending in .png"),
        (["-o", "{tmp}/x.png", "--report", "{tmp}"], "cannot write {tmp}: it is a folder"),
        (["-o", "{tmp}/x.png", "--iso", "500"], "--iso 500 lies outside the data range [-"),
        (["-o", "{tmp}/x.png", "--shading", "flat"], "invalid choice: 'flat'"),
        (["-o", "{tmp}/x.png", "--size", "0", "0"], "--size must be between 16 and 8192"),
    ],
)
def test_bad_outputs_and_values_are_one_line_errors(tmp_path, small_mha, capsys, args, message):
    args = [a.format(tmp=tmp_path) for a in args]
    code, out, err = _render(capsys, str(small_mha), "--size", "32", "32", *args)
    assert code == 2
    lines = [line for line in err.splitlines() if not line.startswith("fcvr render: warning:")]
    assert len(lines) == 1 and lines[0].startswith("fcvr render: error: ")
    assert message.format(tmp=tmp_path) in lines[0]


def test_verbose_logs_the_load_and_the_timings(tmp_path, small_mha, caplog) -> None:
    import logging

    caplog.set_level(logging.INFO)
    out = str(tmp_path / "x.png")
    assert main(["-v", "render", str(small_mha), "--size", "32", "32", "-o", out]) == 0
    assert "loaded " in caplog.text and "32x32x32 float32, MetaImage" in caplog.text
    assert "first frame" in caplog.text and "median of 3 frames" in caplog.text


def test_render_with_shadows_and_ambient_occlusion(tmp_path) -> None:
    out, report = tmp_path / "lit.png", tmp_path / "lit.json"
    args = ["render", "--sample", "ct-abdomen", "--size", "64", "64", "--step", "2"]
    code = main(
        [
            *args,
            "--shadows",
            "--ao",
            "--light",
            "point",
            "--light-angles",
            "30",
            "40",
            "--light-distance",
            "300",
            "--shadow-quality",
            "0.1",
            "--shadow-transition",
            "4",
            "--no-shadow-jitter",
            "--ao-darkening",
            "0.8",
            "-o",
            str(out),
            "--report",
            str(report),
        ]
    )
    assert code == 0 and out.is_file()
    lighting = json.loads(report.read_text())["scene"]["lighting"]
    assert lighting["shadows"] and lighting["ao"] and lighting["light"] == "point"
    assert lighting["shadow_quality"] == 0.1 and lighting["shadow_transition"] == 4
    assert not lighting["shadow_jitter"] and lighting["ao_darkening"] == 0.8
    assert lighting["distance"] == 300.0
    x, y, _ = lighting["direction"]
    assert np.isclose(np.degrees(np.arctan2(-x, y)), 30)


def test_render_refuses_a_bad_lighting_value(tmp_path, capsys) -> None:
    out = tmp_path / "x.png"
    with pytest.raises(SystemExit) as exc:  # a usage error, before the scan loads
        main(["render", "--sample", "ct-abdomen", "--shadow-transition", "0", "-o", str(out)])
    code = exc.value.code
    err = capsys.readouterr().err
    assert code != 0 and "shadow_transition must be between 1 and 64" in err
    assert "Traceback" not in err and not out.exists()

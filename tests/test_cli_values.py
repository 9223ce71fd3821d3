"""Numeric flags of ``fcvr lines`` and ``fcvr render``: one shared check, one-line usage errors
before anything is loaded."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.cli import main
from fcvr_vtk.errors import ParameterError
from fcvr_vtk.lines import LineExtractor


def _run(capsys, *args: str) -> tuple[int, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    return code, capsys.readouterr().err


@pytest.mark.parametrize("command", ["lines", "render"])
@pytest.mark.parametrize(
    "flag, value, message",
    [
        ("--azimuth", "inf", "camera.azimuth must be finite, got inf"),
        ("--azimuth", "nan", "camera.azimuth must be finite, got nan"),
        ("--elevation", "1e999", "camera.elevation must be finite"),
        ("--azimuth", "left", "a number is expected, got 'left'"),
        ("--iso", "nan", "focus.iso must be finite"),
    ],
)
def test_shared_flags_are_checked_alike(tmp_path, capsys, command, flag, value, message):
    out = tmp_path / ("x.vtp" if command == "lines" else "x.png")
    code, err = _run(capsys, command, "--sample", "ct-abdomen", flag, value, "-o", str(out))
    assert code == 2 and len(err.splitlines()) == 1
    assert f"argument {flag}: {message}" in err
    assert not out.exists()


@pytest.mark.parametrize(
    "flag, value, message",
    [
        ("--zoom", "0", "camera.zoom must be > 0, got 0"),
        ("--zoom", "-1", "camera.zoom must be > 0, got -1"),
        ("--sigma", "nan", "a finite number is expected, got 'nan'"),
        ("--sigma", "-1", "must be >= 0, got -1"),
        ("--threads", "0", "must be >= 1, got 0"),
        ("--threads", "1.5", "an integer is expected, got '1.5'"),
        ("--min-angle", "95", "lines.min_angle_deg must be <= 90, got 95"),
    ],
)
def test_lines_flags(tmp_path, capsys, flag, value, message):
    code, err = _run(
        capsys, "lines", "--sample", "ct-abdomen", flag, value, "-o", str(tmp_path / "x.vtp")
    )
    assert code == 2 and len(err.splitlines()) == 1
    assert f"argument {flag}: {message}" in err


def test_render_step_takes_the_scene_range(tmp_path, capsys):
    out = str(tmp_path / "x.png")
    code, err = _run(capsys, "render", "--sample", "ct-abdomen", "--step", "0", "-o", out)
    assert code == 2 and "argument --step: sampling.step must be >= 0.05, got 0" in err


def test_a_sigma_wider_than_the_volume_is_refused(tmp_path, capsys):
    code, err = _run(
        capsys, "lines", "--sample", "ct-abdomen", "--sigma", "1e308", "-o", str(tmp_path / "x.vtp")
    )
    assert code == 2 and len(err.splitlines()) == 1
    assert "fcvr lines: error: sigma must be between 0 and" in err and "got 1e+308" in err
    assert not (tmp_path / "x.vtp").exists()


def test_sigma_bound_is_the_box_diagonal():
    volume = Volume.from_array(np.zeros((5, 4, 3), np.float32), spacing=(1.0, 2.0, 4.0))
    diagonal = np.linalg.norm([2 * 1.0, 3 * 2.0, 4 * 4.0])  # (dims - 1) * spacing
    assert LineExtractor(volume, 0.0, sigma=diagonal).sigma == pytest.approx(diagonal)
    with pytest.raises(ParameterError, match="volume's diagonal"):
        LineExtractor(volume, 0.0, sigma=diagonal * 1.01)
    with pytest.raises(ValueError):
        LineExtractor(volume, 0.0, sigma=float("nan"))


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--light-distance", "-1"], "argument --light-distance: lighting.distance must be >= 0"),
        (["--light-distance", "nan"], "argument --light-distance: lighting.distance must be finite"),
        (["--shadow-step", "0"], "argument --shadow-step: lighting.shadow_step must be >= 0.05"),
        (["--shadow-quality", "2"], "argument --shadow-quality: lighting.shadow_quality must be <= 1"),
        (["--shadow-transition", "1.5"], "argument --shadow-transition: an integer is expected"),
        (["--ao-radius", "9"], "argument --ao-radius: lighting.ao_radius must be <= 8"),
        (["--ao-darkening", "x"], "argument --ao-darkening: a number is expected, got 'x'"),
        (["--ao-opacity", "-0.1"], "argument --ao-opacity: lighting.ao_opacity must be >= 0"),
        (["--light-direction", "0", "inf", "1"], "argument --light-direction: a finite number"),
        (["--light-angles", "30", "nan"], "argument --light-angles: a finite number"),
        (["--adaptive", "--ratio", "1"], "argument --ratio: adaptive.ratio must be >= 2"),
        (["--adaptive", "--dilation", "4"], "argument --dilation: adaptive.dilation must be 0 or"),
    ],
)
def test_render_lighting_and_adaptive_flags_fail_before_the_load(
    tmp_path, capsys, monkeypatch, flags, message
):
    loads: list[str] = []
    monkeypatch.setattr(
        "fcvr_vtk.cli.render_cmd.load_source", lambda args, command: loads.append(command)
    )
    out = tmp_path / "x.png"
    code, err = _run(capsys, "render", "--sample", "ct-abdomen", *flags, "-o", str(out))
    assert code == 2 and len(err.splitlines()) == 1
    assert message in err
    assert loads == [] and not out.exists()

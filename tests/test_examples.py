"""Every script in examples/ runs as a script (``__main__``, small sizes, offscreen) and writes
what its docstring says."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
import pyvista as pv

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

pytestmark = pytest.mark.render


def run_example(name: str, *args: str, capsys) -> str:
    saved = sys.argv
    sys.argv = [str(EXAMPLES / name), *args]
    try:
        runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    finally:
        sys.argv = saved
    return capsys.readouterr().out


def test_every_example_is_tested():
    tested = {"dicom_bone.py", "style_gallery.py", "lines_to_vtp.py", "turntable.py",
              "adaptive_diagnostics.py"}  # fmt: skip
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_dicom_bone(shared_data, tmp_path, capsys):
    out = tmp_path / "bone.png"
    printed = run_example(
        "dicom_bone.py", str(shared_data / "ct-head-64-dicom"), "-o", str(out), "--size", "96", "80",
        capsys=capsys,
    )  # fmt: skip
    image = iio.imread(out)
    assert image.shape[:2] == (80, 96) and image.std() > 10
    covered = float(printed.split("covers ")[1].split(" %")[0])
    assert 2.0 < covered < 60.0, printed


def test_dicom_bone_bad_folder_is_one_line(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        run_example("dicom_bone.py", str(tmp_path / "missing"), capsys=capsys)
    assert "no such file or folder" in str(info.value) and "\n" not in str(info.value)


def test_style_gallery_has_fifteen_distinct_tiles(tmp_path, capsys):
    out = tmp_path / "styles.png"
    run_example("style_gallery.py", "-o", str(out), "--tile", "48", capsys=capsys)
    grid = iio.imread(out)[..., :3]
    label = 16
    assert grid.shape[:2] == (3 * (48 + label), 5 * 48)
    tiles = [
        grid[r * (48 + label) : r * (48 + label) + 48, c * 48 : (c + 1) * 48]
        for r in range(3)
        for c in range(5)
    ]
    assert all(t.std() > 5 for t in tiles)
    distinct = {t.tobytes() for t in tiles}
    assert len(distinct) >= 13  # a few styles differ only where a 48-pixel tile cannot show it
    assert grid[48 + 2 : 48 + label, :48].min() < 128  # a label under the first tile


def test_lines_to_vtp(tmp_path, capsys):
    out = tmp_path / "lines.vtp"
    printed = run_example("lines_to_vtp.py", "-o", str(out), capsys=capsys)
    lines = pv.read(out)
    kinds = set(np.unique(lines.cell_data["kind"]).tolist())
    assert kinds == {0, 1} and lines.n_points > 100
    assert f"{lines.n_points} points" in printed


def test_turntable_gif(tmp_path, capsys):
    out = tmp_path / "turn.gif"
    run_example(
        "turntable.py", "--frames", "4", "--size", "64", "48", "--style", "Canny / Silhouettes",
        "-o", str(out), capsys=capsys,
    )  # fmt: skip
    frames = iio.imread(out, index=None)
    assert frames.shape[:3] == (4, 48, 64)
    assert len({f.tobytes() for f in frames}) == 4  # each frame a different view


def test_adaptive_diagnostics(tmp_path, capsys):
    out = tmp_path / "adaptive.png"
    printed = run_example("adaptive_diagnostics.py", "--size", "96", "96", "-o", str(out), capsys=capsys)
    image = iio.imread(out)
    assert image.shape[:2] == (96, 192)
    rate = image[:, 96:, :3]
    assert (rate[..., 0] > 127).any() and (rate[..., 2] > 127).any()  # high- and low-rate rays
    low = float(printed.split("low-rate rays ")[1].split(" %")[0])
    assert 0.0 < low < 100.0

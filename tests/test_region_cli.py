"""``fcvr render`` region and clip flags: --region sphere/box/lens, --mask (with --labels),
--falloff, --see-through, --crop and --clip-plane reach the scene (the report says so) and the
image; bad values are one-line usage errors (exit 2) before anything loads, a bad mask a one-line
error (exit 1)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import SimpleITK as sitk

from fcvr_vtk.cli import main

pytestmark = pytest.mark.render


def _render(capsys, *args: str) -> tuple[int, str]:
    try:
        code = main(["render", *args])
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    return code, capsys.readouterr().err


@pytest.fixture
def two_balls(tmp_path):
    """Two balls (x = -8 and x = +8 mm, radius 5) in a 32³ 1 mm volume centred on the origin,
    and a label mask of the right-hand one (label 2) on the same grid."""
    z, y, x = np.mgrid[:32, :32, :32] - 15.5
    left = np.sqrt((x + 8) ** 2 + y**2 + z**2) < 5
    right = np.sqrt((x - 8) ** 2 + y**2 + z**2) < 5
    values = np.where(left | right, 100.0, 0.0).astype(np.float32)
    paths = {}
    for name, array in (("scan", values), ("mask", np.where(right, 2, np.where(left, 1, 0)))):
        image = sitk.GetImageFromArray(array.astype(np.float32 if name == "scan" else np.uint8))
        image.SetOrigin((-15.5, -15.5, -15.5))
        paths[name] = tmp_path / f"{name}.nrrd"
        sitk.WriteImage(image, str(paths[name]))
    return paths


def _focus_columns(path) -> np.ndarray:
    import matplotlib.image

    image = matplotlib.image.imread(path)
    return np.nonzero(image[..., :3].max(axis=(0, 2)) > 0.2)[0]


@pytest.mark.parametrize("flags", [
    ["--region", "sphere:8,0,0,6.5"],
    ["--region", "box:2,14,-6,6,-6,6"],
    ["--mask", "MASK", "--labels", "2"],
    ["--crop", "0,20,-20,20,-20,20"],
    ["--clip-plane", "0,0,0,1,0,0"],
])
def test_region_and_clip_flags_keep_only_the_right_ball(tmp_path, capsys, two_balls, flags):
    out, report = tmp_path / "out.png", tmp_path / "r.json"
    flags = [str(two_balls["mask"]) if f == "MASK" else f for f in flags]
    code, err = _render(
        capsys, str(two_balls["scan"]), "--iso", "50", "--size", "64", "64", "-o", str(out),
        "--report", str(report), *flags,
    )
    assert code == 0, err
    columns = _focus_columns(out)
    # the patient's left (+x) is the image's right in the default anterior view
    assert len(columns) > 5 and columns.min() > 32
    scene = json.loads(report.read_text())["scene"]
    if flags[0] == "--region":
        assert scene["region"]["kind"] == flags[1].split(":")[0]
    elif flags[0] == "--mask":
        assert scene["region"]["kind"] == "mask" and scene["region"]["labels"] == [2]
    else:
        assert scene["clip"]["crop"] or scene["clip"]["planes"] == [[0, 0, 0, 1, 0, 0]]


def test_falloff_and_see_through_reach_the_scene(tmp_path, capsys, two_balls) -> None:
    report = tmp_path / "r.json"
    code, err = _render(
        capsys, str(two_balls["scan"]), "--size", "32", "32", "-o", str(tmp_path / "o.png"),
        "--report", str(report), "--region", "lens:0.5,0.5,0.3", "--falloff", "0.2",
        "--see-through", "0.25",
    )
    assert code == 0, err
    region = json.loads(report.read_text())["scene"]["region"]
    assert (region["kind"], region["lens_radius"], region["falloff"], region["context_opacity"]) \
        == ("lens", 0.3, 0.2, 0.25)


@pytest.mark.parametrize("flags, message", [
    (["--region", "cube:1,2,3"], "--region takes sphere:X,Y,Z,R"),
    (["--region", "sphere:0,0,0,-1"], "region.radius must be > 0"),
    (["--region", "box:0,1,0,1,1,0"], "each lower bound must be below its upper one"),
    (["--crop", "0,1,0,1"], "takes 6 comma-separated numbers"),
    (["--clip-plane", "0,0,0,0,0,0"], "must have a non-zero normal"),
    (["--region", "lens:0.5,1.5,0.2"], "region.lens_center[1] must be <= 1"),
    (["--see-through", "2"], "must be <= 1"),
])
def test_bad_region_values_are_usage_errors(tmp_path, capsys, flags, message) -> None:
    code, err = _render(capsys, "missing.nrrd", "-o", str(tmp_path / "x.png"), *flags)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("mask, message", [
    ("missing.nrrd", "cannot read the region mask"),
    ("EMPTY", "has no labels 9 inside the volume"),
])
def test_a_bad_mask_is_a_one_line_error(tmp_path, capsys, two_balls, mask, message) -> None:
    mask = str(two_balls["mask"]) if mask == "EMPTY" else str(tmp_path / mask)
    code, err = _render(
        capsys, str(two_balls["scan"]), "-o", str(tmp_path / "x.png"), "--mask", mask,
        "--labels", "9",
    )
    assert code != 0 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.png").exists()

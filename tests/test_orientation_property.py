"""Every grid order, one picture: the same world-space phantom (a chiral tripod of spheres, see
:mod:`orientation_grids`) stored in each of the 48 signed axis permutations of an anisotropic,
strongly non-cubic grid, and on three oblique grids (one mirrored), renders to the same image,
focus depth and contour lines (running the same way) as on the identity grid; ``fcvr info``
reports each file's direction, origin, axis letters and handedness. Focus shadows (the shadow
rays march through the GPU copy) fall on the same pixels on grids mirrored along each axis and on
a turned one.

Tolerances (the issue's): image mean |Δ| ≤ 2/255, focus depth median ≤ 0.05 voxel, contour
lines within 0.1 voxel (95 % of their pieces; none farther than 0.5 voxel). Measured: the signed
permutations give bit-identical images and depths and lines within 0.011 voxel (95 %; how the
mesh triangulates a cell depends on the axis order); the oblique grids, which sample the phantom
at other positions, 0.12/255, 0.024 voxel and 0.092 voxel.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from orientation_grids import (
    OBLIQUE,
    oblique_grids,
    reference,
    signed_permutation_grid,
    signed_permutations,
)
from scipy.spatial import cKDTree

from fcvr_vtk import Volume
from fcvr_vtk.lines import compare, extract_lines
from fcvr_vtk.render import render_image
from fcvr_vtk.scene import Scene

pytestmark = pytest.mark.render

SIZE = (80, 80)
#: the voxel (mm) the tolerances are in: the reference's finest spacing
VOXEL = 0.8


def _name(direction: np.ndarray) -> str:
    """E.g. ``+y-x+z``: the world axis each index axis i, j, k runs along."""
    return "".join(
        f"{'+' if direction[a, c] > 0 else '-'}{'xyz'[a]}"
        for c, a in enumerate(np.abs(direction).argmax(axis=0))
    )


PERMUTATIONS = {_name(d): d for d in signed_permutations()}
#: the patient direction (LPS) of each signed world axis
_LETTERS = {"+x": "L", "-x": "R", "+y": "P", "-y": "A", "+z": "S", "-z": "I"}


def _scene() -> Scene:
    """The focus on the spheres' surface, a faint context halo round them, an oblique view."""
    scene = Scene()
    scene.focus.iso = 0.0
    scene.camera.azimuth, scene.camera.elevation, scene.camera.zoom = 30.0, 20.0, 1.5
    scene.context.color_points = ((-6.0, 0.2, 0.4, 1.0), (0.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((-6.0, 0.0), (-4.0, 0.0), (0.0, 0.03))
    return scene


def _look(volume: Volume):
    """What the test compares: the render (image and focus depth) and the contour lines."""
    scene = _scene()
    # σ fixed at the reference's voxel: the default, chosen from the data (lines.noise), reads
    # the small spheres' high-order structure differently at the oblique grids' sample positions
    lines = extract_lines(volume, 0.0, scene.camera, "contours", sigma=VOXEL)
    return render_image(volume, scene, SIZE), lines


@pytest.fixture(scope="module")
def identity_look():
    look = _look(reference())
    result, lines = look
    assert np.isfinite(result.focus_depth).mean() > 0.1 and lines.n_points > 100  # a real picture
    return look


def _assert_same(look, expected) -> None:
    (result, lines), (ref, ref_lines) = look, expected
    image = np.abs(result.rgba[..., :3].astype(float) - ref.rgba[..., :3]).mean()
    assert image <= 2.0, f"image mean |Δ| {image:.2f}/255"
    hit, ref_hit = np.isfinite(result.focus_depth), np.isfinite(ref.focus_depth)
    assert (hit ^ ref_hit).sum() <= 0.02 * ref_hit.sum(), "the focus covers other pixels"
    both = hit & ref_hit
    depth = np.median(np.abs(result.focus_depth[both] - ref.focus_depth[both])) / VOXEL
    assert depth <= 0.05, f"focus depth median |Δ| {depth:.3f} voxel"
    a, b = compare.pieces(lines)
    ra, rb = compare.pieces(ref_lines)
    assert len(a) > 0.8 * len(ra)
    gap = np.r_[  # both ways: no line missing, none extra
        compare.distance_to_lines((a + b) / 2, ref_lines, 0.01),
        compare.distance_to_lines((ra + rb) / 2, lines, 0.01),
    ] / VOXEL
    assert np.percentile(gap, 95) <= 0.1 and gap.max() <= 0.5, (
        f"contour lines {np.percentile(gap, 95):.3f} voxel apart (95 %), {gap.max():.3f} at most"
    )
    # the same way round too: each piece runs like the reference's nearest piece (the polylines
    # are oriented with n·v ≥ 0 on their left; a mirrored mesh reverses them all)
    (a, b), (ra, rb) = _proper(a, b), _proper(ra, rb)
    nearest = cKDTree((ra + rb) / 2).query((a + b) / 2)[1]
    assert (((b - a) * (rb - ra)[nearest]).sum(axis=1) > 0).mean() >= 0.95, "lines reversed"


def _proper(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pieces of non-zero length (a line through a mesh vertex repeats a point)."""
    keep = np.linalg.norm(b - a, axis=1) > 1e-9
    return a[keep], b[keep]


@pytest.mark.parametrize("name", PERMUTATIONS)
def test_each_signed_axis_order_looks_like_the_identity_grid(name, identity_look) -> None:
    volume = signed_permutation_grid(PERMUTATIONS[name])
    assert volume.mirrored == (np.linalg.det(PERMUTATIONS[name]) < 0)
    _assert_same(_look(volume), identity_look)


@pytest.mark.parametrize("name", OBLIQUE)
def test_an_oblique_grid_looks_like_the_identity_grid_on_its_bounds(name) -> None:
    turned, upright = oblique_grids(OBLIQUE[name])
    _assert_same(_look(turned), _look(upright))


def _write(direction: np.ndarray, origin: np.ndarray, path) -> None:
    """A small volume with this geometry in the format of ``path``'s suffix."""
    array = np.arange(4 * 5 * 6, dtype=np.int16).reshape(4, 5, 6)
    spacing = (0.8, 1.0, 1.25)
    if path.suffix == ".vti":
        from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

        image = Volume(array).to_vtk()  # identity grid: written as given
        image.SetSpacing(spacing)
        image.SetOrigin(origin)
        image.SetDirectionMatrix(*direction.ravel())
        writer = vtkXMLImageDataWriter()
        writer.SetInputData(image)
        writer.SetFileName(str(path))
        assert writer.Write() == 1
        return
    import SimpleITK as sitk

    image = sitk.GetImageFromArray(array)
    image.SetSpacing(spacing)
    image.SetOrigin(tuple(origin))
    image.SetDirection(direction.ravel().tolist())
    sitk.WriteImage(image, str(path))


@pytest.mark.parametrize("suffix", [".nrrd", ".nii.gz", ".mha", ".vti"])
def test_fcvr_info_reports_every_grid_order(suffix, tmp_path, capsys) -> None:
    from fcvr_vtk.cli import main

    origin = np.array([12.5, -30.0, 47.25])
    wrong = []
    for name, direction in {**PERMUTATIONS, **OBLIQUE}.items():
        path = tmp_path / f"grid{suffix}"
        _write(direction, origin, path)
        assert main(["info", "--json", str(path)]) == 0
        report = json.loads(capsys.readouterr().out)
        axes = "".join(_LETTERS[_name(direction)[2 * c : 2 * c + 2]] for c in range(3))
        if not (
            np.allclose(report["direction"], direction, atol=1e-5)
            and np.allclose(report["origin"], origin, atol=1e-3)
            and report["axes"] == axes
            and report["mirrored"] == (np.linalg.det(direction) < 0)
        ):
            wrong.append(f"{name}: {report['direction']} at {report['origin']}, {report['axes']}")
    assert not wrong, f"{suffix}: " + "; ".join(wrong)


def _shadowed(volume: Volume) -> np.ndarray:
    """RGB of the phantom with focus shadows cast by a light from the viewer's right."""
    scene = _scene()
    scene.lighting.direction = (0.9, 0.4, 0.2)
    scene.lighting.shadows = True
    return render_image(volume, scene, SIZE, layers=False).rgba[..., :3].astype(float)


@pytest.fixture(scope="module")
def identity_shadows() -> tuple[np.ndarray, np.ndarray]:
    """The shadowed image of the identity grid and its shadow: where it is darker than unlit."""
    lit = _shadowed(reference())
    unlit = render_image(reference(), _scene(), SIZE, layers=False).rgba[..., :3]
    shadow = (unlit - lit).max(axis=-1) > 10
    assert shadow.sum() >= 20  # the legs shade the big sphere
    return lit, shadow


@pytest.mark.parametrize("name", ["-x+y+z", "+x-y+z", "+x+y-z", "+y-x+z"])
def test_shadows_fall_the_same_way_on_every_grid(name, identity_shadows) -> None:
    """The shadow rays march through the GPU copy's texture: mirrored along each axis, or turned
    (i, j swapped), the shadow falls on the same pixels."""
    lit, shadow = identity_shadows
    image = _shadowed(signed_permutation_grid(PERMUTATIONS[name]))
    assert np.abs(image - lit).mean() <= 2.0
    assert ((np.abs(image - lit).max(axis=-1) > 10) & shadow).sum() <= 0.05 * shadow.sum()

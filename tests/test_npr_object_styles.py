"""Object-space styles in the shader: principal curvatures / ridge-valley lines, volumetric
contours."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.scene import Scene

pytestmark = pytest.mark.render

SIZE = (96, 96)


def _rotation(axis, degrees: float) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    t = np.radians(degrees)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


GRIDS = {
    "axis-aligned": (np.eye(3), (40, 40, 40), (1.0, 1.0, 1.0)),
    "oblique": (_rotation((1, 2, 0.5), 35.0), (44, 44, 44), (1.0, 1.0, 1.0)),
    "mirrored": (np.diag([1.0, -1.0, 1.0]), (40, 40, 40), (1.0, 1.0, 1.0)),
    "non-cubic": (np.eye(3), (52, 30, 80), (0.8, 1.4, 0.55)),
}


def _field(grid: str, f) -> Volume:
    """``f(world points (..., 3))`` sampled on the named grid, centred on the world origin."""
    direction, dims, spacing = GRIDS[grid]
    idx = np.stack(np.meshgrid(*[np.arange(n) for n in dims], indexing="ij"), axis=-1)
    extent = (np.asarray(dims) - 1) * np.asarray(spacing)
    origin = -direction @ (extent / 2)
    world = origin + (idx * spacing) @ direction.T
    return Volume.from_array(
        f(world).astype(np.float32), spacing=spacing, origin=origin, direction=direction,
        order="xyz",
    )  # fmt: skip


def _scene() -> Scene:
    scene = Scene()
    scene.focus.iso = 0.0
    scene.sampling.step = 0.5
    scene.context.opacity_points = ((-100.0, 0.0), (100.0, 0.0))
    return scene


@pytest.mark.parametrize("grid", list(GRIDS))
def test_cylinder_curvatures(grid):
    """A cylinder of radius r about the superior axis: κ1 = 1/r, κ2 = 0 wherever it is hit."""
    from fcvr_vtk.render import OffscreenRenderer

    r = 11.0
    volume = _field(grid, lambda p: r - np.hypot(p[..., 0], p[..., 1]))
    with OffscreenRenderer(volume, _scene(), SIZE) as renderer:
        k = renderer.principal_curvatures(max_curvature=0.25)
    hit = np.isfinite(k[..., 0])
    assert hit.sum() > 500
    k1, k2 = k[hit, 0], k[hit, 1]
    assert np.median(k1) == pytest.approx(1.0 / r, rel=0.05)
    assert abs(np.median(k2)) < 0.05 / r
    assert np.mean(np.abs(k1 - 1.0 / r) < 0.2 / r) > 0.9
    assert np.all(k1 >= k2 - 1e-6)


@pytest.mark.parametrize("grid", ["oblique", "non-cubic"])
def test_plane_has_zero_curvature_and_no_nan(grid):
    from fcvr_vtk.render import OffscreenRenderer

    n = np.array([0.3, -0.9, 0.2])
    n /= np.linalg.norm(n)
    volume = _field(grid, lambda p: -(p @ n))
    with OffscreenRenderer(volume, _scene(), SIZE) as renderer:
        k = renderer.principal_curvatures(max_curvature=0.25)
        renderer.scene.style.ridges = True
        result = renderer.render(layers=True)
    hit = np.isfinite(k[..., 0])
    assert hit.sum() > 1000 and np.array_equal(hit, result.focus_mask)
    # away from the box faces (the 5-voxel stencil of the Hessian reads past them otherwise)
    direction, dims, spacing = GRIDS[grid]
    ijk = (result.focus_points[hit] - volume.origin) @ direction / spacing
    inner = np.all((ijk > 3) & (ijk < np.asarray(dims) - 4), axis=1)
    assert inner.sum() > 500
    assert np.abs(k[hit][inner]).max() <= 0.25 / 127.5 + 1e-6  # flat up to the read-back step
    # the plane is drawn everywhere it is hit, without ridge or valley colour inside
    image = result.rgba
    assert np.all(image[hit, 3] == 255)
    colours = image[hit][inner][:, :3]
    assert colours.min() > 20
    assert np.all(np.abs(colours.astype(int) - np.median(colours, axis=0)).max(axis=1) < 40)


def test_ridges_mark_a_crest_and_valleys_a_crease():
    """A surface with a sharp crest (ridge) and a rounded groove (valley) between flat parts."""
    from fcvr_vtk.render import OffscreenRenderer

    def height(x):  # a ridge at x = -8 (κ ≈ 1/3 mm) and a valley at x = +8
        return 3.0 * np.exp(-((x + 8) ** 2) / 18.0) - 3.0 * np.exp(-((x - 8) ** 2) / 18.0)

    volume = _field("axis-aligned", lambda p: height(p[..., 0]) - p[..., 1])
    scene = _scene()
    scene.camera.elevation = 0.0
    scene.style.ridges = True
    scene.style.ridge_color = (1.0, 0.0, 0.0)
    scene.style.valley_color = (0.0, 0.0, 1.0)
    scene.style.ridge_threshold = scene.style.valley_threshold = 0.15
    with OffscreenRenderer(volume, scene, SIZE) as renderer:
        k = renderer.principal_curvatures(max_curvature=0.5)
        image = renderer.render(layers=False).rgba
    red = (image[..., 0] == 255) & (image[..., 1] == 0)
    blue = (image[..., 2] == 255) & (image[..., 0] == 0)
    assert red.sum() > 20 and blue.sum() > 20
    assert np.all(k[red, 0] > 0.14) and np.all(k[blue, 1] < -0.14)
    # the two lie on opposite sides of the image
    cols = np.nonzero(red)[1].mean(), np.nonzero(blue)[1].mean()
    assert abs(cols[0] - cols[1]) > 10


def test_volumetric_contours_draw_silhouettes():
    """A ball with a soft boundary (|∇f| peaks at 250 per mm on its shell) seen as context with
    volumetric contours: opaque at its silhouette, clear where the shell faces the viewer
    (1 - |N.V| small), nothing where the gradient stays below a."""
    from fcvr_vtk.render import OffscreenRenderer

    volume = _field(
        "non-cubic", lambda p: 1000.0 / (1.0 + np.exp(np.linalg.norm(p, axis=-1) - 14.0))
    )
    scene = Scene()
    scene.focus.enabled = False
    scene.context.color_points = ((0.0, 1.0, 1.0, 1.0), (1000.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((0.0, 0.0), (1000.0, 0.0))  # invisible without contours
    scene.style.volumetric_contours = True
    scene.style.contour_a, scene.style.contour_b, scene.style.contour_c = 50.0, 150.0, 4.0
    with OffscreenRenderer(volume, scene, SIZE) as renderer:
        alpha = renderer.render(layers=False).rgba[..., 3].astype(float)
        renderer.scene.style.contour_a, renderer.scene.style.contour_b = 300.0, 400.0
        none = renderer.render(layers=False).rgba
        renderer.scene.style.volumetric_contours = False
        plain = renderer.render(layers=False).rgba
    yy, xx = np.mgrid[: alpha.shape[0], : alpha.shape[1]]
    cy, cx = (np.array(alpha.shape) - 1) / 2
    radius = np.hypot(yy - cy, xx - cx)
    ring = radius[alpha > 128]
    assert ring.size > 50, "no contour drawn"
    rim = np.median(ring)
    assert ring.min() > 0.5 * rim  # a ring, not a disc
    assert alpha[radius < 0.4 * rim].mean() < 0.2 * alpha[np.abs(radius - rim) < 1.5].mean()
    assert none[..., 3].max() == 0 and plain[..., 3].max() == 0

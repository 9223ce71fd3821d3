"""Drawn contours are continuous where the surface shows them and absent where it hides them.

The analytic contour generator (n·v = 0 on the exact sphere and torus, for the renderer's own
camera) is sampled densely, each sample classified visible or hidden by sphere tracing the exact
signed distance from the eye, and projected with VTK's own camera transform. A sample counts as
drawn when the line layer has a pixel within one pixel of it. Hidden samples within 4 pixels of
a visible one are left out (a visible line passes there).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import sphere_distance
from lines_fixtures import torus_distance
from render_fixtures import sphere_scene

from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import LineExtractor
from fcvr_vtk.render import OffscreenRenderer

pytestmark = pytest.mark.render

SIZE = 256
RADIUS, MAJOR, MINOR = 16.0, 18.0, 8.0
CAMERAS = [Camera(azimuth=30, elevation=20), Camera(azimuth=100, elevation=-35)]


def sphere_generator(eye: np.ndarray, n: int = 2000) -> np.ndarray:
    """The circle where rays from ``eye`` graze the sphere of RADIUS about the origin."""
    dist = np.linalg.norm(eye)
    k = eye / dist
    e1 = np.cross(k, [0.3, 0.4, 0.9])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(k, e1)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = RADIUS * np.sqrt(1 - (RADIUS / dist) ** 2)
    return k * RADIUS**2 / dist + r * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)


def torus_generator(eye: np.ndarray, n: int = 1200) -> np.ndarray:
    """Zeros of n·(eye − p) along each tube circle of the torus (z axis, MAJOR, MINOR)."""
    v = np.linspace(0, 2 * np.pi, 1500, endpoint=False)
    out = []
    for u in np.linspace(0, 2 * np.pi, n, endpoint=False):
        radial = np.array([np.cos(u), np.sin(u), 0.0])
        normal = np.cos(v)[:, None] * radial + np.sin(v)[:, None] * [0, 0, 1.0]
        p = MAJOR * radial + MINOR * normal
        f = ((eye - p) * normal).sum(axis=1)
        cross = np.flatnonzero(np.signbit(f) != np.signbit(np.roll(f, -1)))
        nxt = (cross + 1) % len(v)
        t = f[cross] / (f[cross] - f[nxt])
        out.append(p[cross] + t[:, None] * (p[nxt] - p[cross]))
    return np.concatenate(out)


def sphere_sdf(p):
    return np.linalg.norm(p, axis=-1) - RADIUS


def torus_sdf(p):
    return np.hypot(np.hypot(p[..., 0], p[..., 1]) - MAJOR, p[..., 2]) - MINOR


def visible(eye: np.ndarray, points: np.ndarray, sdf) -> np.ndarray:
    """Sphere tracing from the eye towards every point at once: hidden when the ray meets the
    surface more than 0.3 mm before the point."""
    d = points - eye
    length = np.linalg.norm(d, axis=1)
    d /= length[:, None]
    t = np.zeros(len(points))
    hit = np.zeros(len(points), bool)
    for _ in range(400):
        active = ~hit & (t < length - 0.3)
        if not active.any():
            break
        s = sdf(eye + t[:, None] * d)
        hit |= active & (s < 1e-3)
        t = np.where(active & ~hit, t + np.maximum(s, 1e-3), t)
    return ~hit


def drawn_shares(volume, camera, generator, sdf, size=SIZE):
    from scipy.ndimage import binary_dilation
    from scipy.spatial import cKDTree
    from vtkmodules.vtkRenderingCore import vtkCoordinate

    scene = sphere_scene(step=0.5)
    scene.camera = camera
    scene.lines.color, scene.lines.width = (1.0, 0.0, 0.0), 2.0
    extractor = LineExtractor(volume, 0.0)
    with OffscreenRenderer(volume, scene, (size, size)) as renderer:
        renderer.render()
        vtk_camera = renderer.renderer.GetActiveCamera()
        eye = np.array(vtk_camera.GetPosition())
        renderer.set_lines(extractor.extract(vtk_camera, kinds="contours"))
        ink = binary_dilation(renderer.render().lines_rgba[..., 3] > 0)
        samples = generator(eye)
        shown = visible(eye, samples, sdf)
        to_display = vtkCoordinate()
        to_display.SetCoordinateSystemToWorld()
        px = []
        for p in samples:
            to_display.SetValue(*p)
            x, y = to_display.GetComputedDoubleDisplayValue(renderer.renderer)
            px.append((x, size - 1 - y))  # image rows run top down
    px = np.asarray(px)
    ij = np.clip(np.round(px).astype(int), 0, size - 1)
    drawn = ink[ij[:, 1], ij[:, 0]]
    hidden = ~shown
    if hidden.any() and shown.any():
        hidden &= cKDTree(px[shown]).query(px)[0] > 4
    return drawn[shown].mean(), (drawn[hidden].mean() if hidden.any() else 0.0), hidden.sum()


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_sphere_silhouette_is_drawn_without_gaps(camera):
    visible_share, _, _ = drawn_shares(sphere_distance(48, RADIUS), camera, sphere_generator, sphere_sdf)
    assert visible_share >= 0.98


def test_the_torus_contours_are_drawn_where_visible_and_not_where_hidden():
    visible_share, hidden_share, hidden = drawn_shares(
        torus_distance(64, MAJOR, MINOR), CAMERAS[0], torus_generator, torus_sdf
    )
    assert hidden > 200  # the view hides a good part of the inner contour
    assert visible_share >= 0.98 and hidden_share <= 0.01

"""The line overlay: drawn over the context, hidden behind the focus surface."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk.render import OffscreenRenderer
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render

RADIUS = 16.0


def circle(y: float, radius: float, n: int = 200):
    """A closed polyline: the circle of ``radius`` in the plane ``y`` (the default view looks
    along +y, from the patient's front), centred on the y axis."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    pts = vtkPoints()
    for a in t:
        pts.InsertNextPoint(radius * np.cos(a), y, radius * np.sin(a))
    cells = vtkCellArray()
    cells.InsertNextCell(n + 1)
    for i in [*range(n), 0]:
        cells.InsertCellPoint(i)
    poly = vtkPolyData()
    poly.SetPoints(pts)
    poly.SetLines(cells)
    return poly


def on_sphere(y_fraction: float):
    y = y_fraction * RADIUS
    return circle(y, float(np.sqrt(RADIUS**2 - y**2)))


@pytest.fixture(scope="module")
def renderer():
    scene = sphere_scene(step=0.5)
    scene.lines.color = (1.0, 0.0, 0.0)
    scene.lines.width = 2.0
    # a dense context in front of everything: it must not cover the lines
    scene.context.opacity_points = ((-30.0, 0.0), (-20.0, 0.05), (0.0, 0.05))
    with OffscreenRenderer(sphere_distance(48, RADIUS), scene, SIZE) as r:
        yield r


def line_pixels(renderer, polydata) -> tuple[int, np.ndarray]:
    renderer.set_lines(polydata)
    result = renderer.render()
    renderer.set_lines(None)
    return int((result.lines_rgba[..., 3] > 0).sum()), result


def test_far_side_hidden_near_side_and_silhouette_shown(renderer) -> None:
    far, _ = line_pixels(renderer, on_sphere(+0.6))
    near, result = line_pixels(renderer, on_sphere(-0.6))
    # the contour seen from an eye at distance D: the circle where N.V = 0, at y = -R^2 / D
    distance = float(np.linalg.norm(result.view.position))
    silhouette, _ = line_pixels(renderer, on_sphere(-RADIUS / distance))
    assert far <= 0.02 * near
    assert near > 100
    assert silhouette > 0.9 * near / 0.8  # the silhouette circle is 1 / 0.8 times longer
    # in the final image the near lines are red over the (dense) context
    lines = result.lines_rgba[..., 3] > 0
    red = result.rgba[lines]
    assert np.median(red[:, 0]) > 200 and np.median(red[:, 1]) < 60


def test_lines_off_the_surface_in_front_show_and_layers_are_clean(renderer) -> None:
    in_front, result = line_pixels(renderer, circle(-1.5 * RADIUS, 10.0))
    assert in_front > 100
    assert result.lines_rgba[~(result.lines_rgba[..., 3] > 0)].max() == 0
    # the focus depth layer is exact (no depth tolerance) and unchanged by lines
    plain = renderer.render()
    assert np.allclose(plain.focus_depth, result.focus_depth, equal_nan=True)
    assert plain.lines_rgba is None


def red_pixels(rgba: np.ndarray) -> int:
    rgb = rgba[..., :3].astype(int)
    return int(((rgb[..., 0] > 150) & (rgb[..., 1] < 80) & (rgb[..., 2] < 80)).sum())


def test_lines_behind_the_focus_stay_hidden_behind_a_saturating_context() -> None:
    """An opaque context shell around the sphere ends VTK's rays before the focus (early ray
    termination). The lines are still tested against the focus depth: hidden behind the focus,
    shown in front of it, never covered by the context (blending focus -> context -> lines)."""
    scene = sphere_scene(step=0.5)
    scene.lines.color, scene.lines.width = (1.0, 0.0, 0.0), 2.0
    scene.lines.antialias = False  # counts pure red pixels: FXAA would grade the lines' edges
    with OffscreenRenderer(sphere_distance(48, RADIUS), scene, SIZE) as r:
        counts = {}
        for shell in (False, True):
            r.scene.context.opacity_points = (
                ((-30.0, 0.0), (-7.0, 0.0), (-6.0, 1.0), (-2.0, 1.0), (-1.0, 0.0))
                if shell
                else ((-30.0, 0.0), (0.0, 0.0))
            )
            for name, lines in (("far", on_sphere(+0.6)), ("near", on_sphere(-0.6))):
                r.set_lines(lines)
                result = r.render()
                counts[shell, name] = red_pixels(result.rgba)
                if shell:
                    assert np.all(result.rgba[..., 3][result.focus_mask] == 255)
    assert counts[True, "far"] == counts[False, "far"] == 0
    assert counts[False, "near"] > 100
    assert counts[True, "near"] >= 0.9 * counts[False, "near"]

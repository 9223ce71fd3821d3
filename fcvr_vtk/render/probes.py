"""Measurement probes on rendered results: analytic-sphere errors and the shaded normal.

Used by the accuracy tests and the ``render`` benchmark, so both measure the same way.
"""

from __future__ import annotations

import numpy as np

from ..volume import Volume
from .layers import RenderResult
from .offscreen_renderer import OffscreenRenderer

__all__ = ["distance_sphere", "ray_depth_error", "eye_normals", "analytic_eye_normals", "angle_deg"]


def distance_sphere(n: int, radius: float) -> Volume:
    """An n³ 1-mm float32 volume: signed distance to a sphere at the origin (positive inside)."""
    half = (n - 1) / 2.0
    k, j, i = np.indices((n, n, n), dtype=np.float32) - half
    field = (radius - np.sqrt(i * i + j * j + k * k)).astype(np.float32)
    return Volume(field, origin=(-half, -half, -half))


def ray_depth_error(result: RenderResult, center: np.ndarray, radius: float) -> np.ndarray:
    """|measured − analytic| eye distance to the sphere along each hit pixel's ray (mm)."""
    p = result.focus_points[result.focus_mask].astype(float)
    eye = result.view.position
    d = p - eye
    t_meas = np.linalg.norm(d, axis=1)
    u = d / t_meas[:, None]
    oc = eye - np.asarray(center, float)
    b = u @ oc
    disc = b * b - (oc @ oc - radius * radius)
    t_true = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.abs(t_meas - t_true)[disc > 0]


def eye_normals(renderer: OffscreenRenderer) -> tuple[np.ndarray, RenderResult]:
    """The shaded normal (eye coordinates) at every focus pixel, read back through tone shading.

    With warm = white and cool = black, tone shading writes t = (1 + N.L) / 2 in the focus layer:
    three renders with L along the eye axes give N. The focus and lighting sections are restored
    afterwards.
    """
    focus = renderer.scene.focus
    saved = focus.to_dict()
    saved_lighting = renderer.scene.lighting.to_dict()
    focus.shading, focus.warm, focus.cool = "tone", (1.0, 1.0, 1.0), (0.0, 0.0, 0.0)
    comps = []
    result = None
    for axis in np.eye(3):
        renderer.scene.lighting.direction = tuple(axis)
        result = renderer.render()
        comps.append(2.0 * result.focus_diffuse[..., 0].astype(float) / 255.0 - 1.0)
    renderer.scene.focus = saved
    renderer.scene.lighting = saved_lighting
    n = np.stack(comps, axis=-1)
    n[~result.focus_mask] = np.nan
    return n, result


def analytic_eye_normals(result: RenderResult, center: np.ndarray) -> np.ndarray:
    """Outward sphere normals at the rendered focus points, in eye coordinates."""
    g = result.view
    forward = g.direction
    up = g.view_up - (g.view_up @ forward) * forward
    up /= np.linalg.norm(up)
    right = np.cross(forward, up)
    rot = np.stack([right, up, -forward])  # world -> eye (x right, y up, z towards the viewer)
    p = result.focus_points.astype(float) - np.asarray(center, float)
    n = p / np.linalg.norm(p, axis=-1, keepdims=True)
    return n @ rot.T


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles in degrees between the vectors of ``a`` and ``b`` (..., 3)."""
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)))

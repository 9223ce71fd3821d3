"""Framing the view on what is visible, not on the volume's box.

A scan's box is often far larger than what the scene shows: air around a head, an empty table,
a thin slab whose box diagonal dwarfs its face, an oblique series whose axis-aligned bounds are
wider than its own grid. :func:`content_corners` finds the visible content — voxels at or above
the focus isovalue (when the focus is drawn) and voxels whose context opacity reaches
:data:`VISIBLE_OPACITY` — as a box on the scan's own grid (so an oblique series gets a tight,
oblique box), trimming slices with only stray voxels (noise in the air of an MR).
:func:`content_frame` turns that box into the sphere (centre, radius) that
:func:`fcvr_vtk.camera.view_geometry` frames, sized for one view direction so that every corner
of the box projects inside :data:`FILL` of the view's half-height and half-width (for the
given aspect ratio and any wider one): perspective takes the corners' depth towards the eye into account, parallel
projection only their offsets in the image plane.
"""

from __future__ import annotations

import math

import numpy as np

from .camera import VIEW_ANGLE_DEG, Camera, view_geometry
from .volume import Volume

__all__ = ["content_corners", "content_frame", "FILL", "VISIBLE_OPACITY"]

#: share of the view's half-height (and half-width) the content's farthest corner reaches
FILL = 0.9
#: context opacity per mm (after the scene's opacity scale) counted as visible
VISIBLE_OPACITY = 0.002
#: a slice with fewer visible voxels than this share of the fullest slice is stray noise
STRAY_SHARE = 0.01
#: most voxels looked at (a larger scan is strided evenly)
MAX_SAMPLES = 2_000_000


def _visible(values: np.ndarray, scene) -> np.ndarray:
    context = scene.context
    points = np.asarray(context.opacity_points, float).reshape(-1, 2)
    mask = np.zeros(values.shape, bool)
    if len(points) and context.opacity_scale > 0:
        alpha = np.interp(values, points[:, 0], points[:, 1]) * context.opacity_scale
        mask |= alpha >= VISIBLE_OPACITY
    if scene.focus.enabled:
        mask |= values >= scene.focus.iso
    return mask


def _extent(profile: np.ndarray) -> tuple[int, int] | None:
    """First and last index whose count is more than stray; None when nothing is visible."""
    if not profile.any():
        return None
    kept = np.flatnonzero(profile >= max(1.0, STRAY_SHARE * profile.max()))
    return int(kept[0]), int(kept[-1])


def content_corners(volume: Volume, scene) -> np.ndarray:
    """The 8 world corners (mm, shape (8, 3)) of the visible content's box on the scan's grid;
    the whole box when nothing is visible."""
    stride = max(1, math.ceil((volume.array.size / MAX_SAMPLES) ** (1 / 3)))
    values = volume.finite_array()[::stride, ::stride, ::stride]
    mask = _visible(values, scene)
    bounds = []
    for axis in (2, 1, 0):  # i, j, k are the array's last, middle and first axes
        others = tuple(a for a in range(3) if a != axis)
        extent = _extent(mask.sum(axis=others).astype(float))
        if extent is None:
            return volume.corners
        lo, hi = extent
        n = volume.array.shape[axis]
        # a strided sample stands for the voxels up to the next one
        bounds.append((lo * stride, min(n - 1, hi * stride + stride - 1)))
    ijk = np.array([[a, b, c] for a in bounds[0] for b in bounds[1] for c in bounds[2]], float)
    return volume.index_to_world(ijk)


def content_frame(
    corners: np.ndarray, camera: Camera, aspect: float = 1.0
) -> tuple[tuple[float, float, float], float]:
    """(centre, radius) of the sphere that :func:`~fcvr_vtk.camera.view_geometry` must frame so
    that ``camera``'s view direction sees every one of ``corners`` within :data:`FILL` of the
    view (at zoom 1) whose width is ``aspect`` times its height (VTK's view angle is the
    vertical one; a wider view than ``aspect`` shows the content smaller, never cut)."""
    if not aspect > 0:
        raise ValueError(f"aspect must be positive, got {aspect}")
    corners = np.asarray(corners, float)
    center = corners.mean(axis=0)
    unit = view_geometry(Camera(camera.azimuth, camera.elevation), center, 1.0)
    toward_eye = -unit.direction
    up = unit.view_up / np.linalg.norm(unit.view_up)
    right = np.cross(unit.direction, up)
    offsets = corners - center
    lateral = np.maximum(np.abs(offsets @ right) / aspect, np.abs(offsets @ up))
    if camera.parallel:
        radius = float(lateral.max()) / FILL
    else:
        half = math.radians(VIEW_ANGLE_DEG / 2)
        depth = offsets @ toward_eye
        radius = float(np.max(math.sin(half) * (lateral / (FILL * math.tan(half)) + depth)))
    radius = max(radius, 1e-3)
    return (float(center[0]), float(center[1]), float(center[2])), radius

"""Putting a renderer's camera where the scene's :class:`~fcvr_vtk.camera.Camera` says.

The framing is :func:`fcvr_vtk.camera.volume_view`, the same the line extractor uses, so lines
extracted for a scene's camera fall on the rendered image.
"""

from __future__ import annotations

from ..camera import Camera, ViewGeometry, to_vtk_camera, volume_view
from ..volume import Volume

__all__ = ["apply_camera", "apply_view"]


def apply_camera(renderer, volume: Volume, camera: Camera) -> ViewGeometry:
    """Set ``renderer``'s active camera to the view and fit its clipping range to the props."""
    return apply_view(renderer, volume_view(camera, volume))


def apply_view(renderer, geometry: ViewGeometry) -> ViewGeometry:
    """Set ``renderer``'s active camera to ``geometry`` and fit its clipping range to the props."""
    to_vtk_camera(geometry, renderer.GetActiveCamera())
    renderer.ResetCameraClippingRange()
    return geometry

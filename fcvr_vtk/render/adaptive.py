"""Image-space adaptive sampling in a render window: the importance map as a texture.

:class:`AdaptiveSampling` keeps a :class:`fcvr_vtk.sampling.ImportanceMap` for one
:class:`~fcvr_vtk.render.mapper.FocusContextVolume` drawn by one renderer. Before a frame it
uploads the map (dilated, or all ones after a reset) into an R8 ``vtkTextureObject`` that the
volume shader samples once per ray (``adaptive_init.glsl``); the texture is bound for the
renderer's frame from its ``StartEvent`` to its ``EndEvent`` and its unit reaches the shader as
an int uniform turned into a ``sampler2D``. After the frame the window's alpha is read back
for the next map. The window must have alpha bit planes and a transparent background (the
offscreen renderer's).
"""

from __future__ import annotations

from collections.abc import Hashable

import numpy as np

from ..sampling import ImportanceMap
from ..volume import Volume
from .layers import read_rgba, viewport_rect
from .mapper import FocusContextVolume

__all__ = ["AdaptiveSampling", "project_corners"]


def project_corners(renderer, volume: Volume, size: tuple[int, int]) -> np.ndarray:
    """The volume box's 8 corners in pixels (x right, y down) through ``renderer``'s camera."""
    w, h = size
    m = renderer.GetActiveCamera().GetCompositeProjectionTransformMatrix(w / h, -1, 1)
    world_to_ndc = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    corners = np.c_[volume.corners, np.ones(8)] @ world_to_ndc.T
    ndc = corners[:, :2] / corners[:, 3:4]
    return np.c_[(ndc[:, 0] + 1) * 0.5 * w, (1 - ndc[:, 1]) * 0.5 * h]


class AdaptiveSampling:
    """The importance map of ``focus_context`` in ``window``/``renderer`` (see the module doc)."""

    def __init__(self, focus_context: FocusContextVolume, window, renderer) -> None:
        from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

        self.focus_context = focus_context
        self.window, self.renderer = window, renderer
        self.texture = vtkTextureObject()
        self.texture.SetContext(window)
        self.map: ImportanceMap | None = None
        self.uploaded: np.ndarray | None = None  # the map of the last frame, row 0 on top
        self.frozen = False  # extra passes of the same frame (layers, diagnostics) keep the map
        self.last_reset = ""
        # inside the window's frame, so that a time-critical keeper counts this work too
        # (its StartEvent observer has a higher priority, its EndEvent one a lower)
        self._window_tags = [
            window.AddObserver("StartEvent", self._before_frame, 0.0),
            window.AddObserver("EndEvent", self._after_frame, 0.0),
        ]
        # bound from the renderer's start to the window's end: every pass of the frame that
        # draws the volume (the style pass's layer renderers too) samples it
        self._tag = renderer.AddObserver("StartEvent", self._bind)

    @property
    def active(self) -> bool:
        return self.focus_context.scene.adaptive.enabled and not self.focus_context.fallback

    def _look(self) -> Hashable:
        """Everything but the camera and the frame-rate settings: a change resets the map."""
        data = self.focus_context.scene.to_dict()
        for name in ("camera", "time_critical", "version"):
            data.pop(name, None)
        return repr(sorted(data.items()))

    def _frame_key(self) -> tuple[tuple[int, int], Hashable, np.ndarray]:
        size = viewport_rect(self.renderer)[2:]  # the map covers the volume's viewport
        corners = project_corners(self.renderer, self.focus_context.volume, size)
        return size, self._look(), corners

    def _before_frame(self, *_) -> None:
        if not self.frozen:
            self.last_reset = self.before_frame()

    def _after_frame(self, *_) -> None:
        self._unbind()
        if not self.frozen:
            self.after_frame()

    def before_frame(self) -> str:
        """Upload the map for the coming frame; returns why it was reset ("" when it was not)."""
        if not self.active:
            self.map = None
            return ""
        a = self.focus_context.scene.adaptive
        if self.map is None or (self.map.threshold, self.map.dilation, self.map.motion) != (
            a.threshold, a.dilation, a.motion
        ):
            self.map = ImportanceMap(a.threshold, a.dilation, a.motion)
        size, look, corners = self._frame_key()
        important = self.map.for_frame(size, look, corners)
        if important is None:
            important = np.ones((size[1], size[0]), np.uint8)
        self._upload(important)
        return self.map.last_reset

    def after_frame(self) -> None:
        """Read the frame's alpha back for the next frame's map."""
        if not self.active or self.map is None:
            return
        size, look, corners = self._frame_key()
        rgba = read_rgba(self.window, viewport_rect(self.renderer))
        alpha = rgba[..., 3].astype(np.float32) / 255.0
        self.map.observe(alpha, size, look, corners)

    def use_map(self, important: np.ndarray) -> None:
        """Sample ``important`` (uint8 (H, W), 1 marks a pixel, row 0 on top) in the next
        frames instead of the carried map; pair with :attr:`frozen` to keep it."""
        self._upload(np.asarray(important, np.uint8))

    def reset(self) -> None:
        if self.map is not None:
            self.map.reset()

    def _upload(self, important: np.ndarray) -> None:
        from vtkmodules.vtkCommonCore import VTK_UNSIGNED_CHAR
        from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

        self.uploaded = important
        h, w = important.shape
        data = np.ascontiguousarray(important[::-1] * np.uint8(255))  # texture row 0: bottom
        if not self.window.GetInitialized():
            self.window.Initialize()  # the first frame's StartEvent comes before the context
        self.window.MakeCurrent()
        self.texture.Create2DFromRaw(w, h, 1, VTK_UNSIGNED_CHAR, data)
        self.texture.SetMinificationFilter(vtkTextureObject.Nearest)
        self.texture.SetMagnificationFilter(vtkTextureObject.Nearest)
        self.texture.SetWrapS(vtkTextureObject.ClampToEdge)
        self.texture.SetWrapT(vtkTextureObject.ClampToEdge)

    def _bind(self, *_) -> None:
        if self.active and self.uploaded is not None:
            self.texture.Activate()
            self.focus_context.set_adaptive_state(importance_unit=self.texture.GetTextureUnit())

    def _unbind(self, *_) -> None:
        if self.active and self.uploaded is not None:
            self.texture.Deactivate()

    def close(self) -> None:
        for tag in self._window_tags:
            self.window.RemoveObserver(tag)
        self.renderer.RemoveObserver(self._tag)
        self.texture.ReleaseGraphicsResources(self.window)

"""Line drawings over the focus + context image, hidden behind the focus surface.

Design (measured in ``tests/test_render_lines.py``): the volume shader writes the focus hit's
depth with ``gl_FragDepth``, pushed behind the surface by ``lines.depth_tolerance`` voxels plus
the depth the surface spans across ``lines.width`` pixels (a slope-scaled offset: large where
the surface is seen edge-on), so lines lying on the surface pass. The lines are drawn by
a second ``vtkRenderer`` on layer :data:`LINE_LAYER` of the same window (above the style
layers of :mod:`~fcvr_vtk.render.style_pass`), sharing the camera, that keeps the
window's colour and depth buffers: they are composited after the whole volume (the context never
covers them) and depth-tested against the focus surface (hidden where it is in front of them).

The blending order is focus -> context -> lines: a line's visibility depends on the focus alone,
never on the context. Where the context saturates before the focus (VTK's early ray termination
would end the ray there, leaving no focus depth) the ray keeps seeking the focus without
compositing (``focus_saturation.glsl``), so a line behind the focus stays hidden and one in front
of it shows over the opaque context, exactly as where the context is clear.
"""

from __future__ import annotations

from ..scene import Lines

__all__ = ["LineOverlay", "LINE_LAYER"]

#: the window layer the lines are drawn in (the last)
LINE_LAYER = 3


class LineOverlay:
    """An overlay layer drawing one ``vtkPolyData`` of lines (see the module docstring)."""

    def __init__(self) -> None:
        from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

        self.renderer = vtkRenderer()
        self.renderer.SetLayer(LINE_LAYER)
        self.renderer.SetPreserveColorBuffer(1)
        self.renderer.SetPreserveDepthBuffer(1)
        self.renderer.InteractiveOff()
        self._mapper = vtkPolyDataMapper()
        self._mapper.ScalarVisibilityOff()
        self.actor = vtkActor()
        self.actor.SetMapper(self._mapper)
        self.actor.GetProperty().LightingOff()
        self.actor.VisibilityOff()
        self.renderer.AddActor(self.actor)
        self._window = None

    def attach(self, window, main_renderer) -> None:
        """Draw over ``main_renderer`` (same viewport and camera) in ``window``."""
        if window.GetNumberOfLayers() <= LINE_LAYER:
            window.SetNumberOfLayers(LINE_LAYER + 1)
        self.renderer.SetViewport(main_renderer.GetViewport())
        self.renderer.SetActiveCamera(main_renderer.GetActiveCamera())
        window.AddRenderer(self.renderer)
        self._window = window

    def detach(self) -> None:
        if self._window is not None:
            self._window.RemoveRenderer(self.renderer)
            self._window = None

    def set_lines(self, polydata) -> None:
        """Draw ``polydata`` (a ``vtkPolyData`` or ``pyvista.PolyData`` of lines); None clears."""
        if polydata is None or polydata.GetNumberOfPoints() == 0:
            self.actor.VisibilityOff()
            return
        self._mapper.SetInputData(polydata)
        self.actor.VisibilityOn()

    @property
    def has_lines(self) -> bool:
        return bool(self.actor.GetVisibility())

    def apply_style(self, lines: Lines) -> None:
        prop = self.actor.GetProperty()
        prop.SetColor(*lines.color)
        prop.SetLineWidth(lines.width)

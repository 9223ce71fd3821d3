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
compositing (``focus_saturation.glsl``, in the shader while lines are drawn:
``FocusContextVolume.overlay_lines``), so a line behind the focus stays hidden and one in front
of it shows over the opaque context, exactly as where the context is clear.

Lines that look drawn: the line layer is anti-aliased with FXAA (VTK's, run by the line
renderer on its viewport after it drew the lines; VTK skips it in a frame where the layer draws
nothing, so frames without lines and the layer passes, which hide the lines, are untouched;
``tests/test_lines_drawn.py``), the width is ``lines.width`` pixels whatever the window size
(``SetLineWidth`` is in framebuffer pixels), and with ``lines.fade`` suggestive contours fade in
with their strength, as DeCarlo et al. (2003, §4) do to keep the weak, unstable ones from
popping: opacity rises linearly from 0 at ``min_strength`` (t_d) to 1 at
``FADE_SPAN`` · t_d (:func:`fade_alpha`); contours stay opaque.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np

from ..scene import Lines

__all__ = ["LineOverlay", "LINE_LAYER", "FADE_SPAN", "fade_alpha"]

#: the window layer the lines are drawn in (the last)
LINE_LAYER = 3
#: with ``lines.fade``, a suggestive contour is opaque from this multiple of t_d on
FADE_SPAN = 2.0
#: value of the cell array ``kind`` of suggestive contours (:data:`fcvr_vtk.lines.SUGGESTIVE`;
#: not imported, so that drawing lines never imports the extractor)
_SUGGESTIVE = 1


def fade_alpha(polydata, min_strength: float) -> np.ndarray:
    """Opacity (uint8) per point of ``polydata``: 255 on contours (and on lines without a
    ``kind``/``strength``), on suggestive contours (s − t_d) / ((FADE_SPAN − 1) t_d) clipped to
    [0, 1] for strength s and t_d = ``min_strength`` (all opaque when t_d ≤ 0)."""
    n = polydata.GetNumberOfPoints()
    alpha = np.full(n, 255, np.uint8)
    kind = polydata.GetCellData().GetArray("kind")
    strength = polydata.GetPointData().GetArray("strength")
    if kind is None or strength is None or min_strength <= 0 or n == 0:
        return alpha
    from vtkmodules.util.numpy_support import vtk_to_numpy

    cells = polydata.GetLines()
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    per_cell = vtk_to_numpy(kind)[: len(offsets) - 1] == _SUGGESTIVE
    suggestive = conn[np.repeat(per_cell, np.diff(offsets))]
    s = vtk_to_numpy(strength).astype(np.float64)[suggestive]
    ramp = np.clip((s - min_strength) / ((FADE_SPAN - 1) * min_strength), 0.0, 1.0)
    alpha[suggestive] = np.round(255 * ramp).astype(np.uint8)
    return alpha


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
        self._polydata = None
        self._style: Lines | None = None
        self._aliased = False
        self._coloured: tuple | None = None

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
            self._polydata = None
            self.actor.VisibilityOff()
            return
        self._polydata = polydata
        self._colour()
        self.actor.VisibilityOn()

    @contextlib.contextmanager
    def aliased(self) -> Iterator[None]:
        """FXAA off for a pass that reads the line layer as data (each pixel either a line's
        colour with its alpha or empty, as the layer compositing expects)."""
        self._aliased = True
        self._antialias()
        try:
            yield
        finally:
            self._aliased = False
            self._antialias()

    def _antialias(self) -> None:
        style = self._style
        self.renderer.SetUseFXAA(bool(style is not None and style.antialias and not self._aliased))

    @property
    def has_lines(self) -> bool:
        return bool(self.actor.GetVisibility())

    def apply_style(self, lines: Lines) -> None:
        prop = self.actor.GetProperty()
        prop.SetColor(*lines.color)
        prop.SetLineWidth(lines.width)
        self._style = lines
        self._antialias()
        self._colour()

    def _colour(self) -> None:
        """Per-point RGBA (the line colour, :func:`fade_alpha`) when fading, else the actor's
        colour (no scalars: the lines stay in the opaque pass)."""
        lines, poly = self._style, self._polydata
        if poly is None:
            return
        key = (id(poly), poly.GetMTime(), lines and (lines.fade, lines.color, lines.min_strength))
        if key == self._coloured:  # apply_style runs every frame: rebuild only on a change
            return
        self._coloured = key
        if lines is None or not lines.fade:
            self._mapper.SetInputData(poly)
            self._mapper.ScalarVisibilityOff()
            return
        from vtkmodules.util.numpy_support import numpy_to_vtk
        from vtkmodules.vtkCommonDataModel import vtkPolyData

        faded = vtkPolyData()  # the caller's lines stay as they were
        faded.ShallowCopy(poly)
        rgba = np.empty((poly.GetNumberOfPoints(), 4), np.uint8)
        rgba[:, :3] = np.round(255 * np.asarray(lines.color)).astype(np.uint8)
        rgba[:, 3] = fade_alpha(poly, lines.min_strength)
        array = numpy_to_vtk(rgba, deep=True)
        array.SetName("fcvr_fade_rgba")
        faded.GetPointData().AddArray(array)
        self._mapper.SetInputData(faded)
        self._mapper.SetScalarModeToUsePointFieldData()
        self._mapper.SelectColorArray("fcvr_fade_rgba")
        self._mapper.SetColorModeToDirectScalars()
        self._mapper.ScalarVisibilityOn()

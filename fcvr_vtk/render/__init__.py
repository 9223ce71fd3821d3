"""Focus + context rendering on VTK's GPU ray caster (shader replacements from ``fcvr_glsl``).

- :class:`FocusContextVolume` — the vtkVolume/mapper/property for one Volume + Scene;
- :class:`OffscreenRenderer`, :func:`render_image` — offscreen renders with numpy layers;
- :func:`add_focus_context` — the same in any ``pyvista.Plotter`` (:mod:`.notebook`: Jupyter).
"""

from .layers import RenderResult
from .mapper import FocusContextVolume
from .offscreen_renderer import OffscreenRenderer, render_image
from .notebook import ClientSideRenderingWarning
from .plotter import FocusContextHandle, PlotterLayers, add_focus_context

__all__ = [
    "ClientSideRenderingWarning",
    "FocusContextHandle",
    "FocusContextVolume",
    "OffscreenRenderer",
    "PlotterLayers",
    "RenderResult",
    "add_focus_context",
    "render_image",
]

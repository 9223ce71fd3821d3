"""A scene's image-space style on every frame of a window (offscreen or a pyvista plotter).

Design (one ``window.Render()`` per styled frame; the choice and its numbers are in
``docs/npr.md``): the window gets three more renderers that share the main renderer's
camera and viewport, in layers between the main renderer (layer 0) and the line overlay
(layer :data:`~fcvr_vtk.render.line_overlay.LINE_LAYER`):

1. layer 0, the main renderer, draws the final image as without a style; its ``EndEvent``
   reads the colour and depth buffers (the volume writes a depth only where its ray met the
   focus: where the focus is visible);
2. layer 1, only for a style with edges: a renderer holding the *same* ``vtkVolume`` (one GPU
   copy of the scan, one shader) redraws it as the focus-diffuse layer over the final pass's
   depth buffer, which it keeps (the seek through a saturated context is on for edge styles,
   so that depth is there wherever the focus lies; ``focus_init.glsl``,
   ``focus_depth_exit.glsl``). Its rays skip the context samples, and those whose kept depth
   shows that the final pass met no focus end at once (``fc_keptDepthMissesFocus``,
   ``focus_dec.glsl``: without that the pass cost a full frame more), the others start a few
   steps before the kept depth (``fc_startNearDepth``; docs/npr.md has the measurements). For the
   order lines-under-context another renderer draws the context in front of the focus;
   each ``StartEvent`` sets the layer uniforms and its ``EndEvent`` reads the buffer back and
   restores them;
3. layer 2: an empty renderer that keeps the buffers; at its ``EndEvent`` the styled frame
   computed by a :class:`fcvr_vtk.npr.chain.StyleChain` is written into the colour buffer
   unblended (``SetRGBACharPixelData``: the pixels land exactly as computed, and the depth
   stays the focus's, which the line overlay is tested against; a 2-D image actor wrote
   depth 0).

A style with no image-space work (none, or object-space lines and shading only) turns the extra
renderers off: the frame costs what it cost before. The layers are read from and written to the
main renderer's viewport only (a plotter may hold several).
"""

from __future__ import annotations

import time

import numpy as np

from ..npr.chain import StyleChain
from ..scene import Style
from . import shader_assembly as sa
from .layers import read_rgba, read_window_depth, viewport_rect
from .mapper import FocusContextVolume

__all__ = ["StylePass"]

PASS_LAYER, COMPOSER_LAYER = 1, 2


def _pass_renderer(main, layer: int):
    from vtkmodules.vtkRenderingCore import vtkRenderer

    renderer = vtkRenderer()
    renderer.SetLayer(layer)
    renderer.SetPreserveColorBuffer(0)
    renderer.SetPreserveDepthBuffer(0)
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.SetBackgroundAlpha(0.0)
    renderer.AutomaticLightCreationOff()
    renderer.InteractiveOff()
    renderer.SetActiveCamera(main.GetActiveCamera())
    renderer.SetViewport(main.GetViewport())
    renderer.DrawOff()
    return renderer


class StylePass:
    """Applies ``focus_context.scene.style`` to every render of ``window`` (see the module doc).

    Attributes
    ----------
    filter_s : float
        Wall-clock seconds of the last styled frame's image-space part (read-backs, the
        chain, the write-back), for the benchmarks.
    chain_cpu_s : float
        CPU seconds (all of the process's threads: numba's) of that frame's chain alone
        (:class:`~fcvr_vtk.npr.chain.StyleChain`). The read-backs are left out of the CPU
        time: reading a buffer waits for llvmpipe's threads to finish the frame, whose CPU
        time would be counted too.
    """

    def __init__(self, focus_context: FocusContextVolume, window, main_renderer) -> None:
        from vtkmodules.vtkCommonCore import vtkCommand

        self.focus_context = focus_context
        self.window = window
        self.main = main_renderer
        self.diffuse_renderer = _pass_renderer(main_renderer, PASS_LAYER)
        self.front_renderer = _pass_renderer(main_renderer, PASS_LAYER)
        self.composer = _pass_renderer(main_renderer, COMPOSER_LAYER)
        self.composer.SetPreserveColorBuffer(1)
        self.composer.SetPreserveDepthBuffer(1)
        for r in (self.diffuse_renderer, self.front_renderer):
            r.AddVolume(focus_context.actor)
        # the focus-diffuse pass draws over the final pass's depth and keeps it
        self.diffuse_renderer.SetPreserveDepthBuffer(1)
        if window.GetNumberOfLayers() <= COMPOSER_LAYER:
            window.SetNumberOfLayers(COMPOSER_LAYER + 1)
        for r in (self.diffuse_renderer, self.front_renderer, self.composer):
            window.AddRenderer(r)
        end = vtkCommand.EndEvent
        self._tags = [
            (main_renderer, main_renderer.AddObserver(end, self._read_final)),
            (self.diffuse_renderer, self.diffuse_renderer.AddObserver(
                vtkCommand.StartEvent, lambda *_: self._set_layer(sa.LAYER_FOCUS_DIFFUSE))),
            (self.diffuse_renderer, self.diffuse_renderer.AddObserver(end, self._read_diffuse)),
            (self.front_renderer, self.front_renderer.AddObserver(
                vtkCommand.StartEvent, lambda *_: self._set_layer(sa.LAYER_CONTEXT_FRONT))),
            (self.front_renderer, self.front_renderer.AddObserver(end, self._read_front)),
            (self.composer, self.composer.AddObserver(end, self._compose)),
        ]  # fmt: skip
        self._layers: dict[str, np.ndarray] = {}
        self.enabled = True
        self.filter_s = 0.0
        self.chain_cpu_s = 0.0
        self._chain = StyleChain()  # its buffers are reused frame to frame
        self._style: Style | None = None
        self.update()

    # -- which renderers draw ---------------------------------------------------------------
    def update(self) -> None:
        """Switch the extra renderers on or off for the scene's style (call after changes)."""
        style = self.focus_context.scene.style
        on = self.enabled and style.active and self.focus_context.focus_active
        edges = on and style.edges != "none"
        self.diffuse_renderer.SetDraw(int(edges))
        self.front_renderer.SetDraw(int(edges and style.order == "lines-under-context"))
        self.composer.SetDraw(int(on))
        self._style = style if on else None
        for r in (self.diffuse_renderer, self.front_renderer, self.composer):
            r.SetViewport(self.main.GetViewport())

    @property
    def active(self) -> bool:
        """The next frame is styled."""
        return self._style is not None

    # -- the per-frame callbacks ------------------------------------------------------------
    def _set_layer(self, mode: int) -> None:
        fcv = self.focus_context
        fcv.exact_layer_depth = False
        fcv.layer_from_depth = True
        fcv.layer_mode = mode

    def _read(self, name: str, depth: bool) -> None:
        t0 = time.perf_counter()
        rect = viewport_rect(self.main)  # the volume's viewport (a plotter may hold several)
        self._layers[name] = read_rgba(self.window, rect)
        if depth:  # the volume writes a depth only where its ray met the focus
            self._layers[f"{name}_mask"] = read_window_depth(self.window, rect) < 1.0
        self.filter_s += time.perf_counter() - t0

    def _read_final(self, *_args) -> None:
        if self._style is not None:
            self.filter_s = self.chain_cpu_s = 0.0
            self._read("final", depth=True)

    def _restore(self) -> None:
        fcv = self.focus_context
        fcv.layer_mode = sa.LAYER_FINAL
        fcv.exact_layer_depth = True
        fcv.layer_from_depth = False

    def _read_diffuse(self, *_args) -> None:
        self._restore()
        self._read("diffuse", depth=True)

    def _read_front(self, *_args) -> None:
        self._restore()
        self._read("front", depth=False)

    def _compose(self, *_args) -> None:
        from vtkmodules.util import numpy_support

        if self._style is None or "final" not in self._layers:
            return
        t0, c0 = time.perf_counter(), time.process_time()
        styled = self._chain(
            self._style,
            self._layers["final"],
            self._layers["final_mask"],
            self._layers.get("diffuse"),
            self._layers.get("diffuse_mask"),
            self._layers.get("front"),
        )
        self.chain_cpu_s = time.process_time() - c0
        self._layers.clear()
        x, y, w, h = viewport_rect(self.main)
        pixels = numpy_support.numpy_to_vtk(np.ascontiguousarray(styled[::-1]).reshape(-1, 4))
        self.window.SetRGBACharPixelData(x, y, x + w - 1, y + h - 1, pixels, 0, 0)
        self.filter_s += time.perf_counter() - t0

    def detach(self) -> None:
        for obj, tag in self._tags:
            obj.RemoveObserver(tag)
        for r in (self.diffuse_renderer, self.front_renderer):
            r.RemoveVolume(self.focus_context.actor)
        for r in (self.diffuse_renderer, self.front_renderer, self.composer):
            self.window.RemoveRenderer(r)

"""Offscreen focus + context rendering to numpy: :class:`OffscreenRenderer`, :func:`render_image`.

Layers take two passes (three with lines), all with the one compiled shader (a uniform selects
what a pass writes):

1. the final image — context, focus, lines — read from the colour buffer;
2. on request, the focus-only pass: no context samples, the hit written with its diffuse colour,
   the share of the light its shadow ray lets through and its exact depth (colour buffer ->
   ``focus_diffuse`` and, from its alpha, ``focus_light``; depth buffer -> ``focus_depth``);
3. with lines set, a depth-only pass of the focus plus the line layer, not anti-aliased
   (-> ``lines_rgba``).

A one-pass design would need a third render target that VTK's mapper does not offer in its
window path. Pass 2 skips the context but still marches every ray to its first focus crossing
(or out of the volume): it costs about as much as pass 1 (0.96–1.07x in the ``render``
benchmark, "layer cost"), so layers are rendered only when asked for (``render(layers=True)``).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .. import offscreen
from ..camera import ViewGeometry
from ..scene import Scene
from ..volume_input import VolumeLike, as_volume
from . import shader_assembly as sa
from ..sampling import classify_rays
from .adaptive import AdaptiveSampling
from .layers import RenderResult, read_rgba, read_window_depth, split_light_fraction, unproject
from .line_overlay import LineOverlay
from .region_mask import MaskTexture
from .mapper import FocusContextVolume, SceneHolder
from .time_critical import TimeCriticalKeeper
from .scene_lines import scene_lines
from .style_pass import StylePass
from .upload import texture_bytes
from .view import apply_camera, apply_view

if TYPE_CHECKING:
    from vtkmodules.vtkCommonDataModel import vtkPolyData

__all__ = ["OffscreenRenderer", "render_image"]


class OffscreenRenderer(SceneHolder):
    """A reusable offscreen window rendering one volume with one (observed) scene.

    The window, the uploaded volume and the compiled shader are kept between calls: a sequence
    of :meth:`render` calls compiles once (until a feature switch changes the shader).

    Parameters
    ----------
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`).
    scene : Scene, optional
        Observed; default ``Scene()``.
    size : (width, height)
        Of the image, in pixels.
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array.

    Examples
    --------
    >>> import fcvr_vtk as fc
    >>> volume = fc.load(fc.sample_path("ct-abdomen"))
    >>> with fc.OffscreenRenderer(volume, fc.Scene.from_preset("ct-bone"), (64, 64)) as r:
    ...     first = r.render()
    ...     r.scene.focus.iso = 300.0          # a uniform: no recompilation
    ...     second = r.render()
    >>> second.rgba.shape, second.stats["shader_builds"]
    ((64, 64, 4), 1)
    """

    def __init__(
        self,
        volume: VolumeLike,
        scene: Scene | None = None,
        size: tuple[int, int] = (512, 512),
        *,
        spacing: Sequence[float] | None = None,
    ) -> None:
        from vtkmodules.vtkRenderingCore import vtkRenderer

        volume = as_volume(volume, spacing)
        self.volume = volume
        self.size = (int(size[0]), int(size[1]))
        self.window = offscreen.render_window(self.size)
        self.window.SetAlphaBitPlanes(1)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.0, 0.0, 0.0)
        self.renderer.SetBackgroundAlpha(0.0)
        # no VTK lights: the shader does its own lighting, and a headlight would make VTK rebuild
        # the shader after every camera change (see render/lights.py)
        self.renderer.AutomaticLightCreationOff()
        self.window.AddRenderer(self.renderer)
        self.focus_context = FocusContextVolume(volume, scene if scene is not None else Scene())
        self.renderer.AddVolume(self.focus_context.actor)
        self.overlay = LineOverlay()
        self.overlay.attach(self.window, self.renderer)
        self.style_pass = StylePass(self.focus_context, self.window, self.renderer)
        self.first_frame_s: float | None = None
        #: a concrete view to render instead of ``scene.camera``'s (e.g. the desktop view as
        #: the mouse left it, for a screenshot); None follows the scene
        self.view_override: ViewGeometry | None = None
        self.view = apply_camera(self.renderer, volume, self.scene.camera)
        self.adaptive = AdaptiveSampling(self.focus_context, self.window, self.renderer)
        self.mask_texture = MaskTexture(self.focus_context, self.window, self.renderer)
        self.keeper: TimeCriticalKeeper | None = None

    @property
    def warnings(self) -> list[str]:
        return self.focus_context.warnings

    def set_lines(self, polydata) -> None:
        """Lines to draw over the image (``vtkPolyData``/``pyvista.PolyData``), None for none."""
        self.overlay.set_lines(polydata)
        self.focus_context.overlay_lines = self.overlay.has_lines

    # -- rendering --------------------------------------------------------------------------
    def _draw(self) -> float:
        """One window render (with the compile-failure fallback); returns its seconds."""
        if self.scene.time_critical.still and self.keeper is None:
            self.keeper = TimeCriticalKeeper(self.focus_context, self.window)
        self.overlay.apply_style(self.scene.lines)
        self.style_pass.update()
        if self.view_override is None:
            self.view = apply_camera(self.renderer, self.volume, self.scene.camera)
        else:
            self.view = apply_view(self.renderer, self.view_override)
        t0 = time.perf_counter()
        self.window.Render()
        if self.focus_context.check_compile():
            self.window.Render()
        seconds = time.perf_counter() - t0
        if self.first_frame_s is None:
            self.first_frame_s = seconds
        return seconds

    @contextlib.contextmanager
    def same_frame(self) -> Iterator[None]:
        """Extra passes of the last frame: the importance map and the frame timing stay."""
        self.adaptive.frozen = True
        if self.keeper is not None:
            self.keeper.paused = True
        try:
            yield
        finally:
            self.adaptive.frozen = False
            if self.keeper is not None:
                self.keeper.paused = False

    def sampling_classes(self) -> np.ndarray:
        """After a render with adaptive sampling: how each pixel's ray of that frame was
        sampled (``fcvr_vtk.sampling.statistics`` classes: high / corrected / low / no ray),
        from a diagnostics pass with the same importance map."""
        fcv = self.focus_context
        if not fcv.scene.adaptive.enabled or self.adaptive.uploaded is None:
            raise ValueError("sampling classes need a render with adaptive sampling on")
        with self.same_frame():
            fcv.set_adaptive_state(view=1)
            try:
                self._draw()
                return classify_rays(read_rgba(self.window))
            finally:
                fcv.set_adaptive_state(view=0)

    @contextlib.contextmanager
    def _layer_pass(self, mode: int) -> Iterator[bool]:
        """Within the block, draws render the layer ``mode`` instead of the final image, without
        the line overlay and the style pass; yields whether the overlay had lines. All three are
        restored after it, also on an error."""
        fcv = self.focus_context
        had_lines = self.overlay.has_lines
        self.overlay.actor.SetVisibility(False)
        self.style_pass.enabled = False
        fcv.layer_mode = mode
        try:
            yield had_lines
        finally:
            fcv.layer_mode = sa.LAYER_FINAL
            self.style_pass.enabled = True
            self.overlay.actor.SetVisibility(had_lines)

    def time_frames(self, n: int = 3) -> list[float]:
        """Seconds of ``n`` final-image renders (after a warm-up render if none happened yet)."""
        if self.first_frame_s is None:
            self._draw()
        return [self._draw() for _ in range(n)]

    def render(self, layers: bool = True) -> RenderResult:
        """Render the final image and, when ``layers``, the focus layers (see the module doc)."""
        fcv = self.focus_context
        frame_s = self._draw()
        rgba = read_rgba(self.window)
        diffuse = depth = points = light = lines = None
        layers_s = 0.0
        if layers:
            t0 = time.perf_counter()
            with self._layer_pass(sa.LAYER_FOCUS_DIFFUSE) as had_lines:
                with self.same_frame():
                    self._draw()
                    diffuse = read_rgba(self.window)
                    zwin = read_window_depth(self.window)
                    hit = (
                        (diffuse[..., 3] > 0) & (zwin < 1.0)
                        if fcv.focus_active
                        else np.zeros(zwin.shape, bool)
                    )
                    points, depth = unproject(zwin, self.renderer, hit)
                    light = split_light_fraction(diffuse, hit)
                    if not fcv.focus_active:
                        diffuse[:] = 0
                    if had_lines:
                        self.overlay.actor.SetVisibility(True)
                        fcv.layer_mode = sa.LAYER_DEPTH_ONLY
                        with self.overlay.aliased():
                            self._draw()
                        lines = read_rgba(self.window)
            layers_s = time.perf_counter() - t0
        stats = {
            "first_frame_s": self.first_frame_s,
            "frame_s": frame_s,
            "layers_s": layers_s,
            "shader_builds": fcv.shader_builds,
            "texture_bytes": texture_bytes(self.volume),
            "volume_bytes": self.volume.nbytes,
        }
        return RenderResult(
            rgba=rgba,
            focus_diffuse=diffuse,
            focus_depth=depth,
            focus_points=points,
            focus_light=light,
            lines_rgba=lines,
            stats=stats,
            warnings=list(fcv.warnings),
            view=self.view,
        )

    def principal_curvatures(self, max_curvature: float = 1.0) -> np.ndarray:
        """κ1 ≥ κ2 (1/mm) of the focus surface at each pixel, as the ridge/valley style computes
        them: float32 (H, W, 2), NaN where the focus is not hit.

        Read back through 8 bits: values are clamped to ±``max_curvature`` and resolved to
        ``max_curvature / 127.5``. The first call compiles the curvature layer into the shader.
        """
        if not max_curvature > 0:
            raise ValueError(f"max_curvature must be > 0, got {max_curvature}")
        fcv = self.focus_context
        if not fcv.curvature_layer:
            fcv.curvature_layer = True
            fcv.sync()
        fcv.curvature_scale = 1.0 / max_curvature
        with self._layer_pass(sa.LAYER_CURVATURE):
            self._draw()
            rgba = read_rgba(self.window)
        k = (rgba[..., :2].astype(np.float32) / 255.0 - 0.5) * 2.0 * max_curvature
        k[(rgba[..., 3] == 0) | (not fcv.focus_active)] = np.nan
        return k

    def close(self) -> None:
        self.style_pass.detach()
        if self.keeper is not None:
            self.keeper.close()
        self.adaptive.close()
        self.mask_texture.close()
        self.focus_context.close()
        self.window.Finalize()

    def __enter__(self) -> OffscreenRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render_image(
    volume: VolumeLike,
    scene: Scene | None = None,
    size: tuple[int, int] = (512, 512),
    *,
    lines: vtkPolyData | None = None,
    layers: bool = True,
    spacing: Sequence[float] | None = None,
) -> RenderResult:
    """Render ``volume`` with ``scene`` offscreen once (see :class:`OffscreenRenderer`).

    Parameters
    ----------
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`).
    scene : Scene, optional
        Default ``Scene()``. Its style applies (``scene.style``).
    size : (width, height)
        Of the image, in pixels.
    lines : vtkPolyData or pyvista.PolyData, optional
        Drawn over the image, hidden behind the focus. Without them the lines ``scene.lines``
        switches on are extracted for the scene's camera.
    layers : bool
        Also render the focus layers (``focus_diffuse``, ``focus_depth``, ``focus_light``,
        ``lines_rgba``): about one more pass.
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array.

    Returns
    -------
    RenderResult
        ``rgba`` (H, W, 4) uint8 premultiplied over transparent black, the layers, ``stats``,
        ``warnings``; ``result.save("x.png")`` writes it.

    Notes
    -----
    For several renders keep an :class:`OffscreenRenderer`: this function compiles every time.

    Examples
    --------
    >>> import numpy as np, fcvr_vtk as fc
    >>> z, y, x = np.mgrid[-1:1:48j, -1:1:48j, -1:1:48j]
    >>> ball = (1000 * (1 - np.sqrt(x**2 + y**2 + z**2))).astype(np.int16)
    >>> result = fc.render_image(ball, fc.Scene(), (64, 64), spacing=(2, 2, 2))
    >>> result.rgba.shape, bool(result.focus_mask.any())
    ((64, 64, 4), True)
    """
    volume = as_volume(volume, spacing)
    with OffscreenRenderer(volume, scene, size) as renderer:
        aspect = renderer.size[0] / renderer.size[1]
        renderer.set_lines(lines if lines is not None else scene_lines(volume, renderer.scene, aspect))
        return renderer.render(layers=layers)

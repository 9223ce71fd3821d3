"""The focus + context renderer in any ``pyvista.Plotter``: :func:`add_focus_context`.

The handle observes its scene: ``handle.scene.focus.iso = 300`` updates a uniform and
re-renders the plotter (which draws nothing before ``show()`` — pyvista's rule). The scene's
image-space style (``scene.style``) is applied to every frame the plotter draws
(:mod:`~fcvr_vtk.render.style_pass`); its object-space lines come from :meth:`set_lines`. The plotter's
headlights become equivalent camera lights (see :mod:`fcvr_vtk.render.lights`), so rotating the
view never rebuilds the shader.

Everything is drawn inside the plotter's own render window — the volume on layer 0, the style's
passes and its composed frame on layers 1–2, the lines on layer 3 — so ``plotter.screenshot()``,
PyVista's ``static`` notebook backend and trame's server rendering all show the styled image
with its lines. The lines ``scene.lines`` switches on follow the plotter's camera
(:class:`~fcvr_vtk.render.scene_lines.CameraLines`, re-extracted before a frame whose camera
moved) until :meth:`FocusContextHandle.set_lines` hands over lines of the caller's own.
The window's multisampling is turned off (as offscreen): a screenshot then equals
:func:`~fcvr_vtk.render.render_image`'s image over the plotter's background, pixel for pixel.
"""

from __future__ import annotations

import dataclasses
import weakref
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ..errors import FcvrError
from ..scene import Scene
from ..volume import Volume
from ..volume_input import VolumeLike, as_volume
from .adaptive import AdaptiveSampling
from .region_mask import MaskTexture
from .lights import still_headlights
from .line_overlay import LineOverlay
from .mapper import FocusContextVolume, SceneHolder
from .notebook import server_side_backend
from .scene_lines import CameraLines
from .style_pass import StylePass
from .view import apply_camera

if TYPE_CHECKING:
    import pyvista

__all__ = ["FocusContextHandle", "PlotterLayers", "add_focus_context"]

#: plotter -> weak reference to the handle drawing in it: one per plotter, since the style pass
#: reads and writes the plotter's whole window (weak both ways: the registry keeps nothing alive)
_HANDLES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


@dataclasses.dataclass(frozen=True)
class PlotterLayers:
    """The layers a handle draws in its plotter's window, bottom to top.

    Attributes
    ----------
    volume : vtkVolume
        The focus + context ray casting (window layer 0, the plotter's own renderer).
    style : StylePass
        The scene's image-space style (layers 1 and 2); ``style.active`` says whether the next
        frame is styled, ``style.enabled = False`` shows the unstyled frame.
    lines : vtkActor
        The line drawing (layer 3): its mapper's input is the current lines, its visibility
        whether any are drawn.
    """

    volume: Any
    style: StylePass
    lines: Any


class FocusContextHandle(SceneHolder):
    """What :func:`add_focus_context` returns: the live scene, the layers, lines and removal.

    Attributes
    ----------
    scene : Scene
        Observed: ``handle.scene.focus.iso = 300`` re-renders the plotter. Assign another scene
        to switch. Camera changes move the plotter's camera.
    layers : PlotterLayers
        The volume, style and line layers in the plotter's window.
    lines : pyvista.PolyData or None
        The lines drawn now (followed from ``scene.lines`` or given to :meth:`set_lines`).
    follow_lines : bool
        Re-extract the lines ``scene.lines`` asks for when the camera or a line input changes
        (True until :meth:`set_lines` is called; set it back to follow again).
    renderer_warnings : list of str
        Messages for the user (isovalue outside the data, shader fallback, NaN voxels).
    focus_context : FocusContextVolume
        The VTK side (mapper, property, ``actor``), for inspection.
    plotter : pyvista.Plotter
        The plotter it draws in.
    volume : Volume
        The volume it renders.

    Examples
    --------
    >>> import pyvista as pv, fcvr_vtk as fc
    >>> p = pv.Plotter(off_screen=True, window_size=(96, 96))
    >>> h = fc.add_focus_context(p, fc.load(fc.sample_path("engine")))  # doctest: +SKIP
    >>> h.scene.lines.contours = True        # extracted for the plotter's camera  # doctest: +SKIP
    >>> h.lines.n_lines > 0                                               # doctest: +SKIP
    True
    >>> p.close()
    """

    def __init__(
        self, plotter: pyvista.Plotter, volume: Volume, scene: Scene, follow_lines: bool = True
    ) -> None:
        self.plotter = plotter
        self.volume = volume
        self.follow_lines = follow_lines
        self._camera_lines = CameraLines(volume)
        self.focus_context = FocusContextVolume(volume, scene)
        self.focus_context.on_change.append(self._on_change)
        renderer = plotter.renderer
        # single-sampled buffers, as offscreen (offscreen.render_window): read back from a
        # multisampled window the style's layers come out thinner and paler than offscreen
        plotter.render_window.SetMultiSamples(0)
        renderer.AddVolume(self.focus_context.actor)
        self.overlay = LineOverlay()
        self.overlay.apply_style(scene.lines)
        self.overlay.attach(plotter.render_window, renderer)
        self.style_pass = StylePass(self.focus_context, plotter.render_window, renderer)
        self._apply_camera()
        #: the importance map of ``scene.adaptive`` (inactive while adaptive sampling is off)
        self.adaptive = AdaptiveSampling(self.focus_context, plotter.render_window, renderer)
        #: a mask region's distance field (bound only while the region is a mask)
        self.mask_texture = MaskTexture(self.focus_context, plotter.render_window, renderer)
        self._removed = False
        plotter.add_on_render_callback(self._after_render)
        _HANDLES[plotter] = weakref.ref(self)
        # lights added later (e.g. a new light kit) are tamed before each render
        self._light_tag = renderer.AddObserver("StartEvent", lambda *_: still_headlights(renderer))
        self._lines_tag = renderer.AddObserver("StartEvent", self._follow_lines)
        plotter.render()  # a plotter already on screen shows it now (before show(): a no-op)

    def __repr__(self) -> str:
        state = "removed" if self._removed else "active"
        return (
            f"FocusContextHandle({state}, {self.volume!r}, warnings={len(self.renderer_warnings)})"
        )

    def _scene_replaced(self) -> None:
        self._on_change("")

    @property
    def renderer_warnings(self) -> list[str]:
        return self.focus_context.warnings

    @property
    def layers(self) -> PlotterLayers:
        return PlotterLayers(self.focus_context.actor, self.style_pass, self.overlay.actor)

    @property
    def lines(self):
        return self.overlay.actor.GetMapper().GetInput() if self.overlay.has_lines else None

    def set_lines(self, polydata, render: bool = True) -> None:
        """Lines drawn over the image, hidden behind the focus surface; None removes them.

        Lines given here replace those followed from ``scene.lines`` (:attr:`follow_lines`
        becomes False). ``render=False`` leaves the frame to a render that is coming anyway
        (e.g. the one this handle makes for a scene change, for an observer registered before
        the handle's).
        """
        self.follow_lines = False
        self.overlay.set_lines(polydata)
        self.focus_context.overlay_lines = self.overlay.has_lines
        if render:
            self.plotter.render()

    def _follow_lines(self, *_args) -> None:
        # the main renderer's StartEvent: the line layer draws later in this same frame
        w, h = self.plotter.render_window.GetSize()
        if self.follow_lines and self._camera_lines.update(
            self.scene, self.plotter.renderer.GetActiveCamera(), w / max(h, 1)
        ):
            self.overlay.set_lines(self._camera_lines.lines)

    def _apply_camera(self) -> None:
        apply_camera(self.plotter.renderer, self.volume, self.scene.camera)
        self.plotter.renderer.camera_set = True  # keep pyvista's show() from resetting it

    def _on_change(self, path: str) -> None:
        if self._removed:
            return
        if path in ("", "camera") or path.startswith("camera."):
            self._apply_camera()
        if path in ("", "lines") or path.startswith("lines."):
            self.overlay.apply_style(self.scene.lines)
        self.style_pass.update()
        self.plotter.render()

    @staticmethod
    def _registered(plotter) -> FocusContextHandle | None:
        """The live handle drawing in ``plotter``, if any."""
        ref = _HANDLES.get(plotter)
        handle = ref() if ref is not None else None
        return handle if handle is not None and not handle._removed else None

    def _after_render(self, plotter) -> None:
        # runs after pyvista's render, outside VTK's Render: safe to render again
        if not self._removed and self.focus_context.check_compile():
            plotter.render_window.Render()

    def remove(self, render: bool = True) -> None:
        """Take the volume and the line layer out of the plotter and stop observing;
        ``render=False`` leaves the frame to the next render (e.g. another volume's first)."""
        if self._removed:
            return
        self._removed = True
        if self._registered(self.plotter) is self:
            del _HANDLES[self.plotter]
        self.plotter.renderer.RemoveObserver(self._light_tag)
        self.plotter.renderer.RemoveObserver(self._lines_tag)
        self.plotter.renderer.RemoveVolume(self.focus_context.actor)
        self.adaptive.close()
        self.mask_texture.close()
        self.overlay.detach()
        self.style_pass.detach()
        self.focus_context.close()
        if render:
            self.plotter.render()


def add_focus_context(
    plotter: pyvista.Plotter,
    volume: VolumeLike,
    scene: Scene | None = None,
    *,
    spacing: Sequence[float] | None = None,
    follow_lines: bool = True,
) -> FocusContextHandle:
    """Add the focus + context rendering of ``volume`` to ``plotter``.

    Works in any PyVista plotter: ``pyvista.Plotter`` (on- or off-screen),
    ``pyvistaqt.BackgroundPlotter`` / ``QtInteractor`` and the desktop window's console.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Its active renderer gets the volume; its window gets the style and line layers.
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`); image data keep their geometry.
    scene : Scene, optional
        Observed from now on (default ``Scene()``); e.g. ``Scene.from_preset("ct-bone")`` or
        :func:`fcvr_vtk.initial_scene`.
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array (``array[k, j, i]``).
    follow_lines : bool
        Extract the lines ``scene.lines`` switches on for the plotter's camera before each
        frame whose view changed (False: only lines given to
        :meth:`FocusContextHandle.set_lines` are drawn).

    Returns
    -------
    FocusContextHandle
        The live scene, the layers, the lines; ``handle.remove()`` takes it all out again.

    Raises
    ------
    FcvrError
        The plotter already shows a focus + context rendering (one per plotter: the style pass
        reads and writes its whole window); ``remove()`` that handle first, or use another
        plotter.

    Notes
    -----
    In Jupyter, a plotter whose notebook backend renders in the browser (``client``,
    ``html``: vtk.js, which cannot run this shader) is switched to server rendering with a
    :class:`~fcvr_vtk.render.notebook.ClientSideRenderingWarning`; ``static`` and trame's
    ``server`` backends show the rendering as ``plotter.screenshot()`` does.

    Examples
    --------
    >>> import pyvista as pv
    >>> import fcvr_vtk as fc
    >>> p = pv.Plotter(off_screen=True, window_size=(128, 128))
    >>> volume = fc.load(fc.sample_path("ct-abdomen"))
    >>> h = fc.add_focus_context(p, volume, fc.Scene.from_preset("ct-bone"))
    >>> image = p.screenshot(return_img=True)          # the styled image with its lines
    >>> image.shape
    (128, 128, 3)
    >>> h.scene.focus.iso = 400.0                      # a uniform: re-renders, no rebuild
    >>> p.close()
    """
    current = FocusContextHandle._registered(plotter)
    if current is not None:
        raise FcvrError(
            f"this plotter already shows {current.volume!r}: call handle.remove() first, or use "
            "another plotter (one focus + context rendering per plotter)"
        )
    server_side_backend(plotter)
    return FocusContextHandle(
        plotter,
        as_volume(volume, spacing),
        scene if scene is not None else Scene(),
        follow_lines=follow_lines,
    )

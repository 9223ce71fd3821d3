"""The focus + context renderer in any ``pyvista.Plotter``: :func:`add_focus_context`.

The handle observes its scene: ``handle.scene.focus.iso = 300`` updates a uniform and
re-renders the plotter (which draws nothing before ``show()`` — pyvista's rule). The scene's
image-space style (``scene.style``) is applied to every frame the plotter draws
(:mod:`~fcvr_vtk.render.style_pass`); its object-space lines come from :meth:`set_lines`. The plotter's
headlights become equivalent camera lights (see :mod:`fcvr_vtk.render.lights`), so rotating the
view never rebuilds the shader.
"""

from __future__ import annotations

from ..scene import Scene
from ..volume import Volume
from .adaptive import AdaptiveSampling
from .lights import still_headlights
from .line_overlay import LineOverlay
from .mapper import FocusContextVolume, SceneHolder
from .style_pass import StylePass
from .view import apply_camera

__all__ = ["FocusContextHandle", "add_focus_context"]


class FocusContextHandle(SceneHolder):
    """What :func:`add_focus_context` returns: the scene, warnings, lines and removal.

    Attributes
    ----------
    scene : Scene
        Observed; assign another scene to switch. Camera changes move the plotter's camera.
    renderer_warnings : list of str
        Messages for the user (isovalue outside the data, shader fallback, NaN voxels).
    focus_context : FocusContextVolume
        The VTK side (mapper, property, ``actor``), for inspection.
    """

    def __init__(self, plotter, volume: Volume, scene: Scene) -> None:
        self.plotter = plotter
        self.volume = volume
        self.focus_context = FocusContextVolume(volume, scene)
        self.focus_context.on_change.append(self._on_change)
        renderer = plotter.renderer
        renderer.AddVolume(self.focus_context.actor)
        self.overlay = LineOverlay()
        self.overlay.apply_style(scene.lines)
        self.overlay.attach(plotter.render_window, renderer)
        self.style_pass = StylePass(self.focus_context, plotter.render_window, renderer)
        self._apply_camera()
        #: the importance map of ``scene.adaptive`` (inactive while adaptive sampling is off)
        self.adaptive = AdaptiveSampling(self.focus_context, plotter.render_window, renderer)
        self._removed = False
        plotter.add_on_render_callback(self._after_render)
        # lights added later (e.g. a new light kit) are tamed before each render
        self._light_tag = renderer.AddObserver("StartEvent", lambda *_: still_headlights(renderer))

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

    def set_lines(self, polydata, render: bool = True) -> None:
        """Lines drawn over the image, hidden behind the focus surface; None removes them.

        ``render=False`` leaves the frame to a render that is coming anyway (e.g. the one this
        handle makes for a scene change, for an observer registered before the handle's).
        """
        self.overlay.set_lines(polydata)
        if render:
            self.plotter.render()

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

    def _after_render(self, plotter) -> None:
        # runs after pyvista's render, outside VTK's Render: safe to render again
        if not self._removed and self.focus_context.check_compile():
            plotter.render_window.Render()

    def remove(self) -> None:
        """Take the volume and the line layer out of the plotter and stop observing."""
        if self._removed:
            return
        self._removed = True
        self.plotter.renderer.RemoveObserver(self._light_tag)
        self.plotter.renderer.RemoveVolume(self.focus_context.actor)
        self.adaptive.close()
        self.overlay.detach()
        self.style_pass.detach()
        self.focus_context.close()
        self.plotter.render()


def add_focus_context(plotter, volume: Volume, scene: Scene | None = None) -> FocusContextHandle:
    """Add the focus + context rendering of ``volume`` to ``plotter`` (on- or off-screen).

    Examples
    --------
    >>> import pyvista as pv  # doctest: +SKIP
    >>> pl = pv.Plotter(off_screen=True)  # doctest: +SKIP
    >>> handle = add_focus_context(pl, volume, Scene.from_preset("ct-bone"))  # doctest: +SKIP
    >>> pl.show(auto_close=False)  # doctest: +SKIP
    >>> handle.scene.focus.iso = 300.0  # re-renders  # doctest: +SKIP
    """
    return FocusContextHandle(plotter, volume, scene if scene is not None else Scene())

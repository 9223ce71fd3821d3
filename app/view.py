"""The 3-D view: pyvistaqt's ``QtInteractor`` that draws a frame only when one is needed.

pyvistaqt renders the whole VTK scene in every ``paintGL`` except the one a finished render
scheduled, because pyvista may change a scene without asking for a repaint. In a main window
Qt repaints the view whenever a sibling widget repaints — a progress bar step, a slider moved
in a dock, a menu closing — and without a GPU one frame of a 256³ scan costs a second or more,
so every such repaint held the GUI thread for that long. In this window every scene change
renders explicitly (the renderer's handle on each scene change, the interactor on each mouse
event), so a repaint that follows no change only needs the last frame blitted again: the view
re-renders on a paint only after a resize, a new GL context, a show, a grab or an explicit
``update()``/``repaint()`` — exactly the events after which pyvistaqt itself marks its frame
stale. Code that changes the VTK scene directly (a console ``plotter.add_mesh``) calls
``plotter.render()``, as pyvista's own methods do.
"""

from __future__ import annotations

from pyvistaqt import QtInteractor


class SceneView(QtInteractor):
    def __init__(self, parent=None, **kwargs) -> None:
        self._frame_held = False  # the last render's frame is current: a repaint just blits it
        super().__init__(parent, auto_update=False, **kwargs)
        self.ren_win.AddObserver("EndEvent", self._frame_done)

    def _frame_done(self, *_) -> None:
        self._frame_held = True

    def _stale(self) -> None:
        self._frame_held = False

    def paintGL(self) -> None:  # noqa: N802 (Qt name)
        if self._frame_held:
            self._frame_fresh = True  # pyvistaqt's flag: blit without rendering
        super().paintGL()

    def resizeGL(self, w: int, h: int) -> None:  # noqa: N802
        self._stale()
        super().resizeGL(w, h)

    def initializeGL(self) -> None:  # noqa: N802
        self._stale()
        super().initializeGL()

    def update(self, *args) -> None:
        self._stale()
        super().update(*args)

    def repaint(self, *args) -> None:
        self._stale()
        super().repaint(*args)

    def grab(self, *args, **kwargs):
        self._stale()
        return super().grab(*args, **kwargs)

    def grabFramebuffer(self, *args):  # noqa: N802
        self._stale()
        return super().grabFramebuffer(*args)

    def showEvent(self, event) -> None:  # noqa: N802
        self._stale()
        super().showEvent(event)

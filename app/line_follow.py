"""Keep the object-space line drawing in step with the camera and the scene.

While the user drags, lines are re-extracted at most every :data:`INTERACTIVE_INTERVAL_MS`; when
the camera comes to rest a ``full`` extraction replaces them, so a still frame never misses a
line. In ``scene.lines.mode`` "auto" the drag uses the extractor's ``interactive`` mode only
where it pays: its views are timed against the full ones of the same surface, and once one costs
more than :data:`INTERACTIVE_GAIN` of a full view the drag draws full-mode lines, which miss
nothing. On real scans lines lie near almost every face and interactive views cost more than
full ones (BENCHMARKS.md, "Interactive against full mode", the seeded search itself included:
in five runs 1.03–1.43× on the shared scans, with one 0.94×); on smooth shapes they cost up to
an eighth less. ``scene.lines.mode`` can pin either mode.

A scene change that moves the lines (isovalue, camera, kinds) is followed before the renderer
draws its frame for it — the follower observes the scene first (:meth:`attach` comes after the
renderer's handle is made) and hands over the new lines without a render of its own — so the
slider's hot path draws one frame per change, lines or not.

The view-independent stage (isosurface and its derivatives, 0.1–0.4 s for a 256³ scan, about
1.1–1.3 s for a full-size CT on two cores; BENCHMARKS.md) depends only on the isovalue. It is
built on a worker thread — numpy and VTK release the GIL, so the window stays responsive while
an isovalue slider is dragged — and only for the latest isovalue asked for. Per-view extraction
runs on the GUI thread where it takes a few ms to tens of ms (surfaces up to
:data:`WORKER_FACES` faces), keeping the one-frame-per-change hot path above; on larger
surfaces (a full-size CT: about 85 ms of CPU for a full-mode view, 42 ms wall on two threads)
it runs on a view worker instead (the kernels release the GIL), for the latest camera asked
for, and the lines are drawn when they arrive, so the GUI thread is never held up by them.
The compiled kernels are compiled (or loaded from numba's on-disk cache) on a worker at
start-up, and the builders wait for that, so the GUI thread never runs the compiler.
"""

from __future__ import annotations

import threading

from PySide6 import QtCore

from fcvr_vtk.camera import Camera, from_vtk_camera
from fcvr_vtk.lines import LineExtractor
from fcvr_vtk.lines.warmup import warm_up
from fcvr_vtk.region import cut_scene_lines

INTERACTIVE_INTERVAL_MS = 60
#: in "auto" mode the drag keeps interactive mode while its views cost less than this share of
#: the surface's last full view (a gain smaller than that is not worth the lines it may miss)
INTERACTIVE_GAIN = 0.9
#: surfaces with more faces than this have their per-view extractions on the view worker
WORKER_FACES = 1_000_000
#: scene paths whose change can change the lines (colour and width only restyle them)
_WHOLE_SECTIONS = ("", "lines", "focus", "camera", "region", "clip")
_LINE_INPUTS = (
    "lines.contours", "lines.suggestive", "lines.mode", "lines.min_",
    "focus.iso", "focus.enabled", "camera.", "region.", "clip.",
)


class LineFollower(QtCore.QObject):
    """Extracts lines for the view's camera and hands them to the renderer's line overlay."""

    _built = QtCore.Signal(object)  # a LineExtractor whose surface is ready (from the worker)
    #: (extractor, lines, (mode, seconds)) from the view worker
    _viewed = QtCore.Signal(object, object, object)

    def __init__(self, view, volume, scene, parent=None) -> None:
        """Observes ``scene`` from now on; make it before the renderer's handle (see above)."""
        super().__init__(parent)
        self.view, self.volume, self.scene = view, volume, scene
        self.handle = None
        self.current = None  # the polydata last handed to the renderer
        self._extractor: LineExtractor | None = None
        self._building: threading.Thread | None = None
        self._built.connect(self._on_built)
        self._viewing: threading.Thread | None = None
        self._pending: dict | None = None  # the latest view asked for while one is extracted
        self._viewed.connect(self._on_viewed)
        #: the last view's seconds per mode, on the current extractor's surface
        self.view_seconds: dict[str, float] = {}
        self._moving = False
        self._timer = QtCore.QTimer(self, singleShot=True, interval=INTERACTIVE_INTERVAL_MS)
        self._timer.timeout.connect(self._refresh_moving)
        self._style = view.iren.interactor.GetInteractorStyle()
        self._tags = [
            self._style.AddObserver("StartInteractionEvent", self._on_start),
            self._style.AddObserver("InteractionEvent", self._on_move),
            self._style.AddObserver("EndInteractionEvent", self._on_end),
        ]
        self._unobserve = scene.observe(self._scene_changed)
        # compile (or load from numba's cache) the line kernels before lines are asked for
        threading.Thread(target=warm_up, name="fcvr-line-kernels", daemon=True).start()

    def attach(self, handle) -> None:
        """Hand lines to ``handle`` (from :func:`fcvr_vtk.add_focus_context`) from now on."""
        self.handle = handle
        self.refresh()

    def kinds(self) -> tuple[str, ...]:
        lines = self.scene.lines
        chosen = (("contours", lines.contours), ("suggestive", lines.suggestive))
        return tuple(kind for kind, on in chosen if on) if self.scene.focus.enabled else ()

    @property
    def busy(self) -> bool:
        """True while the view-independent stage is being built."""
        return self._building is not None

    def refresh(self, moving: bool = False, render: bool = True, camera=None) -> None:
        """Show the lines for ``camera`` (default: the view's, as the mouse left it), or clear
        them when none is enabled; ``render=False`` leaves the frame to a render that is coming
        anyway."""
        if self.handle is None:
            return
        kinds = self.kinds()
        ready = self._extractor is not None and self._extractor.iso == self.scene.focus.iso
        if not kinds or not ready:
            self._show(None, render)
            if kinds:
                self._build()
            return
        lines = self.scene.lines
        mode = lines.mode if lines.mode != "auto" else self._auto_mode(moving)
        request = {
            "camera": camera if camera is not None else self.view.renderer.GetActiveCamera(),
            "kinds": kinds,
            "mode": mode,
            "min_angle_deg": lines.min_angle_deg,
            "min_strength": lines.min_strength,
        }
        if len(self._extractor.surface.faces) <= WORKER_FACES:
            polydata = self._extractor.extract(**request)
            self.view_seconds[mode] = self._extractor.timings["view_dependent_s"]
            self._show(polydata, render)
            return
        request["camera"] = _snapshot(request["camera"])  # a vtkCamera stays on this thread
        self._pending = request
        if self._viewing is None:
            self._view()

    def _auto_mode(self, moving: bool) -> str:
        """The mode "auto" stands for: full at rest; while moving interactive, unless an
        interactive view of this surface cost more than :data:`INTERACTIVE_GAIN` of its last
        full view."""
        full, interactive = (self.view_seconds.get(m) for m in ("full", "interactive"))
        pays = full is None or interactive is None or interactive < INTERACTIVE_GAIN * full
        return "interactive" if moving and pays else "full"

    def close(self) -> None:
        self._timer.stop()
        self._unobserve()
        for tag in self._tags:
            self._style.RemoveObserver(tag)
        self._pending = None
        for worker in (self._building, self._viewing):
            if worker is not None:
                worker.join()

    # -- per-view extraction of large surfaces on the view worker ---------------------------
    def _view(self) -> None:
        request, self._pending = self._pending, None
        extractor = self._extractor

        def work() -> None:
            lines = extractor.extract(**request)
            cost = request["mode"], extractor.timings["view_dependent_s"]
            self._viewed.emit(extractor, lines, cost)

        self._viewing = threading.Thread(target=work, name="fcvr-line-view", daemon=True)
        self._viewing.start()

    def _on_viewed(self, extractor: LineExtractor, polydata, cost: tuple[str, float]) -> None:
        self._viewing = None
        if self._view_closed():
            return
        if extractor is self._extractor:
            self.view_seconds[cost[0]] = cost[1]
        if extractor is self._extractor and self.handle is not None and self.kinds():
            # while the mouse drags, the interactor's next frame shows them
            self._show(polydata, render=not self._moving)
        if self._pending is not None and extractor is self._extractor:
            self._view()

    # -- the view-independent stage on a worker thread -----------------------------------
    def _build(self) -> None:
        if self._building is not None:
            return  # _on_built starts the next build if the isovalue moved on meanwhile
        extractor = LineExtractor(self.volume, self.scene.focus.iso)

        def work() -> None:
            warm_up()  # the per-view kernels then never compile on the GUI thread
            extractor.surface  # noqa: B018 (the property builds and caches the stage)
            self._built.emit(extractor)

        self._building = threading.Thread(target=work, name="fcvr-line-surface", daemon=True)
        self._building.start()

    def _on_built(self, extractor: LineExtractor) -> None:
        self._building = None
        if self._view_closed():
            return
        self._extractor = extractor
        self._pending = None  # asked of the previous surface
        self.view_seconds = {}  # another surface: its modes' costs are measured anew
        self.refresh(moving=self._moving)

    def _view_closed(self) -> bool:
        """The view was closed while a worker ran (its result arrives as a queued signal after
        :meth:`close` has joined the worker): nothing is left to draw on."""
        return self.view.render_window is None

    # -- camera and scene events ------------------------------------------------------------
    def _show(self, polydata, render: bool) -> None:
        if polydata is None and self.current is None:
            return  # nothing drawn, nothing to clear
        if polydata is not None:
            # cut by the clip and the focus region as the volume is (a lens where the view is)
            w, h = self.view.render_window.GetSize()
            polydata = cut_scene_lines(
                polydata, self.volume, self.view.renderer.GetActiveCamera(), self.scene.clip,
                self.scene.region, w / max(h, 1),
            )
        self.current = polydata
        self.handle.set_lines(polydata, render=render)

    def _scene_changed(self, path: str) -> None:
        if path in _WHOLE_SECTIONS or path.startswith(_LINE_INPUTS):
            # The renderer's own frame for this change follows, and so does its move of the
            # view's camera when the scene's camera changed: extract for the scene's camera then.
            moved = path in ("", "camera") or path.startswith("camera.")
            self.refresh(render=False, camera=self.scene.camera if moved else None)

    def _on_start(self, *_) -> None:
        self._moving = True

    def _on_move(self, *_) -> None:
        if self._moving and self.kinds() and not self._timer.isActive():
            self._timer.start()

    def _refresh_moving(self) -> None:
        # no frame of its own: the interactor draws one at the next mouse move, and the frame
        # after the button is released shows the full-mode lines (a frame costs far more here)
        if self._moving:
            self.refresh(moving=True, render=False)

    def _on_end(self, *_) -> None:
        self._moving = False
        self._timer.stop()
        if self.kinds():
            self.refresh()


def _snapshot(camera):
    """The view of ``camera`` as a value the view worker can read while the GUI thread moves
    the camera: a ``vtkCamera`` as a :class:`~fcvr_vtk.camera.ViewGeometry`, a scene camera as a
    :class:`~fcvr_vtk.camera.Camera` (framed on the volume by the extractor)."""
    if hasattr(camera, "GetPosition"):
        return from_vtk_camera(camera)
    return Camera.of(camera)

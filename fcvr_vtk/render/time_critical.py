"""Time-critical sampling in a render window: :class:`TimeCriticalKeeper`.

The keeper applies a :class:`fcvr_vtk.sampling.TimeCriticalController` to one
:class:`~fcvr_vtk.render.mapper.FocusContextVolume`: at the window's ``StartEvent`` it asks the
controller for the frame's rate and resolution (the controller's cost falls inside the frame)
and sets them — the rate as the shader's per-ray step (a uniform, no rebuild), the resolution
as the mapper's ``ImageSampleDistance`` (VTK renders the volume into a smaller framebuffer and
scales it up); at the ``EndEvent`` it waits for the GPU to finish the frame
(``vtkRenderWindow.WaitForCompletion``, the thesis's glFinish: without it only the time to
queue the commands would be measured) and hands the frame time to the controller.

It holds the target while :attr:`interacting` is set (the app sets it from mouse and wheel
events) or, with ``time_critical.still``, always; :meth:`stop_interaction` puts full quality
back at once so that the next frame is a full-quality still frame.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from ..sampling import ControllerLimits, Decision, FrameLoop, TimeCriticalController
from .mapper import FocusContextVolume

__all__ = ["TimeCriticalKeeper", "FrameReport"]

FrameReport = tuple[float, Decision]  # (seconds, the decision the frame was rendered with)


class TimeCriticalKeeper:
    """Holds ``scene.time_critical.target_fps`` for ``focus_context`` drawn in ``window``.

    ``clock`` (seconds) and ``finish`` (called at the end of a frame before the clock is read;
    default: the window's ``WaitForCompletion``) can be replaced for tests. ``on_frame``
    callbacks get a :data:`FrameReport` after every timed frame (the app's readout).
    """

    def __init__(
        self,
        focus_context: FocusContextVolume,
        window,
        clock: Callable[[], float] = time.perf_counter,
        finish: Callable[[], None] | None = None,
    ) -> None:
        self.focus_context = focus_context
        self.window = window
        self.finish = finish if finish is not None else window.WaitForCompletion
        self.controller = TimeCriticalController(self.limits())
        self.loop = FrameLoop(self.controller, clock)
        self.interacting = False
        self.last: FrameReport | None = None
        self.on_frame: list[Callable[[FrameReport], None]] = []
        self._applied = Decision(self.controller.limits.max_rate, 1.0)
        focus_context.step_control = True
        self.paused = False  # extra passes of one frame (layers, diagnostics) are not frames
        self._tags = [
            window.AddObserver("StartEvent", self._begin, 1.0),
            window.AddObserver("EndEvent", self._end, -1.0),
        ]

    def limits(self) -> ControllerLimits:
        """The controller's bounds from the scene: the finest rate is ``sampling.step``'s."""
        scene = self.focus_context.scene
        tc, step = scene.time_critical, scene.sampling.step
        return ControllerLimits(
            target_fps=tc.target_fps,
            min_rate=1.0 / max(tc.coarsest_step, step),
            max_rate=1.0 / step,
            min_resolution=tc.min_resolution,
            gain=tc.gain,
        )

    @property
    def holding(self) -> bool:
        """The coming frames are time-critical."""
        tc = self.focus_context.scene.time_critical
        return (self.interacting and tc.interactive) or tc.still

    def start_interaction(self) -> None:
        self.interacting = True
        self.loop.forget()  # the last still frame's time says nothing of the interactive ones

    def stop_interaction(self) -> None:
        """Full quality for the next frame (unless ``time_critical.still`` holds every frame)."""
        self.interacting = False
        self.loop.forget()
        if not self.holding:
            self._apply(Decision(self.controller.limits.max_rate, 1.0))

    @property
    def applied(self) -> Decision:
        """The rate and resolution the last frame was rendered with."""
        return self._applied

    def _apply(self, d: Decision) -> None:
        fcv = self.focus_context
        step = fcv.scene.sampling.step
        scale = max(1.0, (1.0 / d.rate) / step)
        if not math.isclose(fcv.step_scale, scale, rel_tol=1e-9):
            fcv.step_scale = scale
        distance = d.image_sample_distance
        if not math.isclose(fcv.mapper.GetImageSampleDistance(), distance, rel_tol=1e-6):
            fcv.mapper.SetImageSampleDistance(distance)
        self._applied = d

    def _begin(self, *_) -> None:
        if self.paused:
            return
        if not self.holding:
            self.loop.forget()
            return
        limits = self.limits()
        if limits != self.controller.limits:
            self.controller.limits = limits
            self.controller.decision = self.controller.clamp(self.controller.decision)
        self._apply(self.loop.begin())

    def _end(self, *_) -> None:
        if self.paused or not self.holding:
            return
        self.finish()
        seconds = self.loop.end()
        if seconds is None:
            return
        self.last = (seconds, self._applied)
        for callback in list(self.on_frame):
            callback(self.last)

    def close(self) -> None:
        for tag in self._tags:
            self.window.RemoveObserver(tag)
        self._apply(Decision(self.controller.limits.max_rate, 1.0))
        self.focus_context.step_control = False

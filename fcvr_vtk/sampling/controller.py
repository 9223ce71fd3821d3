"""Time-critical sampling (thesis §4.2): the next frame's sampling rate from the last frame time.

The controller implements Eq 4.1, ``S_n = S_{n-1} · f_{n-1} / f_target``, with three additions
that make it hold a target on a real machine:

- *damping*: the correction is applied in log space with a gain ``g`` in (0, 1],
  ``S_n = S_{n-1} · (f_{n-1} / f_target)^g``, so a noisy frame time or a fixed per-frame cost
  (which makes the true response flatter than Eq 4.1 assumes) does not make it oscillate; frame
  times within a dead band of the target change nothing;
- *bounds*: the rate stays in ``[min_rate, max_rate]``;
- *image resolution as the third level* (§4.2.2, Bruckner's scheme): only once the rate sits at
  its minimum is the image resolution lowered, one level at a time; when time is spare a finer
  level comes back as soon as the measured frame rate says it fits at the minimum rate (each
  level has half the pixels of the one before), and only the time left over at a reduced level
  goes to the rate. The levels are discrete because VTK rebuilds the volume shader whenever the
  image sample distance changes (≈ 0.3 s on llvmpipe): a continuous resolution would rebuild
  every frame.

Rates are in samples per voxel (the inverse of :attr:`fcvr_vtk.scene.Sampling.step`);
``resolution`` is the fraction of the full image size per axis (1 is full; VTK's
``ImageSampleDistance`` is its inverse). Nothing here touches VTK: :class:`FrameLoop` measures
with an injectable clock, so the controller is tested on a fake clock and a cost model.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

__all__ = [
    "Decision", "ControllerLimits", "TimeCriticalController", "FrameLoop", "resolution_levels"
]


@dataclasses.dataclass(frozen=True)
class Decision:
    """What the next frame renders with: ``rate`` in samples per voxel, ``resolution`` in (0, 1]."""

    rate: float
    resolution: float

    @property
    def step(self) -> float:
        """The ray step in voxels."""
        return 1.0 / self.rate

    @property
    def image_sample_distance(self) -> float:
        """VTK's ``ImageSampleDistance`` for :attr:`resolution`."""
        return 1.0 / self.resolution


@dataclasses.dataclass(frozen=True)
class ControllerLimits:
    """Bounds and tuning of :class:`TimeCriticalController` (see the module docstring)."""

    target_fps: float = 10.0
    min_rate: float = 1.0 / 8.0
    max_rate: float = 2.0
    min_resolution: float = 0.25
    gain: float = 0.7
    dead_band: float = 0.05

    def __post_init__(self) -> None:
        if not (self.target_fps > 0 and math.isfinite(self.target_fps)):
            raise ValueError(f"target_fps must be a positive number, got {self.target_fps}")
        if not 0 < self.min_rate <= self.max_rate:
            raise ValueError(f"need 0 < min_rate <= max_rate, got {self.min_rate}, {self.max_rate}")
        if not 0 < self.min_resolution <= 1:
            raise ValueError(f"min_resolution must be in (0, 1], got {self.min_resolution}")
        if not 0 < self.gain <= 1:
            raise ValueError(f"gain must be in (0, 1], got {self.gain}")
        if not 0 <= self.dead_band < 1:
            raise ValueError(f"dead_band must be in [0, 1), got {self.dead_band}")


def resolution_levels(min_resolution: float) -> tuple[float, ...]:
    """1, 1/√2, 1/2, ... (half the pixels per level) down to ``min_resolution``, which ends it."""
    levels = [1.0]
    while levels[-1] / math.sqrt(2.0) > min_resolution * (1 + 1e-9):
        levels.append(levels[-1] / math.sqrt(2.0))
    if levels[-1] > min_resolution * (1 + 1e-9):
        levels.append(min_resolution)
    return tuple(levels)


class TimeCriticalController:
    """Eq 4.1 with damping, bounds and the resolution fallback.

    ``decision`` is what the next frame should use; :meth:`update` takes the seconds the last
    frame took (GPU work finished, the controller's own cost included: see :class:`FrameLoop`).
    """

    def __init__(self, limits: ControllerLimits, start: Decision | None = None) -> None:
        self.levels: tuple[float, ...] = ()
        self.limits = limits
        self.decision = self.clamp(start or Decision(limits.max_rate, 1.0))

    @property
    def limits(self) -> ControllerLimits:
        return self._limits

    @limits.setter
    def limits(self, limits: ControllerLimits) -> None:
        self._limits = limits
        self.levels = resolution_levels(limits.min_resolution)

    def clamp(self, d: Decision) -> Decision:
        """``d`` within the bounds, its resolution on the nearest level."""
        lim = self.limits
        rate = min(max(d.rate, lim.min_rate), lim.max_rate)
        level = min(self.levels, key=lambda r: abs(math.log(r / max(d.resolution, 1e-9))))
        return Decision(rate, level)

    def update(self, frame_seconds: float) -> Decision:
        """The decision for the next frame after one that took ``frame_seconds``."""
        lim = self.limits
        if not (frame_seconds > 0 and math.isfinite(frame_seconds)):
            return self.decision  # no usable measurement: keep going as before
        ratio = (1.0 / frame_seconds) / lim.target_fps  # f_{n-1} / f_target
        if abs(math.log(ratio)) <= math.log1p(lim.dead_band):
            return self.decision
        factor = ratio**lim.gain
        rate, resolution = self.decision.rate, self.decision.resolution
        level = self.levels.index(resolution)
        at_min_rate = rate <= lim.min_rate * (1 + 1e-9)
        if ratio < 1.0:
            if not at_min_rate:
                rate = max(rate * factor, lim.min_rate)
            elif level + 1 < len(self.levels):
                resolution = self.levels[level + 1]  # at the minimum rate: fewer pixels
        elif level > 0:
            # a finer level costs (finer / current)^2 times as much, at the minimum rate
            finer = self.levels[level - 1]
            cost = (finer / resolution) ** 2 * (lim.min_rate / rate)
            if ratio >= cost * (1 + lim.dead_band):
                resolution, rate = finer, lim.min_rate
            else:
                rate *= factor
        else:
            rate *= factor
        self.decision = self.clamp(Decision(rate, resolution))
        return self.decision


class FrameLoop:
    """Times frames for a :class:`TimeCriticalController` on ``clock`` (seconds).

    Call :meth:`begin` before a frame (it asks the controller, whose cost therefore falls inside
    the measured frame) and :meth:`end` once the frame's GPU work has finished. The measured
    frame runs from one :meth:`begin` to its :meth:`end`.
    """

    def __init__(
        self, controller: TimeCriticalController, clock: Callable[[], float] = time.perf_counter
    ) -> None:
        self.controller = controller
        self.clock = clock
        self.last_seconds: float | None = None
        self._started: float | None = None

    def begin(self) -> Decision:
        """Start timing a frame; the decision to render it with."""
        self._started = self.clock()
        if self.last_seconds is not None:
            self.controller.update(self.last_seconds)
            self.last_seconds = None
        return self.controller.decision

    def end(self) -> float | None:
        """Stop timing; the frame's seconds (None without a :meth:`begin`)."""
        if self._started is None:
            return None
        self.last_seconds = self.clock() - self._started
        self._started = None
        return self.last_seconds

    def forget(self) -> None:
        """Drop an unfinished or finished measurement (e.g. a frame that was not interactive)."""
        self._started = None
        self.last_seconds = None

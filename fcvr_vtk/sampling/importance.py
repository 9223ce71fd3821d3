"""The importance map of image-space adaptive sampling (thesis §4.3.1) and when to reset it.

A pixel is important for the next frame when its final alpha in this frame exceeded the
threshold (focus-surface pixels are opaque, so the focus region always is). The binary map is
dilated so that content moving into a pixel between two frames still finds it important:
by a k × k box (§4.3.1.4), or — beyond the thesis (its §6.2.1) — by a footprint adapted to the
camera motion (:func:`dilate_motion`): nothing while zooming out (the picture shrinks into
the pixels that were important), stretched along the image motion while rotating or panning.

Reset rules (:class:`ImportanceMap`): the map is dropped, and the next frame is rendered with
every pixel important, when the image size changes, when anything that changes what a ray
accumulates changes (transfer functions, focus isovalue, opacity, any other scene value than
the camera — the caller passes them as ``look``), and when the camera jumps: some corner of the
volume's box moves by more than :data:`JUMP_FRACTION` of the image size between two frames.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable

import numpy as np

__all__ = [
    "JUMP_FRACTION",
    "important_pixels",
    "dilate",
    "dilate_footprint",
    "box_footprint",
    "motion_segments",
    "dilate_offsets",
    "dilate_motion",
    "ImportanceMap",
]

#: a camera change that moves a box corner by more than this fraction of the image is a jump
JUMP_FRACTION = 0.25


def important_pixels(alpha: np.ndarray, threshold: float) -> np.ndarray:
    """Pixels whose final alpha (in [0, 1]) exceeds ``threshold`` (bool, same shape)."""
    return np.asarray(alpha) > threshold


def box_footprint(k: int) -> np.ndarray:
    """The k × k box (k odd); k = 0 is the single pixel (no dilation)."""
    if k < 0 or (k and k % 2 == 0):
        raise ValueError(f"a dilation filter is 0 or odd, got {k}")
    return np.ones((max(k, 1), max(k, 1)), bool)


def _shift_or(out: np.ndarray, mask: np.ndarray, dy: int, dx: int) -> None:
    """out |= mask shifted by (dy, dx) pixels (rows down, columns right), no wrap-around."""
    h, w = mask.shape
    if abs(dy) >= h or abs(dx) >= w:
        return
    src = mask[max(0, -dy) : h - max(0, dy), max(0, -dx) : w - max(0, dx)]
    out[max(0, dy) : h - max(0, -dy), max(0, dx) : w - max(0, -dx)] |= src


def dilate_footprint(mask: np.ndarray, footprint: np.ndarray) -> np.ndarray:
    """Binary dilation of ``mask`` by ``footprint`` (odd sizes, centred), as
    ``skimage.morphology.dilation`` computes it."""
    mask = np.asarray(mask, bool)
    fh, fw = footprint.shape
    if fh % 2 == 0 or fw % 2 == 0:
        raise ValueError(f"a footprint has odd sizes, got {footprint.shape}")
    rows, cols = np.nonzero(footprint)
    return dilate_offsets(mask, np.stack([rows - fh // 2, cols - fw // 2], axis=1))


def dilate(mask: np.ndarray, k: int) -> np.ndarray:
    """Dilation by the k × k box, separably (a row pass, then a column pass); k = 0: a copy."""
    box_footprint(k)  # validates k
    mask = np.asarray(mask, bool)
    if k <= 1:
        return mask.copy()
    rows = dilate_footprint(mask, np.ones((1, k), bool))
    return dilate_footprint(rows, np.ones((k, 1), bool))


def _segment(vector: np.ndarray, both_ways: bool) -> np.ndarray:
    """Integer (dy, dx) offsets along ``vector`` (x, y): from 0 (or -vector) to +vector."""
    n = int(np.ceil(np.abs(vector).max()))
    if n == 0:
        return np.zeros((1, 2), int)
    ts = np.linspace(-1.0 if both_ways else 0.0, 1.0, (2 * n if both_ways else n) + 1)
    offsets = np.rint(ts[:, None] * np.asarray(vector)[None, ::-1]).astype(int)
    return np.unique(offsets, axis=0)


def motion_segments(before: np.ndarray, after: np.ndarray) -> list[np.ndarray] | None:
    """How a camera change moves the picture, from the projected box corners ``before`` and
    ``after`` ((N, 2) pixels, x right, y down): None when zooming out (every corner closer to
    a projected centre that barely moves), else the offset lists (``(dy, dx)`` rows) of two
    segments — the mean motion of the corners (panning; one way) and the largest remaining
    corner motion (rotation about the centre; both ways). Dilating by each in turn sweeps the
    box filter along the motion (a Minkowski sum)."""
    before = np.asarray(before, float)
    after = np.asarray(after, float)
    translation = after.mean(0) - before.mean(0)
    spread_b = np.linalg.norm(before - before.mean(0), axis=1)
    spread_a = np.linalg.norm(after - after.mean(0), axis=1)
    if (
        np.linalg.norm(translation) <= 0.5
        and np.all(spread_a <= spread_b + 0.5)
        and np.any(spread_a < spread_b - 0.5)
    ):
        return None
    residual = (after - before) - translation
    turn = residual[np.argmax(np.linalg.norm(residual, axis=1))]
    return [_segment(translation, False), _segment(turn, True)]


def dilate_offsets(mask: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """The union of ``mask`` shifted by each ``(dy, dx)`` row of ``offsets``."""
    out = np.zeros_like(mask, dtype=bool)
    for dy, dx in offsets:
        _shift_or(out, mask, int(dy), int(dx))
    return out


def dilate_motion(
    mask: np.ndarray, before: np.ndarray, after: np.ndarray, k: int
) -> np.ndarray:
    """Motion-adapted dilation (see :func:`motion_segments`): none while zooming out, else the
    k × k box swept along the motion."""
    segments = motion_segments(before, after)
    if segments is None:
        return np.asarray(mask, bool).copy()
    out = dilate(mask, k)
    for offsets in segments:
        out = dilate_offsets(out, offsets)
    return out


@dataclasses.dataclass
class _Frame:
    size: tuple[int, int]
    look: Hashable
    corners: np.ndarray
    important: np.ndarray


class ImportanceMap:
    """The importance map carried from one frame to the next, with the reset rules above.

    Call :meth:`for_frame` before a frame (it returns the map to sample, uint8 (H, W), 1 for
    important, row 0 at the top, or None: every pixel important) and :meth:`observe` after it.
    ``last_reset`` says why the last :meth:`for_frame` had no map ("" when it had one).
    """

    def __init__(self, threshold: float = 0.05, dilation: int = 5, motion: bool = True) -> None:
        box_footprint(dilation)
        self.threshold = threshold
        self.dilation = dilation
        self.motion = motion
        self._last: _Frame | None = None
        self.last_reset = "first frame"

    def reset(self) -> None:
        self._last = None

    def for_frame(
        self, size: tuple[int, int], look: Hashable, corners: np.ndarray
    ) -> np.ndarray | None:
        """The map for a frame of ``size`` (width, height) whose non-camera scene state is
        ``look`` and whose volume box corners project to ``corners`` ((8, 2) pixels)."""
        last = self._last
        reason = ""
        if last is None:
            reason = "first frame"
        elif last.size != tuple(size):
            reason = "resize"
        elif last.look != look:
            reason = "scene change"
        else:
            moved = np.linalg.norm(np.asarray(corners) - last.corners, axis=1).max()
            if not np.isfinite(moved) or moved > JUMP_FRACTION * max(size):
                reason = "camera jump"
        self.last_reset = reason
        if reason:
            return None
        assert last is not None
        if self.motion:
            important = dilate_motion(last.important, last.corners, corners, self.dilation)
        else:
            important = dilate(last.important, self.dilation)
        return important.astype(np.uint8)

    def observe(
        self, alpha: np.ndarray, size: tuple[int, int], look: Hashable, corners: np.ndarray
    ) -> None:
        """Remember the frame just rendered: its final alpha (H, W) in [0, 1], row 0 on top."""
        self._last = _Frame(
            tuple(size), look, np.asarray(corners, float), important_pixels(alpha, self.threshold)
        )

"""Edits of a context transfer function as the window's editor makes them: pure functions from
point tuples to new point tuples (the :class:`~fcvr_vtk.scene.Context` stores tuples and
validates them on assignment).

Points are ``(value, y...)`` sorted by value: opacity points ``(value, alpha)``, colour points
``(value, r, g, b)``. A moved point stays between its neighbours (the order never changes under
the mouse), values stay finite, every ``y`` stays in [0, 1], and a function keeps at least
:data:`MIN_POINTS` points (VTK draws nothing sensible from fewer).

The preset shift (as 3D Slicer's volume rendering module has it) moves every point of a
transfer function by one offset in data units: a CT bone preset slides onto a contrast-enhanced
scan's brighter vessels, an MR preset onto another scanner's intensities.
"""

from __future__ import annotations

import bisect

import numpy as np

__all__ = ["MIN_POINTS", "shift_points", "insert_point", "move_point", "remove_point", "value_at", "nearest_point"]

MIN_POINTS = 2

Points = tuple[tuple[float, ...], ...]


def shift_points(points: Points, offset: float) -> Points:
    """Every point moved by ``offset`` data units."""
    return tuple((float(p[0]) + offset, *p[1:]) for p in points)


def value_at(points: Points, value: float) -> tuple[float, ...]:
    """The function's ``y`` components at ``value``: linear between points, the end values
    outside them (VTK's clamping)."""
    xs = np.array([p[0] for p in points], float)
    ys = np.array([p[1:] for p in points], float)
    return tuple(float(np.interp(value, xs, ys[:, j])) for j in range(ys.shape[1]))


def insert_point(points: Points, value: float, y: tuple[float, ...] | None = None) -> tuple[Points, int]:
    """``points`` with a new point at ``value`` (``y`` default: the function's value there, so
    adding a point changes nothing until it is moved); returns the points and the new index.
    A point exactly at an existing value goes after it."""
    if y is None:
        y = value_at(points, value)
    index = bisect.bisect_right([p[0] for p in points], value)
    new = (float(value), *(_unit(c) for c in y))
    return tuple(points[:index]) + (new,) + tuple(points[index:]), index


def move_point(points: Points, index: int, value: float, y: tuple[float, ...] | None = None) -> Points:
    """Point ``index`` moved to ``value`` (clamped between its neighbours) with components
    ``y`` (clamped to [0, 1]; None keeps them)."""
    lo = points[index - 1][0] if index > 0 else -np.inf
    hi = points[index + 1][0] if index + 1 < len(points) else np.inf
    value = float(min(max(value, lo), hi))
    ys = points[index][1:] if y is None else tuple(_unit(c) for c in y)
    return tuple(points[:index]) + ((value, *ys),) + tuple(points[index + 1 :])


def remove_point(points: Points, index: int) -> Points:
    """``points`` without point ``index``; unchanged when only :data:`MIN_POINTS` are left."""
    if len(points) <= MIN_POINTS:
        return tuple(points)
    return tuple(points[:index]) + tuple(points[index + 1 :])


def nearest_point(xy: np.ndarray, target: tuple[float, float], radius: float) -> int | None:
    """The index of the row of ``xy`` ((n, 2), e.g. screen positions of the points) nearest to
    ``target`` within ``radius``, or None."""
    if len(xy) == 0:
        return None
    d = np.hypot(xy[:, 0] - target[0], xy[:, 1] - target[1])
    i = int(np.argmin(d))
    return i if d[i] <= radius else None


def _unit(c: float) -> float:
    return float(min(max(c, 0.0), 1.0))

"""The grid geometry a file header gives (spacing, origin, direction), checked before a voxel is
read: what cannot place the voxels in patient space is refused with the header field named;
what describes a valid grid in another way is rewritten exactly.

- non-finite spacing, origin or direction, a zero spacing, a zero direction column: refused;
- a negative spacing is a mirrored axis: its direction column is negated and the spacing made
  positive (every voxel keeps its world position);
- a direction column that is not of unit length (VTK image data may scale its directions): its
  length moves into the spacing;
- axes that are not perpendicular (a sheared grid, e.g. gantry tilt): returned as they are, for
  the reader to resample (:func:`fcvr_vtk.io.regular_grid.place_affine`); axes that are (nearly)
  parallel place nothing and are refused.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import VolumeLoadError

__all__ = ["GEOMETRY_FIELDS", "checked_geometry"]

#: format -> the header fields that hold (spacing, origin, direction), named in messages
GEOMETRY_FIELDS = {
    "NIfTI": ("pixdim", "qoffset/srow", "qform/sform"),
    "NRRD": ("space directions/spacings", "space origin", "space directions"),
    "MetaImage": ("ElementSpacing", "Offset", "TransformMatrix"),
    "VTK XML image": ("Spacing", "Origin", "Direction"),
}

_AXES = "ijk"


def _shown(values: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:g}" for v in values.ravel()) + ")"


def checked_geometry(
    path: str | Path,
    spacing: Sequence[float],
    origin: Sequence[float],
    direction: Sequence[float] | np.ndarray,
    kind: str = "",
) -> tuple[tuple[float, ...], tuple[float, ...], np.ndarray]:
    """``(spacing, origin, direction)`` of a valid grid describing the same voxel positions, or
    :class:`VolumeLoadError` naming the bad header field of format ``kind`` (a key of
    :data:`GEOMETRY_FIELDS`). ``direction`` is 3x3 (or its 9 values, row-major); its columns are
    the directions of the i, j, k axes; the returned one has unit columns, perpendicular or
    not."""
    names = GEOMETRY_FIELDS.get(kind, ("spacing", "origin", "direction"))
    s = np.asarray(spacing, float).reshape(3)
    o = np.asarray(origin, float).reshape(3)
    d = np.asarray(direction, float).reshape(3, 3)
    for values, name, what in ((s, names[0], "voxel spacing"), (o, names[1], "origin")):
        if not np.all(np.isfinite(values)):
            raise VolumeLoadError(path, f"invalid geometry: the {what} ({name}) is {_shown(values)}")
    if not np.all(np.isfinite(d)):
        raise VolumeLoadError(
            path, f"invalid geometry: the direction matrix ({names[2]}) is {_shown(d)}"
        )
    if np.any(s == 0):
        axes = ", ".join(_AXES[i] for i in np.flatnonzero(s == 0))
        raise VolumeLoadError(
            path, f"invalid geometry: the voxel spacing ({names[0]}) is 0 along {axes}: {_shown(s)}"
        )
    lengths = np.linalg.norm(d, axis=0)
    if np.any(lengths < 1e-9):
        axes = ", ".join(_AXES[i] for i in np.flatnonzero(lengths < 1e-9))
        raise VolumeLoadError(
            path,
            f"invalid geometry: the direction matrix ({names[2]}) gives axis {axes} no direction: "
            f"{_shown(d)}",
        )
    d = d * (np.sign(s) / lengths) + 0.0  # a negative spacing mirrors its axis (+ 0.0: no -0)
    s = np.abs(s) * lengths
    if abs(np.linalg.det(d)) < 1e-6:
        raise VolumeLoadError(
            path,
            f"invalid geometry: the direction matrix ({names[2]}) has parallel axes: {_shown(d)}",
        )
    return tuple(float(v) for v in s), tuple(float(v) for v in o), d

"""Sheared and unevenly spaced grids, measured and resampled onto a regular grid in patient space.

A grid here is a stack of parallel slices: slice ``k`` has voxel (0, 0) at ``positions[k]`` and
its voxel (i, j) at ``positions[k] + in_plane @ (i, j)``. A DICOM series is one (every slice has
its own ImagePositionPatient), and so is any affine grid (``positions[k] = origin + k * axis``),
e.g. a NIfTI sform. A :class:`~fcvr_vtk.Volume` holds only an orthonormal direction and one
spacing per axis, so two things cannot be represented and are resampled by default, like 3D
Slicer's acquisition-geometry regularisation:

* **shear** — the slices do not advance along their normal (a tilted CT gantry, a sheared sform):
  some slice lies more than :data:`SHEAR_TOLERANCE` of a pixel across the normal from where the
  first slice's normal puts it, or the in-plane axes are not perpendicular by as much;
* **uneven spacing** — an even grid with the mean gap would put some slice more than
  :data:`UNEVEN_TOLERANCE` of that gap away from its true position (a missing slice, gaps that
  vary from 1 to 7 mm).

The regular grid keeps the first in-plane axis and the in-plane spacing, is perpendicular to the
slices, and spaces its slices by the median gap between the true positions; its box holds every
source voxel. Each output slice lies in the plane of one (fractional) source slice position, so it
is the linear blend of the two source slices around it, resampled in 2-D (bilinear): trilinear
interpolation in the source's own index space. Output voxels outside the source hold the data
minimum (recorded as ``fill``).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
import SimpleITK as sitk

from .budget import check_budget
from .checks import slice_spacing_warning

__all__ = [
    "SHEAR_TOLERANCE", "UNEVEN_TOLERANCE", "SliceGrid", "GridShape", "RegularGrid", "measure", "place",
    "place_affine", "kept_grid_record",
]

#: shear is resampled when it displaces a voxel by more than this share of the finest in-plane pixel
SHEAR_TOLERANCE = 0.1

#: uneven slices are resampled when an even grid would misplace a slice by more than this share of a gap
UNEVEN_TOLERANCE = 0.1

#: slack, in voxels, when counting how many output voxels the box holds (positions are rounded)
_SLACK = 1e-3


@dataclasses.dataclass(frozen=True)
class SliceGrid:
    """Where a stack of ``n`` parallel slices lies: ``positions`` (n, 3), world (LPS, mm) of each
    slice's voxel (0, 0), in slice order; ``in_plane`` (3, 2), the world step of one voxel along
    i and along j; ``size`` (ni, nj), voxels per slice."""

    positions: np.ndarray
    in_plane: np.ndarray
    size: tuple[int, int]

    @classmethod
    def affine(cls, matrix: np.ndarray, origin, size: tuple[int, int, int]) -> SliceGrid:
        """The grid ``world = origin + matrix @ (i, j, k)`` of ``size`` (ni, nj, nk) voxels."""
        matrix = np.asarray(matrix, float)
        k = np.arange(size[2])[:, None]
        return cls(np.asarray(origin, float) + k * matrix[:, 2], matrix[:, :2], (size[0], size[1]))

    @classmethod
    def usable_affine(cls, matrix: np.ndarray, origin, size: tuple[int, int, int]) -> SliceGrid | None:
        """:meth:`affine`, or None when ``matrix`` is not finite or (nearly) singular: not a grid
        at all, which :class:`~fcvr_vtk.Volume` refuses with its own reason."""
        matrix = np.asarray(matrix, float)
        if not np.isfinite(matrix).all() or not np.isfinite(origin).all() or np.linalg.cond(matrix) > 1e8:
            return None
        return cls.affine(matrix, origin, size)

    @property
    def frame(self) -> np.ndarray:
        """Orthonormal axes (columns) of the regular grid: the first in-plane axis, the in-plane
        perpendicular of the second, and the slice normal, pointing the way the slices advance
        (so the grid keeps the source's handedness)."""
        c1, c2 = self.in_plane.T
        q1 = c1 / np.linalg.norm(c1)
        q2 = c2 - (c2 @ q1) * q1
        q2 /= np.linalg.norm(q2)
        q3 = np.cross(q1, q2)
        if (self.positions[-1] - self.positions[0]) @ q3 < 0:
            q3 = -q3
        return np.column_stack([q1, q2, q3])

    @property
    def depths(self) -> np.ndarray:
        """Each slice's position along the slice normal (mm), increasing."""
        return self.positions @ self.frame[:, 2]

    @property
    def pixel(self) -> tuple[float, float]:
        """In-plane spacing (mm) along i and j."""
        return tuple(float(v) for v in np.linalg.norm(self.in_plane, axis=0))


@dataclasses.dataclass(frozen=True)
class GridShape:
    """What is irregular about a grid, in numbers (see the module docstring for the rules)."""

    shear_deg: float  # largest deviation from a right angle between slice advance / axes
    shear_mm: float  # largest displacement a voxel owes to the shear
    gaps: np.ndarray  # gaps between consecutive slices along the normal (mm)
    misplacement_mm: float  # largest distance of a slice from an even grid with the mean gap
    sheared: bool
    uneven: bool

    @property
    def spacing_variation(self) -> float:
        """(largest gap - smallest gap) / mean gap."""
        return float((self.gaps.max() - self.gaps.min()) / self.gaps.mean())

    def to_dict(self) -> dict[str, Any]:
        """What ``metadata["grid"]`` records of the measurement."""
        return {
            "shear_deg": round(self.shear_deg, 3),
            "spacing_variation": round(self.spacing_variation, 4),
        }


def measure(grid: SliceGrid) -> GridShape:
    """Shear and spacing of ``grid``: how far it is from a regular one."""
    q = grid.frame
    rel = grid.positions - grid.positions[0]
    depth = rel @ q[:, 2]
    lateral = rel @ q[:, :2]  # (n, 2): each slice's in-plane offset from the first slice's normal
    span = depth[-1]
    # the tilt: the least-squares slope of the lateral offset over depth
    slope = (lateral * depth[:, None]).sum(axis=0) / max(float(depth @ depth), 1e-30)
    tilt = math.degrees(math.atan(float(np.linalg.norm(slope))))
    c1, c2 = grid.in_plane.T
    cos12 = abs(float(c1 @ c2)) / (np.linalg.norm(c1) * np.linalg.norm(c2))
    skew = 90.0 - math.degrees(math.acos(min(1.0, cos12)))
    skew_mm = (grid.size[1] - 1) * abs(float(c2 @ q[:, 0]))  # how far the last row is pushed along i
    shear_mm = max(float(np.linalg.norm(lateral, axis=1).max()), skew_mm)
    gaps = np.diff(depth)
    mean = span / (len(depth) - 1)
    misplaced = float(np.abs(depth - mean * np.arange(len(depth))).max())
    return GridShape(
        shear_deg=max(tilt, skew),
        shear_mm=shear_mm,
        gaps=gaps,
        misplacement_mm=misplaced,
        sheared=shear_mm > SHEAR_TOLERANCE * min(grid.pixel),
        uneven=misplaced > UNEVEN_TOLERANCE * mean,
    )


@dataclasses.dataclass(frozen=True)
class RegularGrid:
    """Voxels ``array[k, j, i]`` with an orthonormal geometry, and what was done to get them
    (``metadata["grid"]``: shear, spacing variation, resampled or not and why)."""

    array: np.ndarray
    spacing: tuple[float, float, float]
    origin: tuple[float, float, float]
    direction: np.ndarray
    metadata: dict[str, Any]


def _output_box(grid: SliceGrid, spacing: np.ndarray) -> tuple[np.ndarray, tuple[int, int, int]]:
    """Origin (world) and size of the regular grid holding every source voxel."""
    q = grid.frame
    ni, nj = grid.size
    corners = np.array([[0, 0], [ni - 1, 0], [0, nj - 1], [ni - 1, nj - 1]], float)
    points = (grid.positions[:, None, :] + corners @ grid.in_plane.T).reshape(-1, 3) @ q
    lo, hi = points.min(axis=0), points.max(axis=0)
    depth = grid.depths
    lo[2], hi[2] = depth[0], depth[-1]
    size = np.floor((hi - lo) / spacing + _SLACK).astype(int) + 1
    return q @ lo, (int(size[0]), int(size[1]), int(size[2]))


def _resample(array: np.ndarray, grid: SliceGrid, *, budget: int, where: Path) -> RegularGrid:
    """Resample ``array[k, j, i]`` (slice k at ``grid.positions[k]``) onto the regular grid.

    The output keeps ``array``'s dtype (integers rounded); the memory budget is checked for the
    output before it is allocated.
    """
    q = grid.frame
    depth = grid.depths
    spacing = np.array([*grid.pixel, float(np.median(np.diff(depth)))])
    origin, size = _output_box(grid, spacing)
    check_budget(where, size, array.dtype.itemsize, budget)
    fill = float(np.nanmin(array)) if array.dtype.kind == "f" else float(array.min())
    out = np.empty((size[2], size[1], size[0]), array.dtype)
    to_source = np.linalg.pinv(grid.in_plane)  # (2, 3): in-plane world offset -> (i, j)
    step = to_source @ (q[:, :2] * spacing[:2])  # output (I, J) -> source (i, j)
    transform = sitk.AffineTransform(2)
    transform.SetMatrix(step.ravel().tolist())
    n = len(depth)
    for K in range(size[2]):
        d = depth[0] + K * spacing[2]
        kf = float(np.interp(d, depth, np.arange(n)))
        k0 = min(int(kf), n - 2)
        f = kf - k0
        blend = array[k0].astype(np.float32)
        if f > 0:
            blend = (1 - f) * blend + f * array[k0 + 1].astype(np.float32)
        here = grid.positions[k0] + f * (grid.positions[k0 + 1] - grid.positions[k0])
        transform.SetTranslation((to_source @ (origin + (d - depth[0]) * q[:, 2] - here)).tolist())
        plane = sitk.Resample(
            sitk.GetImageFromArray(blend), [size[0], size[1]], transform, sitk.sitkLinear,
            (0.0, 0.0), (1.0, 1.0), (1.0, 0.0, 0.0, 1.0), fill, sitk.sitkFloat32,
        )
        values = sitk.GetArrayViewFromImage(plane)
        if out.dtype.kind in "iu":
            info = np.iinfo(out.dtype)
            values = np.clip(np.rint(values), info.min, info.max)
        out[K] = values
    meta = {"resampled": True, "fill": fill, "source_dims": [*grid.size, n]}
    return RegularGrid(out, tuple(float(s) for s in spacing), tuple(float(o) for o in origin), q, meta)


def _raw(array: np.ndarray, grid: SliceGrid) -> RegularGrid:
    """The voxels as stored on the regular frame: first slice's origin, the mean gap (shear dropped)."""
    depth = grid.depths
    spacing = (*grid.pixel, float((depth[-1] - depth[0]) / (len(depth) - 1)))
    origin = tuple(float(v) for v in grid.positions[0])
    return RegularGrid(array, spacing, origin, grid.frame, {"resampled": False})


def place(
    array: np.ndarray,
    grid: SliceGrid,
    *,
    raw_grid: bool,
    budget: int,
    where: Path,
    messages: list[str],
    shear_source: str,
) -> RegularGrid:
    """``array`` on ``grid``, resampled onto a regular grid when it is sheared or unevenly
    spaced (unless ``raw_grid``); one message per irregularity goes to ``messages``.

    ``shear_source`` names what holds the shear, e.g. "the slices' ImagePositionPatient".
    """
    shape = measure(grid)
    resample = (shape.sheared or shape.uneven) and not raw_grid
    placed = _resample(array, grid, budget=budget, where=where) if resample else _raw(array, grid)
    if shape.sheared:
        fix = (
            f"resampled onto a regular grid in patient space (linear interpolation, "
            f"{' x '.join(f'{s:.4g}' for s in placed.spacing)} mm); raw_grid=True (--raw-grid) "
            "keeps the file's grid"
            if resample
            else f"kept the file's grid as asked (raw grid): the shear is dropped, which moves "
            f"voxels by up to {shape.shear_mm:.3g} mm"
        )
        messages.append(
            f"sheared grid: {shape.shear_deg:.3g}° shear in {shear_source} (voxels up to "
            f"{shape.shear_mm:.3g} mm off a regular grid); {fix}"
        )
    if len(shape.gaps) > 1:
        warning = slice_spacing_warning(shape.gaps, placed.spacing[2] if resample else None)
        if warning:
            messages.append(warning)
    reasons = [r for r, on in (("sheared", shape.sheared), ("uneven slice spacing", shape.uneven)) if on]
    placed.metadata.update(shape.to_dict())
    if reasons:
        placed.metadata["irregular"] = reasons
    return placed


def place_affine(
    array: np.ndarray,
    matrix: np.ndarray,
    origin,
    *,
    raw_grid: bool,
    budget: int,
    where: Path,
    messages: list[str],
    shear_source: str,
) -> RegularGrid | None:
    """``array`` (``array[k, j, i]``) on the affine grid ``world = origin + matrix @ (i, j, k)``
    (a file's voxel-to-world matrix) through :func:`place` when that grid is sheared; None when it
    is not (or the matrix is not usable at all, which the loader's checks refuse)."""
    nz, ny, nx = array.shape
    grid = SliceGrid.usable_affine(matrix, origin, (nx, ny, nz))
    if grid is None or not measure(grid).sheared:
        return None
    return place(
        array, grid, raw_grid=raw_grid, budget=budget, where=where, messages=messages,
        shear_source=shear_source,
    )


def kept_grid_record(array_shape: tuple[int, int, int], matrix: np.ndarray, origin) -> dict[str, Any]:
    """``{"grid": ...}`` for the metadata of a volume kept on its affine grid (what was measured,
    not resampled); ``{}`` when the matrix is not usable."""
    nz, ny, nx = array_shape
    grid = SliceGrid.usable_affine(matrix, origin, (nx, ny, nz))
    return {} if grid is None else {"grid": {"resampled": False, **measure(grid).to_dict()}}

"""The Volume model: a 3-D scalar field placed in patient space.

Coordinates follow ITK/SimpleITK and DICOM: world = LPS patient coordinates in millimetres,

    world = origin + direction @ (spacing * index)

with ``index = (i, j, k)`` running along the array's x, y, z axes. The voxel array is stored in
VTK's memory order, ``array[k, j, i]`` (z slowest), which is also what SimpleITK's
``GetArrayFromImage`` returns, so no copy is needed on the way from a reader to VTK.

**Mirrored grids.** A direction matrix with determinant −1 (NIfTI in FSL's radiological LAS
convention, an NRRD with one negative axis, many converted DICOMs) is a left-handed grid. VTK's
GPU ray caster draws such an image as almost nothing: the proxy box's triangles wind the other
way, back-face culling keeps the far faces and rays start at the far side. The rule, in one
place: :meth:`Volume.right_handed` gives the same voxels at the same patient positions on a
right-handed grid (the array reversed along one axis, the origin moved to that axis's other end,
that direction column negated), and everything that hands the grid to VTK or builds geometry from
it (:meth:`Volume.to_vtk`, hence the GPU upload and ``to_pyvista``; the line extractor's
isosurface) uses it. ``array``, ``origin`` and ``direction`` stay as given: they describe the file.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["Volume", "PatientIdentity"]

_IDENTITY_FIELDS = ("name", "patient_id", "birth_date", "accession_number")


@dataclasses.dataclass(frozen=True, repr=False)
class PatientIdentity:
    """Patient identifiers read from a file.

    They are kept apart from the volume's metadata so that nothing that logs, prints or writes
    metadata can leak them. ``repr`` and ``str`` are redacted; read the fields explicitly.

    Examples
    --------
    >>> PatientIdentity(name="Doe^Jane")
    PatientIdentity(<redacted: name>)
    """

    name: str = ""
    patient_id: str = ""
    birth_date: str = ""
    accession_number: str = ""

    def __repr__(self) -> str:
        present = [f for f in _IDENTITY_FIELDS if getattr(self, f)]
        return f"PatientIdentity(<redacted: {', '.join(present) or 'empty'}>)"

    __str__ = __repr__

    def is_empty(self) -> bool:
        return not any(getattr(self, f) for f in _IDENTITY_FIELDS)


def _as_vector(value: Sequence[float] | np.ndarray, name: str) -> tuple[float, float, float]:
    v = np.asarray(value, dtype=float).reshape(-1)
    if v.shape != (3,):
        raise ValueError(f"{name} must have 3 components, got {v.size}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v.tolist()}")
    return (float(v[0]), float(v[1]), float(v[2]))


class Volume:
    """A 3-D scalar volume with its geometry.

    Parameters
    ----------
    array : numpy.ndarray
        Voxels in VTK order ``array[k, j, i]`` (shape ``(nz, ny, nx)``).
    spacing : sequence of 3 floats
        Voxel size in mm along i, j, k. Must be positive.
    origin : sequence of 3 floats
        World (LPS) position of voxel (0, 0, 0) in mm.
    direction : 3x3 array-like
        Columns are the world directions of the i, j, k axes (orthonormal).
    modality : str
        DICOM modality ("CT", "MR", ...) or "" when unknown.
    metadata : dict
        Free, non-identifying information (window/level, series UID, warnings...).
    identity : PatientIdentity
        Patient identifiers; never logged or written.

    Examples
    --------
    >>> import numpy as np
    >>> v = Volume(np.zeros((20, 30, 40), np.int16), spacing=(0.5, 0.5, 2.0), modality="CT")
    >>> v.dimensions, float(v.bounds[1])
    ((40, 30, 20), 19.5)
    """

    def __init__(
        self,
        array: np.ndarray,
        spacing: Sequence[float] = (1.0, 1.0, 1.0),
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        direction: Sequence[Sequence[float]] | np.ndarray | None = None,
        modality: str = "",
        metadata: dict[str, Any] | None = None,
        identity: PatientIdentity | None = None,
    ) -> None:
        array = np.asarray(array)
        if array.ndim != 3:
            raise ValueError(f"a volume needs a 3-D array, got {array.ndim}-D shape {array.shape}")
        if min(array.shape) < 1:
            raise ValueError(f"a volume cannot be empty, got shape {array.shape}")
        if array.dtype.kind not in "iuf":
            raise ValueError(f"a volume holds real scalars, got dtype {array.dtype}")
        self.array = np.ascontiguousarray(array)
        self.spacing = _as_vector(spacing, "spacing")
        if min(self.spacing) <= 0:
            raise ValueError(f"spacing must be positive, got {list(self.spacing)}")
        self.origin = _as_vector(origin, "origin")
        d = np.eye(3) if direction is None else np.asarray(direction, dtype=float)
        if d.shape != (3, 3):
            d = d.reshape(3, 3)
        if not np.allclose(d.T @ d, np.eye(3), atol=1e-3):
            raise ValueError("direction must be an orthonormal 3x3 matrix")
        self.direction = d
        self.modality = modality
        self.metadata: dict[str, Any] = dict(metadata or {})
        self.identity = identity or PatientIdentity()
        self._range: tuple[float, float] | None = None
        self._nonfinite: int | None = None
        self._right_handed: Volume | None = None
        self._right_handed_lock = threading.Lock()  # the window meshes on a worker thread

    @classmethod
    def from_array(
        cls,
        array: np.ndarray,
        spacing: Sequence[float] = (1.0, 1.0, 1.0),
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        direction: Sequence[Sequence[float]] | np.ndarray | None = None,
        *,
        order: str = "zyx",
        **kwargs: Any,
    ) -> Volume:
        """Make a volume from a numpy array.

        ``order="zyx"`` (default) takes the array as ``array[k, j, i]`` (VTK/SimpleITK order);
        ``order="xyz"`` takes ``array[i, j, k]`` (the order ``numpy.mgrid`` and pyvista's
        ``point_data`` reshaped with ``order='F'`` give) and transposes it.

        Examples
        --------
        >>> import numpy as np
        >>> v = Volume.from_array(np.zeros((4, 5, 6), np.int16), spacing=(1, 1, 2.5))
        >>> v.dimensions
        (6, 5, 4)
        """
        if order == "xyz":
            array = np.asarray(array).transpose(2, 1, 0)
        elif order != "zyx":
            raise ValueError(f"order must be 'zyx' or 'xyz', got {order!r}")
        return cls(array, spacing=spacing, origin=origin, direction=direction, **kwargs)

    # -- geometry ---------------------------------------------------------------------------
    @property
    def dimensions(self) -> tuple[int, int, int]:
        """Number of voxels along i, j, k (VTK's ``GetDimensions``)."""
        nz, ny, nx = self.array.shape
        return (nx, ny, nz)

    @property
    def dtype(self) -> np.dtype:
        return self.array.dtype

    @property
    def nbytes(self) -> int:
        return int(self.array.nbytes)

    def index_to_world(self, ijk: np.ndarray) -> np.ndarray:
        """Map continuous indices ``(..., 3)`` in (i, j, k) order to world (LPS) mm."""
        ijk = np.asarray(ijk, dtype=float)
        return np.asarray(self.origin) + (ijk * np.asarray(self.spacing)) @ self.direction.T

    def world_to_index(self, xyz: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`index_to_world`."""
        xyz = np.asarray(xyz, dtype=float) - np.asarray(self.origin)
        return (xyz @ self.direction) / np.asarray(self.spacing)

    @property
    def corners(self) -> np.ndarray:
        """The 8 world-space corners of the sampled box, shape (8, 3)."""
        n = np.asarray(self.dimensions) - 1
        ijk = np.array([[a, b, c] for a in (0, n[0]) for b in (0, n[1]) for c in (0, n[2])], float)
        return self.index_to_world(ijk)

    @property
    def bounds(self) -> tuple[float, float, float, float, float, float]:
        """Axis-aligned world bounds (xmin, xmax, ymin, ymax, zmin, zmax) of the corners."""
        c = self.corners
        lo, hi = c.min(axis=0), c.max(axis=0)
        return (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])

    @property
    def center(self) -> np.ndarray:
        return self.corners.mean(axis=0)

    @property
    def mirrored(self) -> bool:
        """The grid is left-handed: the direction matrix has determinant −1."""
        return bool(np.linalg.det(self.direction) < 0)

    @property
    def mirror_axis(self) -> int | None:
        """The index axis (0 = i, 1 = j, 2 = k) :meth:`right_handed` reverses; None when the grid
        is right-handed. Of the three choices, the one whose reversal leaves the direction closest
        to the identity (largest trace); on a tie the slowest axis, the cheapest to reverse."""
        if not self.mirrored:
            return None
        diagonal = np.round(np.diag(self.direction), 6)
        return int(2 - np.argmin(diagonal[::-1]))

    def right_handed(self) -> Volume:
        """The same voxels at the same patient positions on a right-handed grid: ``self`` when
        the grid already is one, else (computed once, then kept) a volume whose array is reversed
        along :attr:`mirror_axis`, whose origin is that axis's last voxel and whose direction has
        that column negated. Every voxel's :meth:`index_to_world` position is unchanged.

        The reversed array is a copy: a mirrored volume holds its voxels twice once it has been
        rendered or its lines extracted.
        """
        axis = self.mirror_axis
        if axis is None:
            return self
        with self._right_handed_lock:  # one copy, also when two threads ask at once
            if self._right_handed is None:
                flip = np.ones(3)
                flip[axis] = -1.0
                last = np.zeros(3)
                last[axis] = self.dimensions[axis] - 1
                twin = Volume(
                    np.ascontiguousarray(np.flip(self.array, axis=2 - axis)),  # axes: k, j, i
                    spacing=self.spacing,
                    origin=self.index_to_world(last),
                    direction=self.direction * flip,
                    modality=self.modality,
                    metadata=self.metadata,
                )
                twin._range, twin._nonfinite = self._range, self._nonfinite
                self._right_handed = twin
        return self._right_handed

    # -- values -----------------------------------------------------------------------------
    @property
    def value_range(self) -> tuple[float, float]:
        """(min, max) of the finite voxels; (nan, nan) when none is finite."""
        if self._range is None:
            a = self.array
            if a.dtype.kind == "f":
                finite = a[np.isfinite(a)] if self.nonfinite_count else a
                self._range = (
                    (float(finite.min()), float(finite.max())) if finite.size else (np.nan, np.nan)
                )
            else:
                self._range = (float(a.min()), float(a.max()))
        return self._range

    @property
    def nonfinite_count(self) -> int:
        """Number of NaN or infinite voxels (always 0 for integer data)."""
        if self._nonfinite is None:
            a = self.array
            self._nonfinite = 0
            if a.dtype.kind == "f":
                # min and max see any NaN or Inf and are much cheaper than isfinite; when both are
                # finite they are the value range too
                lo, hi = float(a.min()), float(a.max())
                if np.isfinite(lo) and np.isfinite(hi):
                    self._range = (lo, hi)
                else:
                    self._nonfinite = int(a.size - np.count_nonzero(np.isfinite(a)))
        return self._nonfinite

    @property
    def nonfinite_fill(self) -> float:
        """The value :meth:`finite_array` puts in place of NaN/Inf: 1 % of the value range (at
        least 1) below the finite minimum, so that transfer functions see it as outside the data
        (0 when no voxel is finite)."""
        lo, hi = self.value_range
        return float(lo - max(0.01 * (hi - lo), 1.0)) if np.isfinite(lo) else 0.0

    def finite_array(self) -> np.ndarray:
        """The voxels with NaN/Inf replaced by :attr:`nonfinite_fill`: ``self.array`` itself
        when every voxel is finite, else a copy (``self.array`` keeps the original values)."""
        if not self.nonfinite_count:
            return self.array
        return np.where(np.isfinite(self.array), self.array, self.array.dtype.type(self.nonfinite_fill))

    # -- conversion -------------------------------------------------------------------------
    def to_vtk(self, name: str = "scalars"):
        """A ``vtkImageData`` of :meth:`right_handed` (this volume itself unless its grid is
        mirrored), sharing its voxels (no copy), with its direction matrix.

        The scalars are :meth:`finite_array`: the voxels themselves, or, when some are NaN/Inf, a
        copy where those are below the data minimum, so that rendering treats them as outside.
        ``numpy_to_vtk`` keeps a reference to the numpy buffer inside the VTK array, so the image
        stays valid on its own. Do not write into ``self.array`` while VTK is using it.
        """
        from vtkmodules.util import numpy_support
        from vtkmodules.vtkCommonDataModel import vtkImageData

        grid = self.right_handed()
        img = vtkImageData()
        img.SetDimensions(*grid.dimensions)
        img.SetSpacing(*grid.spacing)
        img.SetOrigin(*grid.origin)
        img.SetDirectionMatrix(*grid.direction.ravel())
        flat = grid.finite_array().reshape(-1)
        scalars = numpy_support.numpy_to_vtk(flat, deep=False)
        scalars.SetName(name)
        img.GetPointData().SetScalars(scalars)
        return img

    def to_pyvista(self, name: str = "scalars"):
        """A ``pyvista.ImageData`` sharing the voxels (see :meth:`to_vtk`)."""
        import pyvista as pv

        return pv.ImageData(self.to_vtk(name), deep=False)

    def __repr__(self) -> str:
        lo, hi = self.value_range
        return (
            f"Volume(dimensions={self.dimensions}, spacing={tuple(round(s, 4) for s in self.spacing)}, "
            f"dtype={self.dtype}, range=({lo:g}, {hi:g}), modality={self.modality!r})"
        )

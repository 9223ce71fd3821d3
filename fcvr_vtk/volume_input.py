"""What the public functions take as a volume: a :class:`~fcvr_vtk.volume.Volume`, a
``pyvista.ImageData`` / ``vtkImageData``, or a plain 3-D numpy array with its spacing.

PyVista users have image data in memory (``pv.read("head.vti")``, ``examples.download_head()``)
or arrays from their own code; :func:`as_volume` turns either into a ``Volume`` without copying
the voxels. Image data keep their spacing, origin, direction matrix and extent (a grid whose
extent starts off zero has its first voxel at ``origin + direction @ (spacing * extent_start)``);
their world coordinates are taken as patient LPS millimetres, the convention ITK and SimpleITK
write, which is what the camera's anatomical framing assumes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from .errors import FcvrError
from .volume import Volume

if TYPE_CHECKING:
    import pyvista

__all__ = ["VolumeLike", "as_volume"]

#: what every function that renders or draws lines accepts in place of a :class:`Volume`
VolumeLike = Union[Volume, "pyvista.ImageData", np.ndarray]


def as_volume(
    data: Any,
    spacing: Sequence[float] | None = None,
    *,
    origin: Sequence[float] | None = None,
    direction: Any = None,
) -> Volume:
    """A :class:`~fcvr_vtk.volume.Volume` from a volume, image data or a numpy array.

    Parameters
    ----------
    data : Volume, pyvista.ImageData, vtkImageData or numpy.ndarray
        A ``Volume`` is returned as it is. Image data give their active point scalars (the
        first point array when none is active) with their geometry. A numpy array is read as
        ``array[k, j, i]`` (shape ``(nz, ny, nx)``, VTK and SimpleITK order); for an
        ``array[i, j, k]`` use :meth:`Volume.from_array` with ``order="xyz"``.
    spacing, origin, direction : optional
        The geometry of a numpy array (default 1 mm voxels at the origin, axis-aligned). Image
        data and volumes carry their own: giving these with one is an error.

    Returns
    -------
    Volume
        Sharing the voxels with ``data`` (no copy).

    Raises
    ------
    FcvrError
        One line saying what is wrong: not 3-D, no scalars, several components, cell data only,
        geometry given twice, an unsupported type.

    Examples
    --------
    >>> import numpy as np
    >>> v = as_volume(np.zeros((40, 50, 60), np.int16), spacing=(0.8, 0.8, 2.0))
    >>> v.dimensions, v.spacing
    ((60, 50, 40), (0.8, 0.8, 2.0))
    >>> import pyvista as pv
    >>> grid = pv.ImageData(dimensions=(6, 5, 4), spacing=(1, 1, 3), origin=(10, 0, 0))
    >>> grid.point_data["ct"] = np.arange(grid.n_points, dtype=np.int16)
    >>> as_volume(grid).origin
    (10.0, 0.0, 0.0)
    """
    geometry_given = spacing is not None or origin is not None or direction is not None
    if isinstance(data, Volume):
        if geometry_given:
            raise FcvrError("spacing/origin/direction are for a numpy array; a Volume has its own")
        return data
    if isinstance(data, np.ndarray):
        if data.ndim != 3:
            raise FcvrError(f"a volume needs a 3-D array, got a {data.ndim}-D array of shape {data.shape}")
        try:
            return Volume(
                data,
                spacing=(1.0, 1.0, 1.0) if spacing is None else spacing,
                origin=(0.0, 0.0, 0.0) if origin is None else origin,
                direction=direction,
            )
        except ValueError as exc:
            raise FcvrError(str(exc)) from None
    if hasattr(data, "GetPointData") and hasattr(data, "GetExtent") and hasattr(data, "GetSpacing"):
        if geometry_given:
            raise FcvrError(
                "spacing/origin/direction are for a numpy array; image data carry their own"
            )
        return _from_image_data(data)
    raise FcvrError(
        f"cannot render a {type(data).__name__}: give a fcvr_vtk.Volume, a pyvista.ImageData "
        "(or vtkImageData) or a 3-D numpy array"
    )


def _from_image_data(image: Any) -> Volume:
    from vtkmodules.util import numpy_support

    extent = image.GetExtent()
    dims = [extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, extent[5] - extent[4] + 1]
    if min(dims) < 1:
        raise FcvrError("the image data are empty")
    points = image.GetPointData()
    scalars = points.GetScalars()
    if scalars is None and points.GetNumberOfArrays():
        scalars = points.GetArray(0)
    if scalars is None:
        cells = "; it has cell data only (use image.cell_data_to_point_data())" if (
            image.GetCellData().GetNumberOfArrays()
        ) else ""
        raise FcvrError(f"the image data have no point scalars to render{cells}")
    if scalars.GetNumberOfComponents() != 1:
        raise FcvrError(
            f"point array {scalars.GetName()!r} has {scalars.GetNumberOfComponents()} components; "
            "a volume holds one scalar per voxel"
        )
    flat = numpy_support.vtk_to_numpy(scalars)
    if flat.dtype.kind not in "iuf":
        raise FcvrError(f"point array {scalars.GetName()!r} holds {flat.dtype}, not real scalars")
    spacing = np.asarray(image.GetSpacing(), float)
    matrix = image.GetDirectionMatrix()
    direction = np.array([[matrix.GetElement(r, c) for c in range(3)] for r in range(3)])
    start = np.asarray(extent[::2], float)
    origin = np.asarray(image.GetOrigin(), float) + direction @ (spacing * start)
    name = scalars.GetName() or ""
    try:
        return Volume(
            flat.reshape(dims[2], dims[1], dims[0]),
            spacing=spacing,
            origin=origin,
            direction=direction,
            metadata={"format": "image data", "array": name},
        )
    except ValueError as exc:
        raise FcvrError(f"image data: {exc}") from None

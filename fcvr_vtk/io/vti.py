"""VTK XML image data (.vti) through ``vtkXMLImageDataReader``, keeping its direction matrix.

VTK only reads a file whose XML :func:`~fcvr_vtk.io.headers.vti_image_attributes` has checked:
its XML parser crashes the process on deeply nested elements. A sheared direction matrix is
resampled onto a regular grid (:func:`~fcvr_vtk.io.regular_grid.place_affine`) unless
``raw_grid``, as for the other formats.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import VolumeLoadError
from ..volume import Volume
from .budget import check_budget
from .checks import check_shape
from .geometry import checked_geometry
from .headers import vti_image_attributes
from .image import ProgressCallback, quiet_native_stderr
from .regular_grid import kept_grid_record, place_affine


def _reader(path: Path):
    """A reader whose errors are collected (an observer also keeps VTK from printing them; its
    XML parser's and pipeline's own errors are logged on stderr, so calls run under
    :func:`quiet_native_stderr`)."""
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader

    reader = vtkXMLImageDataReader()
    errors: list[str] = []
    reader.AddObserver("ErrorEvent", lambda _obj, _event: errors.append("error"))
    reader.SetFileName(str(path))
    return reader, errors


def read_vti(
    path: Path,
    *,
    budget: int,
    progress: ProgressCallback | None,
    messages: list[str],
    raw_grid: bool = False,
) -> Volume:
    """Read the active point scalars of a .vti file (the first point array when none is active);
    the file's other arrays are not read."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkDataSetAttributes
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

    vti_image_attributes(path)
    reader, errors = _reader(path)
    with quiet_native_stderr():
        reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    if errors or not info.Has(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT()):
        raise VolumeLoadError(path, "truncated or corrupt VTK XML image file: its header cannot be read")
    extent = info.Get(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT())
    size = [extent[1] - extent[0] + 1, extent[3] - extent[2] + 1, extent[5] - extent[4] + 1]
    points = vtkDataObject.FIELD_ASSOCIATION_POINTS
    field = vtkDataObject.GetActiveFieldInformation(info, points, vtkDataSetAttributes.SCALARS)
    if field is None and reader.GetNumberOfPointArrays():
        field = vtkDataObject.GetNamedFieldInformation(info, points, reader.GetPointArrayName(0))
    if field is None:
        raise VolumeLoadError(path, "the file holds no point data array to render")
    name = field.Get(vtkDataObject.FIELD_NAME())
    selection = reader.GetPointDataArraySelection()  # read only that array
    selection.DisableAllArrays()
    selection.EnableArray(name)
    reader.GetCellDataArraySelection().DisableAllArrays()
    components = field.Get(vtkDataObject.FIELD_NUMBER_OF_COMPONENTS())
    check_shape(path, size, components)
    itemsize = numpy_support.get_numpy_array_type(field.Get(vtkDataObject.FIELD_ARRAY_TYPE()))
    check_budget(path, tuple(size), np.dtype(itemsize).itemsize, budget)
    if progress:
        progress(0, size[2], "read")
    with quiet_native_stderr():
        reader.Update()
    image = reader.GetOutput()
    scalars = image.GetPointData().GetArray(name)
    if errors or scalars is None or scalars.GetNumberOfTuples() != size[0] * size[1] * size[2]:
        raise VolumeLoadError(path, "truncated or corrupt VTK XML image file: its voxels cannot be read")
    if progress:
        progress(size[2], size[2], "read")
    array = numpy_support.vtk_to_numpy(scalars).reshape(size[2], size[1], size[0])
    m = image.GetDirectionMatrix()
    direction = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    spacing = np.asarray(image.GetSpacing())
    first = np.asarray(image.GetOrigin()) + direction @ (spacing * extent[::2])  # voxel (0, 0, 0)
    spacing, origin, direction = checked_geometry(path, spacing, first, direction, "VTK XML image")
    metadata = {"format": "VTK XML image", "files": 1, "array_name": name}
    placed = place_affine(
        array, direction * spacing, origin, raw_grid=raw_grid, budget=budget, where=path,
        messages=messages, shear_source="the Direction matrix's axes",
    )
    if placed is not None:
        array, spacing, origin, direction = placed.array, placed.spacing, placed.origin, placed.direction
        metadata["grid"] = placed.metadata
    else:
        metadata.update(kept_grid_record(array.shape, direction * spacing, origin))
    return Volume(array, spacing=spacing, origin=origin, direction=direction, metadata=metadata)

"""Single-file volumes read through SimpleITK: NRRD/NHDR, NIfTI, MetaImage (and whatever else ITK
recognises). ITK converts each format's orientation (NIfTI's RAS, NRRD's space directions) to LPS.

4-D data (a 4th axis such as time or diffusion direction): the first 3-D volume is taken, with a
warning naming it; only that volume is read from the file where the format allows streaming.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import SimpleITK as sitk

from ..errors import VolumeLoadError
from ..volume import Volume
from .budget import check_budget
from .checks import check_nifti_header, check_shape, nifti_head
from .geometry import checked_geometry
from .headers import check_data_files, check_header_geometry
from .image import (
    ProgressCallback,
    array_of,
    attach_progress,
    bytes_per_voxel,
    itk_reason,
    quiet_itk,
    quiet_native_stderr,
    volume_from_image,
)
from .regular_grid import RegularGrid, kept_grid_record, place_affine

#: suffix -> format name for the metadata (anything else is left to ITK to recognise)
FORMATS = {
    ".nrrd": "NRRD",
    ".nhdr": "NRRD",
    ".nii": "NIfTI",
    ".nii.gz": "NIfTI",
    ".mha": "MetaImage",
    ".mhd": "MetaImage",
    ".vti": "VTK XML image",
}

#: what holds a file format's voxel-to-world matrix, for messages about a sheared one
_MATRIX_NAME = {"NRRD": "space directions", "MetaImage": "TransformMatrix"}

#: RAS (NIfTI) to LPS (ITK, DICOM)
_RAS_TO_LPS = np.diag([-1.0, -1.0, 1.0])

#: the ITK ImageIO of each format, named up front: it spares ITK asking every IO it knows
#: whether it can read the file, twice (header, then voxels)
_IMAGE_IO = {"NRRD": "NrrdImageIO", "NIfTI": "NiftiImageIO", "MetaImage": "MetaImageIO"}


def format_of(path: Path) -> str:
    """The format name the suffix announces, or '' when it announces none fcvr knows."""
    name = path.name.lower()
    return FORMATS.get(".nii.gz" if name.endswith(".nii.gz") else path.suffix.lower(), "")


def nifti_sform(path: Path) -> tuple[np.ndarray, np.ndarray] | None:
    """The sform of a NIfTI-1/-2 file as (3x3 matrix, origin) in LPS; None when the file sets no
    sform (sform_code 0) or it is not finite (that case is the loader's checks' to refuse).

    Read here because ITK drops a sform that is not a rotation times a diagonal and silently
    uses the qform instead, which loses the shear.
    """
    try:
        head, endian = nifti_head(path)
        if struct.unpack(endian + "i", head[:4])[0] == 348:
            code = struct.unpack(endian + "h", head[254:256])[0]
            rows = struct.unpack(endian + "12f", head[280:328])
        else:
            code = struct.unpack(endian + "i", head[348:352])[0]
            rows = struct.unpack(endian + "12d", head[400:496])
    except (OSError, EOFError, struct.error):
        return None
    srow = _RAS_TO_LPS @ np.asarray(rows, float).reshape(3, 4)
    if code <= 0 or not np.isfinite(srow).all():
        return None
    return srow[:, :3], srow[:, 3]


def _voxel_to_world(path: Path, kind: str, image: sitk.Image) -> tuple[np.ndarray, np.ndarray, str]:
    """The file's own voxel-to-world matrix and origin (LPS), and what holds them."""
    if kind == "NIfTI" and (sform := nifti_sform(path)) is not None:
        return *sform, "the sform (srow_x/y/z; ITK would fall back to the qform)"
    direction = np.asarray(image.GetDirection(), float).reshape(3, 3)
    matrix = direction * np.asarray(image.GetSpacing(), float)
    return matrix, np.asarray(image.GetOrigin(), float), f"the {_MATRIX_NAME.get(kind, 'direction matrix')}"


def _place_sheared(
    path: Path, kind: str, image: sitk.Image, budget: int, messages: list[str], raw_grid: bool
) -> RegularGrid | None:
    """The voxels on a regular grid when the file's voxel-to-world matrix is sheared; None when
    it is not (or not a usable matrix at all, which :class:`Volume` refuses)."""
    matrix, origin, source = _voxel_to_world(path, kind, image)
    return place_affine(
        array_of(image), matrix, origin, raw_grid=raw_grid, budget=budget, where=path,
        messages=messages, shear_source=source,
    )


def read_sitk_file(
    path: Path, *, budget: int, progress: ProgressCallback | None, messages: list[str], raw_grid: bool = False
) -> Volume:
    """Read ``path`` with SimpleITK's ImageFileReader after checking its header; a sheared
    voxel-to-world matrix is resampled onto a regular grid unless ``raw_grid``."""
    kind = format_of(path)
    check_data_files(path, kind)
    check_header_geometry(path, kind)
    if kind == "NIfTI":
        check_nifti_header(path)
    reader = sitk.ImageFileReader()
    reader.SetFileName(str(path))
    reader.SetImageIO(_IMAGE_IO.get(kind, ""))
    try:
        with quiet_itk(), quiet_native_stderr():  # MetaIO prints its parse errors itself
            reader.ReadImageInformation()
    except RuntimeError as exc:
        reason = itk_reason(exc)
        if "Unable to determine ImageIO" in reason:
            raise VolumeLoadError(path, "not a volume file fcvr can read (NRRD, NIfTI, MetaImage, VTK .vti or DICOM)") from None
        if "orthonormal" in reason:  # NIfTI: neither the sform nor the qform is usable
            raise VolumeLoadError(path, f"invalid geometry: its orientation is not usable: {reason}") from None
        raise VolumeLoadError(path, f"truncated or corrupt {kind or 'image'} file: {reason}") from None
    size = list(reader.GetSize())
    if len(size) > 4:
        raise VolumeLoadError(path, f"{len(size)}-D data ({'x'.join(map(str, size))}): fcvr reads 3-D volumes")
    if len(size) == 4:
        if size[3] > 1:
            messages.append(
                f"4-D data ({'x'.join(map(str, size))}): using the first of its {size[3]} 3-D volumes "
                "(index 0 along the 4th axis)"
            )
        reader.SetExtractIndex([0, 0, 0, 0])
        reader.SetExtractSize([*size[:3], 0])  # a size of 0 drops the 4th axis
        size = size[:3]
    check_shape(path, size, reader.GetNumberOfComponents())
    ndim = reader.GetDimension()
    spacing, origin, direction = checked_geometry(
        path,
        reader.GetSpacing()[:3],
        reader.GetOrigin()[:3],
        np.reshape(reader.GetDirection(), (ndim, ndim))[:3, :3],
        kind,
    )
    check_budget(path, tuple(size), bytes_per_voxel(reader.GetPixelID(), reader.GetNumberOfComponents()), budget)
    attach_progress(reader, progress, size[2], "read")
    try:
        with quiet_itk(), quiet_native_stderr():
            image = reader.Execute()
    except RuntimeError as exc:
        raise VolumeLoadError(path, f"truncated or corrupt {kind or 'image'} file: {itk_reason(exc)}") from None
    image.SetSpacing(spacing)
    image.SetOrigin(origin)
    image.SetDirection(direction.ravel().tolist())
    metadata = {"format": kind or reader.GetImageIO(), "files": 1}
    placed = _place_sheared(path, kind, image, budget, messages, raw_grid)
    if placed is None:
        matrix = np.asarray(image.GetDirection(), float).reshape(3, 3) * np.asarray(image.GetSpacing())
        kept = kept_grid_record(array_of(image).shape, matrix, image.GetOrigin())
        return volume_from_image(image, metadata={**metadata, **kept})
    return Volume(
        placed.array, spacing=placed.spacing, origin=placed.origin, direction=placed.direction,
        metadata={**metadata, "grid": placed.metadata},
    )

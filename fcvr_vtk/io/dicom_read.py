"""Read one DICOM series (or multi-frame file) found by :mod:`.dicom_scan` into a Volume.

GDCM (through SimpleITK) applies Rescale Slope/Intercept, so CT comes out in HU. The slice
geometry of a multi-file series is rebuilt from every slice's ImagePositionPatient rather than
from the first two, so uneven spacing, missing slices, repeated positions (4-D) and shear (gantry
tilt) are detected; sheared and uneven series are resampled (:mod:`.regular_grid`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import SimpleITK as sitk

from ..errors import VolumeLoadError
from ..volume import PatientIdentity, Volume
from .budget import check_budget
from .checks import check_shape
from .dicom_header import open_header, tag_numbers, tag_text, unreadable_reason
from .dicom_scan import SeriesInfo
from .image import ProgressCallback, array_of, attach_progress, bytes_per_voxel, itk_reason
from .image import quiet_itk, quiet_native_stderr, volume_from_image
from .dicom_tags import ORIENTATION, PIXEL_SPACING, POSITION, SPACING_BETWEEN_SLICES, TAGS
from .dicom_tags import check_rescale, fallback_slice_spacing, image_axes, in_plane_spacing, rescale_varies
from .dicom_tags import slice_positions
from .regular_grid import SliceGrid, place

_IDENTITY_TAGS = {
    "name": "0010|0010",
    "patient_id": "0010|0020",
    "birth_date": "0010|0030",
    "accession_number": "0008|0050",
}


def _values(text: str) -> list[float]:
    return list(tag_numbers(text) or ())


def _identity(reader: sitk.ImageFileReader) -> PatientIdentity:
    return PatientIdentity(**{field: tag_text(reader, tag) for field, tag in _IDENTITY_TAGS.items()})


def _value_metadata(reader: sitk.ImageFileReader, modality: str) -> dict[str, Any]:
    """Window/level presets and the rescale that was applied (no identifying tag is read here)."""
    meta: dict[str, Any] = {}
    centres = _values(tag_text(reader, "0028|1050"))
    widths = _values(tag_text(reader, "0028|1051"))
    presets = [{"center": c, "width": w} for c, w in zip(centres, widths) if w > 0]
    if presets:
        meta["window"] = presets[0]
        if len(presets) > 1:
            meta["window_presets"] = presets
    slope = _values(tag_text(reader, "0028|1053"))
    intercept = _values(tag_text(reader, "0028|1052"))
    if slope or intercept:
        meta["rescale"] = {"slope": slope[0] if slope else 1.0, "intercept": intercept[0] if intercept else 0.0}
    rescale_type = tag_text(reader, "0028|1054")
    if modality == "CT":
        meta["units"] = "HU"
    elif rescale_type and rescale_type != "US":  # "US" = unspecified
        meta["units"] = rescale_type
    return meta


def _slice_text(reader: sitk.ImageSeriesReader, i: int, key: str) -> str | None:
    """Slice ``i``'s tag ``key`` as text; None when absent (or not decodable)."""
    if not reader.HasMetaDataKey(i, key):
        return None
    try:
        return reader.GetMetaData(i, key)
    except UnicodeDecodeError:
        return None


def _execute(
    series: SeriesInfo,
    progress: ProgressCallback | None,
    folder: Path,
    tags: sitk.ImageFileReader,
    pixel_type: int = sitk.sitkUnknown,
):
    """Read the voxels (as ``pixel_type``, by default GDCM's choice); return the image and, per
    slice, the text of each tag in :data:`.dicom_tags.TAGS` (None where a slice lacks it).
    ``tags`` is the header reader of a single file (its tags are those of the one "slice")."""
    if len(series.files) == 1:
        reader: sitk.ProcessObject = sitk.ImageFileReader()
        reader.SetFileName(str(series.files[0]))
    else:
        reader = sitk.ImageSeriesReader()
        reader.SetFileNames([str(f) for f in series.files])
        reader.MetaDataDictionaryArrayUpdateOn()
    reader.SetImageIO("GDCMImageIO")
    reader.SetOutputPixelType(pixel_type)
    attach_progress(reader, progress, series.slices, "read")
    try:
        with quiet_itk(), quiet_native_stderr():
            image = reader.Execute()
    except RuntimeError as exc:
        raise _culprit(series, exc, folder) from None
    if len(series.files) == 1:
        return image, {key: [tag_text(tags, key) or None] for key in TAGS}
    return image, {key: [_slice_text(reader, i, key) for i in range(len(series.files))] for key in TAGS}


def _culprit(series: SeriesInfo, exc: RuntimeError, folder: Path) -> VolumeLoadError:
    """The error naming the file that broke a series read (each file is retried on its own)."""
    if len(series.files) > 1:
        for f in series.files:
            try:
                with quiet_itk(), quiet_native_stderr():
                    sitk.ReadImage(str(f), imageIO="GDCMImageIO")
            except RuntimeError as one:
                return VolumeLoadError(f, _pixel_reason(f, one))
    return VolumeLoadError(series.files[0] if len(series.files) == 1 else folder, _pixel_reason(series.files[0], exc))


def _pixel_reason(path: Path, exc: RuntimeError) -> str:
    reason = unreadable_reason(path, exc)
    if "Refusing to change spacing" in reason:  # a zero SpacingBetweenSlices or PixelSpacing
        return f"invalid spacing in the header (ITK: {itk_reason(exc)})"
    if reason.startswith("GDCM cannot read it"):
        return f"its pixel data cannot be decoded: {itk_reason(exc)}"
    return reason


def _stack(image: sitk.Image, texts: dict, where: Path, messages: list[str]):
    """The slices in order along the normal (one volume of a 4-D series) and where each lies:
    ``(array[k, j, i], SliceGrid)``; None when some slice has no valid position (the image then
    keeps the file order, with the fallback slice spacing)."""
    d = np.asarray(image.GetDirection()).reshape(3, 3)
    positions = slice_positions(texts[POSITION])
    if np.isnan(positions).any():
        spacing, source = fallback_slice_spacing(texts)
        bad = int(np.isnan(positions[:, 0]).sum())
        messages.append(
            f"{TAGS[POSITION]} is missing or invalid on {bad} of {len(positions)} slices: the "
            f"slices are stacked in file order, {spacing:g} mm apart ({source})"
        )
        image.SetSpacing((*image.GetSpacing()[:2], spacing))
        return None
    depth = positions @ d[:, 2]
    uniq, first, counts = np.unique(np.round(depth, 3), return_index=True, return_counts=True)
    if counts.max() > 1:
        messages.append(
            f"4-D series: {len(depth)} images at {len(uniq)} slice positions (up to {counts.max()} "
            "per position, e.g. several time points or echoes); using the first image at each "
            "position, i.e. the first volume"
        )
    keep = first  # np.unique sorts by depth; first = earliest file at each depth
    check_shape(where, (*image.GetSize()[:2], len(keep)), 1)
    array = array_of(image)
    if not np.array_equal(keep, np.arange(len(depth))):
        array = array[keep]
    sx, sy = image.GetSpacing()[:2]
    grid = SliceGrid(positions[keep], np.column_stack([d[:, 0] * sx, d[:, 1] * sy]), image.GetSize()[:2])
    return array, grid


def _geometry_from_tags(image: sitk.Image, texts: dict, modality: str, where: Path, messages: list[str]) -> None:
    """Set the in-plane spacing and the direction from the checked tags (GDCM's defaults for
    missing or broken ones are silent), check the rescale, and warn about a multi-frame file's
    slice spacing that is GDCM's default."""
    check_rescale(texts, modality, where, messages)
    sx, sy = in_plane_spacing(texts[PIXEL_SPACING], messages)
    axes = image_axes(texts[ORIENTATION], where, messages)
    image.SetDirection(tuple(np.column_stack([axes, np.cross(axes[:, 0], axes[:, 1])]).ravel()))
    sz = image.GetSpacing()[2]
    image.SetSpacing((sx, sy, sz))
    if len(texts[POSITION]) == 1 and sz == 1.0 and texts[SPACING_BETWEEN_SLICES][0] is None:
        messages.append(
            f"multi-frame file without {TAGS[SPACING_BETWEEN_SLICES]}: its frames are taken "
            "1 mm apart (GDCM's default), which may be wrong"
        )


def _shear_source(tags: sitk.ImageFileReader) -> str:
    tilt = tag_numbers(tag_text(tags, "0018|1120"))
    said = f" (GantryDetectorTilt (0018,1120): {tilt[0]:g}°)" if tilt and tilt[0] else ""
    return f"the slices' ImagePositionPatient (0020,0032){said}"


def read_series(
    series: SeriesInfo,
    folder: Path,
    *,
    budget: int,
    progress: ProgressCallback | None,
    messages: list[str],
    raw_grid: bool = False,
) -> Volume:
    """Check, read and place one series; ``messages`` collects the warnings. A sheared or
    unevenly spaced series is resampled onto a regular grid unless ``raw_grid``
    (:func:`.regular_grid.place`)."""
    where = series.files[0] if len(series.files) == 1 else folder
    check_shape(where, series.dims, series.components, series.photometric)
    pixels = len(series.files) * (1 if len(series.files) > 1 else series.dims[2])
    check_budget(where, (*series.dims[:2], pixels), bytes_per_voxel(series.pixel_id), budget)
    # the middle image's header: scanners set a window per image, and an edge slice outside the
    # anatomy carries a useless one (HFDL of the four-position MR: centre 4, width 8)
    tags = open_header(series.files[len(series.files) // 2])
    image, texts = _execute(series, progress, folder, tags)
    if rescale_varies(texts) and sitk.GetArrayViewFromImage(image).dtype.kind in "iu":
        # GDCM truncated the slices whose rescale gives fractions to the first slice's integers
        check_budget(where, (*series.dims[:2], pixels), 4, budget)
        image, texts = _execute(series, progress, folder, tags, sitk.sitkFloat32)
    _geometry_from_tags(image, texts, series.modality, where, messages)
    size = image.GetSize()
    check_shape(where, size if len(size) == 3 else (*size, 1), image.GetNumberOfComponentsPerPixel(), series.photometric)
    metadata = {
        "format": "DICOM",
        "series_uid": series.uid,
        "series_description": series.description,
        "files": len(series.files),
        **_value_metadata(tags, series.modality),
    }
    stacked = _stack(image, texts, where, messages) if len(series.files) > 1 else None
    if stacked is None:
        return volume_from_image(image, modality=series.modality, metadata=metadata, identity=_identity(tags))
    placed = place(
        *stacked, raw_grid=raw_grid, budget=budget, where=where, messages=messages,
        shear_source=_shear_source(tags),
    )
    return Volume(
        placed.array,
        spacing=placed.spacing,
        origin=placed.origin,
        direction=placed.direction,
        modality=series.modality,
        metadata={**metadata, "grid": placed.metadata},
        identity=_identity(tags),
    )

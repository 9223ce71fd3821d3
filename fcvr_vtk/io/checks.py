"""Checks every reader applies: scalar 3-D data, valid and complete files, even slices, finite values.

Problems the user can still work with become warnings (:class:`LoadWarning`, also kept in
``volume.metadata["warnings"]``); the others raise :class:`~fcvr_vtk.errors.VolumeLoadError`.
"""

from __future__ import annotations

import gzip
import math
import struct
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import VolumeLoadError
from ..volume import Volume

__all__ = ["LoadWarning", "check_shape", "check_nifti_header", "slice_spacing_warning", "finish"]

#: relative spread of slice gaps above which the spacing is reported as uneven (ITK warns from
#: 1e-4 on; 1e-3 keeps rounding in scanner positions quiet and still flags a 0.1 % deviation)
UNEVEN_SPACING_TOLERANCE = 1e-3

#: a gap this many times the median gap is reported as missing slices
MISSING_SLICE_FACTOR = 1.5


class LoadWarning(UserWarning):
    """Something about a loaded volume the user should know; the volume is still usable."""


def check_shape(
    path: str | Path, size: Sequence[int], components: int, what: str = "", *, opened: str = "file"
) -> None:
    """Refuse colour/vector voxels, empty images and anything thinner than 2 slices.

    ``size`` is (nx, ny[, nz]) as SimpleITK reports it; ``what`` names a DICOM photometric
    interpretation ("RGB", "YBR_FULL", ...) when known. ``opened`` is what the user opened,
    "file" or "folder": a 2-D file is told to open its series' folder instead.
    """
    if components > 1:
        kind = f"colour image ({what})" if what else (
            "colour (RGB) image" if components in (3, 4) else "vector image"
        )
        raise VolumeLoadError(
            path,
            f"{kind} with {components} components per voxel: fcvr renders single-valued "
            "(greyscale) volumes; convert it to one scalar per voxel first",
        )
    if min(size) < 1:
        raise VolumeLoadError(path, f"the image is empty (size {list(size)})")
    if len(size) < 3 or size[2] < 2:
        hint = " (for a DICOM series, open the folder that holds all its slices)"
        raise VolumeLoadError(
            path,
            f"a volume needs at least 2 slices; this is a single {size[0]}x{size[1]} 2-D image"
            + (hint if opened == "file" else ""),
        )


def nifti_head(path: Path) -> tuple[bytes, str]:
    """The first 540 bytes of a NIfTI-1 or -2 file (gzipped or not) and their byte order for
    :mod:`struct` ("<" or ">"); OSError, EOFError or struct.error when they cannot be read."""
    opener = gzip.open if path.name.lower().endswith(".gz") else open
    with opener(path, "rb") as f:
        head = f.read(540)
    return head, "<" if struct.unpack("<i", head[:4])[0] in (348, 540) else ">"


def check_nifti_header(path: Path) -> None:
    """Raise when a NIfTI header's voxel size or data offset is invalid, or when the file holds
    fewer bytes than the header describes.

    ITK (through niftilib) reads a zero or NaN voxel size (pixdim) as 1 mm without a word, and
    reads a truncated .nii or .nii.gz without complaint, filling the rest with zeros; so the
    header is checked here: pixdim of the 3 spatial axes, ``vox_offset``, and ``vox_offset`` plus
    the voxel bytes against the file size, or for gzip against the uncompressed size (see
    :func:`_gzip_size`). A negative pixdim is a mirrored axis, which ITK folds into the direction.
    """
    opener = gzip.open if path.name.lower().endswith(".gz") else open
    try:
        head, endian = nifti_head(path)
        if struct.unpack(endian + "i", head[:4])[0] == 348:
            dims = struct.unpack(endian + "8h", head[40:56])
            bitpix = struct.unpack(endian + "h", head[72:74])[0]
            pixdim = struct.unpack(endian + "8f", head[76:108])
            offset = struct.unpack(endian + "f", head[108:112])[0]
        else:
            dims = struct.unpack(endian + "8q", head[16:80])
            bitpix = struct.unpack(endian + "h", head[14:16])[0]
            pixdim = struct.unpack(endian + "8d", head[104:168])
            offset = struct.unpack(endian + "q", head[168:176])[0]
    except (OSError, EOFError, struct.error):
        raise VolumeLoadError(path, "truncated or corrupt NIfTI file: its header cannot be read") from None
    ndim = max(1, min(int(dims[0]), 7))
    spatial = pixdim[1 : min(ndim, 3) + 1]
    if not all(math.isfinite(p) and p != 0 for p in spatial):
        shown = ", ".join(f"{p:g}" for p in spatial)
        raise VolumeLoadError(
            path, f"invalid geometry: the voxel size (pixdim) is {shown}; it must be non-zero and finite"
        )
    if not (math.isfinite(offset) and offset >= 0):
        raise VolumeLoadError(path, f"corrupt NIfTI header: the data offset (vox_offset) is {offset:g}")
    expected = int(offset) + int(np.prod([max(1, d) for d in dims[1 : ndim + 1]])) * bitpix // 8
    actual = path.stat().st_size if opener is open else _gzip_size(path, expected)
    if actual < expected:
        raise VolumeLoadError(
            path,
            f"truncated or corrupt NIfTI file: it holds {actual} bytes of data, "
            f"its header describes {expected}",
        )


def _gzip_size(path: Path, expected: int) -> int:
    """The uncompressed size of a gzip file: the trailer's ISIZE when it matches ``expected``
    (modulo 2**32), else counted by decompressing (a truncated stream counts what it holds)."""
    with open(path, "rb") as f:
        f.seek(-4, 2)
        if struct.unpack("<I", f.read(4))[0] == expected % 2**32:
            return expected
    count = 0
    try:
        with gzip.open(path, "rb") as f:
            while chunk := f.read(1 << 20):
                count += len(chunk)
    except (OSError, EOFError):
        pass
    return count


def slice_spacing_warning(gaps: np.ndarray, resampled_to: float | None = None) -> str | None:
    """A warning about uneven or missing slices from the gaps (mm) between consecutive slices;
    ``resampled_to`` is the even slice spacing the volume was resampled onto, None when it keeps
    the mean gap."""
    lo, hi, mean = float(gaps.min()), float(gaps.max()), float(gaps.mean())
    if hi - lo <= UNEVEN_SPACING_TOLERANCE * mean:
        return None
    missing = int(np.count_nonzero(gaps > MISSING_SLICE_FACTOR * np.median(gaps)))
    text = f"uneven slice spacing: gaps from {lo:.4g} to {hi:.4g} mm (mean {mean:.4g} mm"
    if resampled_to is None:
        text += ", used as the volume's slice spacing, so distances across the uneven gaps are not exact)"
    else:
        text += f"); resampled onto even {resampled_to:.4g} mm slices from the true slice positions"
    if missing:
        text += f"; {missing} gap(s) over {MISSING_SLICE_FACTOR}x the median look like missing slices"
    return text


def finish(volume: Volume, messages: list[str], path: str | Path) -> Volume:
    """Add the non-finite check, store ``messages`` in the metadata and emit them as warnings."""
    bad = volume.nonfinite_count
    if bad:
        if bad == volume.array.size:
            raise VolumeLoadError(path, "every voxel is NaN or infinite: there is nothing to show")
        volume.metadata["nonfinite_count"] = bad
        messages.append(
            f"{bad} NaN/infinite voxel(s) ({100 * bad / volume.array.size:.3g} %): kept in "
            f"volume.array; rendering uses volume.finite_array(), where they are "
            f"{volume.nonfinite_fill:g}, below the data minimum (i.e. outside the data)"
        )
    volume.metadata["warnings"] = list(messages)
    for text in messages:
        warnings.warn(f"{path}: {text}", LoadWarning, stacklevel=3)
    return volume

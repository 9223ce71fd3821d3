"""Synthetic DICOM files for the loader tests: written with SimpleITK (GDCM), edited byte-wise
where a test needs a tag missing or broken (GDCM always writes the geometry it is given)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import SimpleITK as sitk


def write_dicom(
    path: Path,
    array: np.ndarray,
    *,
    origin=(0.0, 0.0, 0.0),
    spacing=(1.0, 1.0, 1.0),
    direction: np.ndarray | None = None,
    tags: dict[str, str] | None = None,
) -> Path:
    """One DICOM file of ``array[k, j, i]`` (one slice, or a multi-frame file) with the geometry
    and the extra tags (SimpleITK keys such as ``"0008|0060"``) given."""
    image = sitk.GetImageFromArray(array)
    image.SetOrigin(tuple(float(v) for v in origin))
    image.SetSpacing(tuple(float(v) for v in spacing))
    if direction is not None:
        image.SetDirection(tuple(np.asarray(direction, float).ravel()))
    for tag, value in (tags or {}).items():
        image.SetMetaData(tag, value)
    writer = sitk.ImageFileWriter()
    writer.KeepOriginalImageUIDOn()
    writer.SetFileName(str(path))
    writer.Execute(image)
    return path


def axial_series(
    folder: Path, n: int = 4, size=(10, 8), gap: float = 2.0, slab: float = 1.0, tags: dict[str, str] | None = None
) -> Path:
    """``n`` axial CT slices ``gap`` mm apart, 0.5 x 0.7 mm pixels, slice k holding 100 + k HU;
    GDCM writes ``slab`` as SpacingBetweenSlices (0018,0088)."""
    folder.mkdir(parents=True)
    base = {"0020|000e": "1.2.826.0.1.3680043.9.7.2", "0008|0060": "CT", "0028|1052": "-1024", "0028|1053": "1"}
    for k in range(n):
        write_dicom(
            folder / f"{k:03d}.dcm", np.full((1, size[1], size[0]), 100 + k, np.int16),
            origin=(0.0, 0.0, gap * k), spacing=(0.5, 0.7, slab),
            tags={**base, "0020|0013": str(k + 1), **(tags or {})},
        )
    return folder


def patch_tag(path: Path, tag: str, value: str | None) -> None:
    """Set the text of top-level element ``tag`` (``"0028|0030"``) of a file GDCM wrote, or remove
    it (``value=None``); explicit or implicit VR little endian."""
    group, element = (int(x, 16) for x in tag.split("|"))
    data = path.read_bytes()
    meta_end = 132 + 12 + struct.unpack("<I", data[140:144])[0]  # after (0002,0000)'s group
    at = data.index(struct.pack("<HH", group, element), meta_end)
    explicit = data[at + 4 : at + 6].isalpha()
    if explicit:
        length, head = struct.unpack("<H", data[at + 6 : at + 8])[0], 6
    else:
        length, head = struct.unpack("<I", data[at + 4 : at + 8])[0], 4
    end = at + 8 + length
    if value is None:
        path.write_bytes(data[:at] + data[end:])
        return
    text = value.encode() + (b" " if len(value) % 2 else b"")
    size = struct.pack("<H", len(text)) if explicit else struct.pack("<I", len(text))
    path.write_bytes(data[: at + head] + size + text + data[end:])

"""One DICOM file's header through GDCM, and why a file cannot be read when it cannot."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import BinaryIO

import SimpleITK as sitk

from ..errors import VolumeLoadError
from .dicom_objects import describe_without_pixels, object_kind
from .image import itk_reason, quiet_itk, quiet_native_stderr

__all__ = ["DicomHeader", "open_header", "read_header", "unreadable_reason", "tag_text", "tag_numbers"]

_PIXEL_DATA_TAGS = (b"\xe0\x7f\x10\x00", b"\x7f\xe0\x00\x10")  # (7FE0,0010) little / big endian


@dataclasses.dataclass(frozen=True)
class DicomHeader:
    """What one file's header says, as far as series grouping and sorting need it."""

    path: Path
    uid: str
    description: str
    modality: str
    size: tuple[int, int, int]  # columns, rows, frames
    components: int
    pixel_id: int
    photometric: str
    orientation: tuple[float, ...] | None  # ImageOrientationPatient (row and column cosines)
    position: tuple[float, float, float] | None  # ImagePositionPatient
    instance: int
    kind: str  # "image", or the derived object it is (dicom_objects.object_kind)


def tag_text(reader: sitk.ImageFileReader, key: str) -> str:
    """A tag's value as text, stripped; "" when absent or not decodable."""
    if not reader.HasMetaDataKey(key):
        return ""
    try:
        return reader.GetMetaData(key).strip()
    except UnicodeDecodeError:
        return ""


def tag_numbers(text: str) -> tuple[float, ...] | None:
    """The numbers of a backslash-separated DICOM value (``"40\\300"``); None when there are none."""
    try:
        values = tuple(float(v) for v in text.split("\\"))
    except ValueError:
        return None
    return values or None


def _has_pixel_data(f: BinaryIO) -> bool:
    """Whether the bytes from ``f``'s position on hold a Pixel Data tag (read 1 MiB at a time)."""
    tail = b""
    while chunk := f.read(1 << 20):
        block = tail + chunk
        if any(tag in block for tag in _PIXEL_DATA_TAGS):
            return True
        tail = block[-3:]
    return False


def unreadable_reason(path: Path, exc: BaseException) -> str:
    """Why GDCM could not read ``path``, in words a user can act on."""
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            head = f.read(132)
            if size == 0:
                return "empty file (0 bytes)"
            if head[128:132] != b"DICM":
                return "not a DICOM file (no 'DICM' marker at byte 128)"
            has_pixels = _has_pixel_data(f)
            if not has_pixels:
                f.seek(0)
                what = describe_without_pixels(f.read(1 << 16))
    except OSError as err:
        return f"cannot be opened: {err.strerror or err}"
    if not has_pixels:
        return f"DICOM file without an image (no Pixel Data): {what or 'a report, plan, structure set or similar'}"
    message = itk_reason(exc)
    if "Cannot read requested file" in message:
        return "truncated or corrupt DICOM file: GDCM cannot parse it"
    return f"GDCM cannot read it: {message}"


def open_header(path: Path, reader: sitk.ImageFileReader | None = None) -> sitk.ImageFileReader:
    """``reader`` (or a new one) with ``path``'s header read through GDCM, its tags available;
    :class:`VolumeLoadError` with the reason when the file cannot be read."""
    reader = reader or sitk.ImageFileReader()
    reader.SetImageIO("GDCMImageIO")
    reader.SetFileName(str(path))
    try:
        with quiet_itk(), quiet_native_stderr():
            reader.ReadImageInformation()
    except RuntimeError as exc:
        raise VolumeLoadError(path, unreadable_reason(path, exc)) from None
    return reader


def read_header(path: Path, reader: sitk.ImageFileReader | None = None) -> DicomHeader:
    """The header of one DICOM file; :class:`VolumeLoadError` with the reason when unreadable."""
    reader = open_header(path, reader)
    size = tuple(int(n) for n in reader.GetSize()) + (1,)
    position = tag_numbers(tag_text(reader, "0020|0032"))
    instance = tag_numbers(tag_text(reader, "0020|0013"))
    return DicomHeader(
        path=path,
        uid=tag_text(reader, "0020|000e"),
        description=tag_text(reader, "0008|103e"),
        modality=tag_text(reader, "0008|0060"),
        size=(size[0], size[1], size[2]),
        components=int(reader.GetNumberOfComponents()),
        pixel_id=int(reader.GetPixelID()),
        photometric=tag_text(reader, "0028|0004"),
        orientation=tag_numbers(tag_text(reader, "0020|0037")),
        position=position if position and len(position) == 3 else None,
        instance=int(instance[0]) if instance else 0,
        kind=object_kind(tag_text(reader, "0008|0060"), tag_text(reader, "0008|0016"), tag_text(reader, "0008|0008")),
    )

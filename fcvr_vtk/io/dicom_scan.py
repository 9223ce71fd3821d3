"""Find the DICOM series in a folder (recursively), surviving files that cannot be read.

SimpleITK's ``GetGDCMSeriesIDs`` raises on a whole folder when one file in it trips GDCM, so a
folder is scanned one directory at a time: GDCM's fast header scanner collects the first series of
the directory (``GetGDCMSeriesFileNames``, sorted by slice position); every file it did not take is
then opened on its own with ``ImageFileReader.ReadImageInformation``, which either yields its
header (grouped into further series) or an error that becomes a reason in
:attr:`DicomScan.unreadable`. A directory where GDCM's scanner fails is scanned file by file.
"""

from __future__ import annotations

import dataclasses
import numbers
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, overload

import numpy as np
import SimpleITK as sitk

from ..errors import VolumeLoadError
from .checks import check_shape
from .dicom_header import DicomHeader, read_header
from .dicom_objects import rank
from .files import format_of
from .image import ProgressCallback, quiet_itk, quiet_native_stderr
from .walk import files_below

__all__ = ["SeriesInfo", "UnreadableFile", "DicomScan", "scan_dicom", "series_of_file"]

@dataclasses.dataclass(frozen=True)
class UnreadableFile:
    """A file of a scanned folder that holds no readable DICOM image, and why."""

    path: Path
    reason: str


@dataclasses.dataclass(frozen=True)
class SeriesInfo:
    """One DICOM series (or one multi-frame file): enough to list it and to read it.

    ``dims`` is (columns, rows, slices); ``files`` are in slice order. Slices are distinct slice
    positions where the scan read every file's header, and the number of files for a series that
    GDCM's scanner collected; a series with several images per position (4-D) is reduced to its
    first volume when read, with a warning.

    Examples
    --------
    >>> info = scan_dicom("dicom/folder/")[0]        # doctest: +SKIP
    >>> info.modality, info.dims                      # doctest: +SKIP
    ('CT', (512, 512, 275))
    """

    uid: str
    description: str
    modality: str
    dims: tuple[int, int, int]
    files: tuple[Path, ...]
    components: int
    pixel_id: int
    photometric: str
    kind: str = "image"  # or the derived object it is: "segmentation", "RT dose", "localizer", ...

    @property
    def slices(self) -> int:
        return self.dims[2]

    @property
    def voxels(self) -> int:
        return int(np.prod(self.dims))

    @property
    def is_volume(self) -> bool:
        """A scalar series with at least 2 slices: something :func:`fcvr_vtk.io.load` can show."""
        return self.slices >= 2 and self.components == 1

    def to_dict(self) -> dict[str, Any]:
        """Plain, non-identifying data (for ``fcvr info --json``)."""
        return {
            "uid": self.uid,
            "description": self.description,
            "modality": self.modality,
            "slices": self.slices,
            "dims": list(self.dims),
            "files": len(self.files),
            "colour": self.components > 1,
            "kind": self.kind,
        }


@dataclasses.dataclass(frozen=True)
class DicomScan(Sequence[SeriesInfo]):
    """The series found in a folder (a sequence of :class:`SeriesInfo`) and the files skipped.

    Examples
    --------
    >>> scan = scan_dicom("dicom/folder/")              # doctest: +SKIP
    >>> scan.select(None).description, len(scan.unreadable)   # doctest: +SKIP
    ('CHEST 1.0 B30f', 0)
    """

    folder: Path
    series: tuple[SeriesInfo, ...]
    unreadable: tuple[UnreadableFile, ...]
    files_seen: int

    @overload
    def __getitem__(self, index: int) -> SeriesInfo: ...
    @overload
    def __getitem__(self, index: slice) -> Sequence[SeriesInfo]: ...
    def __getitem__(self, index):
        return self.series[index]

    def __len__(self) -> int:
        return len(self.series)

    def __iter__(self) -> Iterator[SeriesInfo]:
        return iter(self.series)

    def select(self, series: str | int | None = None) -> SeriesInfo:
        """The series named by UID or index; by default the largest 3-D scalar *image* series:
        CT, MR, PT, NM or US before other images (OT, ...), images before derived objects (SEG,
        RT dose, secondary captures, localizers: :func:`.dicom_objects.rank`), then by voxels.

        A named scalar series of fewer than 2 slices is refused, naming the folder's 3-D series.
        """
        if isinstance(series, numbers.Integral):
            series = int(series)
            if not 0 <= series < len(self.series):
                raise VolumeLoadError(
                    self.folder, f"no series {series}: the folder holds {len(self.series)} (0..{len(self.series) - 1})"
                )
            return self._not_2d(self.series[series])
        if series is not None:
            for s in self.series:
                if s.uid == series:
                    return self._not_2d(s)
            known = ", ".join(f"{i}: {s.uid}" for i, s in enumerate(self.series)) or "none"
            raise VolumeLoadError(self.folder, f"no series with UID {series!r}; series found: {known}")
        volumes = [s for s in self.series if s.is_volume]
        if volumes:
            # max() keeps the first of equals
            return max(volumes, key=lambda s: (rank(s.kind, s.modality), s.voxels))
        raise self._nothing_to_load()

    def _not_2d(self, chosen: SeriesInfo) -> SeriesInfo:
        if chosen.slices >= 2 or chosen.components != 1:
            return chosen  # a colour series is refused with its own reason when read
        volumes = [
            f"{i} ({s.description or s.uid})" for i, s in enumerate(self.series) if s.is_volume
        ]
        raise VolumeLoadError(
            self.folder,
            f"series {self.series.index(chosen)} is a single {chosen.dims[0]}x{chosen.dims[1]} "
            "2-D image, not a volume (a volume needs at least 2 slices); "
            + (f"the 3-D series here: {', '.join(volumes)}" if volumes else "the folder holds none"),
        )

    def _nothing_to_load(self) -> VolumeLoadError:
        if self.files_seen == 0:
            return VolumeLoadError(self.folder, "the folder is empty: no file in it or below it")
        if not self.series:
            reasons = sorted({u.reason for u in self.unreadable})
            volumes = [str(u.path.relative_to(self.folder)) for u in self.unreadable if format_of(u.path)]
            hint = f"; it holds volume files to open one by one: {_first_three(volumes)}" if volumes else ""
            return VolumeLoadError(
                self.folder,
                f"no DICOM image found: none of the {self.files_seen} file(s) is a readable DICOM "
                f"image ({_first_three(reasons)}){hint}",
            )
        scalar = [s for s in self.series if s.components == 1]
        largest = max(scalar or self.series, key=lambda s: s.voxels)
        try:
            check_shape(
                self.folder, largest.dims, largest.components, largest.photometric, opened="folder"
            )
        except VolumeLoadError as exc:
            return VolumeLoadError(
                self.folder, f"{exc.reason} (the largest of the {len(self.series)} series found)"
            )
        raise AssertionError("a series that passes check_shape is a volume")


def _series(first: DicomHeader, files: Sequence[Path], slices: int) -> SeriesInfo:
    return SeriesInfo(
        uid=first.uid,
        description=first.description,
        modality=first.modality,
        dims=(first.size[0], first.size[1], slices),
        files=tuple(files),
        components=first.components,
        pixel_id=first.pixel_id,
        photometric=first.photometric,
        kind=first.kind,
    )


def series_of_file(path: Path) -> SeriesInfo:
    """One DICOM file as a series of its own (a multi-frame file, or a single 2-D slice)."""
    header = read_header(path)
    return _series(header, [path], header.size[2])


def _group_headers(headers: list[DicomHeader]) -> list[SeriesInfo]:
    """Series from single-file headers: same UID, orientation, image size and kind (a localizer
    is not stacked with the images of its series); sorted along the
    slice normal. A multi-frame file is a series of its own. Slices = distinct positions, so a
    series with repeated positions (4-D: several volumes) is not counted as thicker than it is,
    and files without a position count as one slice (nothing says how to stack them)."""
    groups: dict[tuple, list[DicomHeader]] = {}
    for h in headers:
        orient = tuple(np.round(h.orientation, 3)) if h.orientation and len(h.orientation) == 6 else ()
        key = (h.uid, orient, h.size[:2], h.components, h.kind, h.path if h.size[2] > 1 else None)
        groups.setdefault(key, []).append(h)
    out = []
    for members in groups.values():
        first = members[0]
        if first.size[2] > 1 or len(members) == 1:
            out.append(_series(first, [first.path], first.size[2]))
            continue
        if first.orientation and len(first.orientation) == 6 and all(m.position for m in members):
            normal = np.cross(first.orientation[:3], first.orientation[3:])
            depth = {m.path: float(np.dot(m.position, normal)) for m in members}
            members.sort(key=lambda m: (depth[m.path], m.instance))
            slices = len({round(d, 3) for d in depth.values()})
        else:  # without positions there is no slice geometry: images, not a volume
            members.sort(key=lambda m: (m.instance, m.path.name))
            slices = 1
        out.append(_series(first, [m.path for m in members], slices))
    return out


def _gdcm_first_series(directory: Path) -> list[Path]:
    """The files of the first series GDCM's header scanner finds in ``directory`` (not below it),
    sorted by position; empty when the scanner fails on some file there."""
    try:
        with quiet_itk(), quiet_native_stderr():
            names = sitk.ImageSeriesReader.GetGDCMSeriesFileNames(str(directory))
    except RuntimeError:
        return []
    return [Path(n) for n in names]


def scan_dicom(folder: str | Path, *, progress: ProgressCallback | None = None) -> DicomScan:
    """Every DICOM series in ``folder`` and below it, plus the files that could not be read.

    Returns a :class:`DicomScan`: a sequence of :class:`SeriesInfo` (UID, description, modality,
    dims, files in slice order), ordered by the path of their first file, with
    ``.unreadable`` listing each skipped file with its reason. Never raises for a bad file.

    Examples
    --------
    >>> scan = scan_dicom("dicom/folder/")                       # doctest: +SKIP
    >>> [(s.modality, s.dims) for s in scan]                      # doctest: +SKIP
    [('CT', (512, 512, 275)), ('SR', (1, 1, 1))]
    >>> volume = fcvr_vtk.load(scan, series=0)                     # doctest: +SKIP
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise VolumeLoadError(folder, "not a folder" if folder.exists() else "no such folder")
    by_dir: dict[Path, list[Path]] = {}
    found, unlisted = files_below(folder)
    for p in found:
        by_dir.setdefault(p.parent, []).append(p)
    total = sum(len(v) for v in by_dir.values())
    done = 0
    series: list[SeriesInfo] = []
    headers: list[DicomHeader] = []
    unreadable = [UnreadableFile(p, reason) for p, reason in unlisted]
    reader = sitk.ImageFileReader()
    for directory, files in by_dir.items():
        listed = _gdcm_first_series(directory)
        if listed:
            first = read_header(listed[0], reader)
            if first.position is None and len(listed) > 1:
                # GDCM stacks images without ImagePositionPatient too: leave them to
                # _group_headers, which lists them as 2-D images
                listed = []
            else:
                slices = len(listed) if first.size[2] == 1 else first.size[2]
                series.append(_series(first, listed, slices))
                done += len(listed)
                if progress:
                    progress(done, total, "scan")
        taken = set(listed)
        for p in files:
            if p in taken:
                continue
            try:
                headers.append(read_header(p, reader))
            except VolumeLoadError as exc:
                unreadable.append(UnreadableFile(p, exc.reason))
            done += 1
            if progress:
                progress(done, total, "scan")
    series += _group_headers(headers)
    series.sort(key=lambda s: str(s.files[0]))
    return DicomScan(folder, tuple(_unique_uids(series)), tuple(unreadable), total)


def _first_three(items: list[str]) -> str:
    return "; ".join(items[:3]) + ("; ..." if len(items) > 3 else "")


def _unique_uids(series: list[SeriesInfo]) -> list[SeriesInfo]:
    """Suffix ``#2``, ``#3`` ... to UIDs shared by several series (e.g. a 3-plane localizer), so
    that ``series=UID`` names exactly one."""
    seen: dict[str, int] = {}
    out = []
    for s in series:
        n = seen[s.uid] = seen.get(s.uid, 0) + 1
        out.append(s if n == 1 else dataclasses.replace(s, uid=f"{s.uid}#{n}"))
    return out

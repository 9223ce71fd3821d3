"""Turn what a hospital hands over into a :class:`~fcvr_vtk.Volume`: a DICOM folder or file, NRRD,
NIfTI, MetaImage or VTK image data — or say precisely why not (:class:`~fcvr_vtk.VolumeLoadError`).

See ``docs/loading.md`` for the decisions (4-D data, NaN voxels, the memory budget).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

from ..errors import VolumeLoadError
from ..volume import Volume
from .budget import ENV_VAR, default_memory_budget, resolve_budget
from .checks import LoadWarning, finish
from .dicom_read import read_series
from .dicom_scan import DicomScan, SeriesInfo, UnreadableFile, scan_dicom, series_of_file
from .files import format_of, read_sitk_file
from .image import ProgressCallback
from .vti import read_vti

log = logging.getLogger(__name__)

__all__ = [
    "load",
    "scan_dicom",
    "DicomScan",
    "SeriesInfo",
    "UnreadableFile",
    "LoadWarning",
    "ProgressCallback",
    "default_memory_budget",
    "ENV_VAR",
]


def load(
    path: str | Path | DicomScan,
    series: str | int | None = None,
    *,
    memory_budget: int | str | None = None,
    progress: ProgressCallback | None = None,
    raw_grid: bool = False,
) -> Volume:
    """Load a volume from a DICOM folder or file, NRRD/NHDR, NIfTI (.nii, .nii.gz), MetaImage
    (.mha, .mhd) or VTK image data (.vti).

    Parameters
    ----------
    path : str, Path or DicomScan
        A folder (searched recursively for DICOM series), a file, or the result of
        :func:`scan_dicom` (which saves scanning the folder again).
    series : str or int, optional
        For a DICOM folder: a series UID or an index into :func:`scan_dicom`'s list. By default
        the largest 3-D scalar image series (CT, MR, PT, NM, US before other images, images
        before derived objects such as SEG, RT dose, secondary captures and localizers).
    memory_budget : int or str, optional
        Most bytes the volume may take (``4G``, ``512M`` or a number), checked from the header
        before any voxel is read. Default: ``$FCVR_MEMORY_BUDGET``, else half the machine's RAM.
    progress : callable, optional
        ``progress(done, total, stage)`` with stage ``"scan"`` (files looked at) or ``"read"``
        (slices read).
    raw_grid : bool
        Keep a sheared or unevenly spaced grid as stored (the shear dropped, the mean slice gap)
        instead of resampling it onto a regular grid in patient space (the default; see
        ``docs/loading.md``). ``metadata["grid"]`` says what was measured and done.

    Returns
    -------
    Volume
        Values in physical units (DICOM rescale applied: HU for CT), oriented in LPS patient
        space. ``metadata["warnings"]`` lists what the user should know (each also issued as a
        :class:`LoadWarning`): uneven or missing slices, 4-D data of which the first volume was
        taken, NaN/Inf voxels (counted in ``metadata["nonfinite_count"]``; kept in ``array``,
        replaced below the data minimum in ``finite_array()`` which rendering uses).
        Patient identifiers are in ``volume.identity`` only.

    Raises
    ------
    VolumeLoadError
        Naming the file or folder and the reason: nothing readable, a single 2-D slice, a
        truncated or corrupt file, a colour image, 5-D data, no finite voxel.
    MemoryBudgetError
        The volume would exceed the memory budget.

    Examples
    --------
    >>> import fcvr_vtk as fc
    >>> volume = fc.load(fc.sample_path("ct-abdomen"))
    >>> volume.dimensions, volume.spacing
    ((122, 101, 112), (3.0, 3.0, 3.0))
    >>> fc.load("dicom/folder/", series=1)           # doctest: +SKIP
    """
    start = time.perf_counter()
    budget = resolve_budget(memory_budget)
    messages: list[str] = []
    found = path if isinstance(path, DicomScan) else None
    path = found.folder if found else Path(path)
    if found or path.is_dir():
        found = found or scan_dicom(path, progress=progress)
        chosen = found.select(series)
        volume = read_series(chosen, path, budget=budget, progress=progress, messages=messages, raw_grid=raw_grid)
        volume.metadata["series_index"] = found.series.index(chosen)
    elif not path.is_file():
        raise VolumeLoadError(
            path, "not a file or folder (a device or pipe)" if path.exists() else "no such file or folder"
        )
    elif series is not None:
        raise VolumeLoadError(path, "series= selects a series in a DICOM folder; this is a file")
    elif format_of(path) == "VTK XML image":
        volume = read_vti(path, budget=budget, progress=progress, messages=messages, raw_grid=raw_grid)
    elif format_of(path):
        volume = read_sitk_file(path, budget=budget, progress=progress, messages=messages, raw_grid=raw_grid)
    else:
        volume = _load_dicom_file(path, budget, progress, messages, raw_grid)
    volume.metadata.setdefault("source", str(path))
    volume = finish(volume, messages, path)
    log.info(
        "loaded %s: %s %s, %s in %.3f s",
        path,
        "x".join(map(str, volume.dimensions)),
        volume.dtype,
        volume.metadata["format"],
        time.perf_counter() - start,
    )
    return volume


def _load_dicom_file(
    path: Path, budget: int, progress: ProgressCallback | None, messages: list[str], raw_grid: bool
) -> Volume:
    """A file without a known suffix: a DICOM file (multi-frame for a volume), else any format
    ITK recognises by content."""
    try:
        one = series_of_file(path)
    except VolumeLoadError as exc:
        if exc.reason.startswith("not a DICOM file"):
            return read_sitk_file(path, budget=budget, progress=progress, messages=messages, raw_grid=raw_grid)
        raise
    return read_series(one, path.parent, budget=budget, progress=progress, messages=messages, raw_grid=raw_grid)

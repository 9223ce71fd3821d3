"""What a ``--report`` (and anything else a command records) says about its input and output.

Hospital exports often name a folder or file after the patient (``SURNAME^GIVEN_ID/``), so a
report names its input by format, dimensions and a hash of the voxels, which identifies the
data without naming anyone; file paths appear only with ``--report-paths``.
"""

from __future__ import annotations

import argparse
import hashlib
from pathlib import Path
from typing import Any

from ..volume import Volume


def add_report_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """``--report OUT.json`` (writes ``what``) and ``--report-paths``."""
    parser.add_argument("--report", type=Path, metavar="OUT.json", help=f"write {what}")
    parser.add_argument(
        "--report-paths",
        action="store_true",
        help="name the input and output files in the report (by default it names the input by "
        "format, dimensions and voxel hash only: paths often carry the patient's name)",
    )


def voxel_hash(volume: Volume) -> str:
    """SHA-256 of the voxels as loaded, with their type and shape (the same scan loaded from any
    copy or format gives the same hash)."""
    h = hashlib.sha256(f"{volume.dtype.str} {volume.array.shape}\n".encode())
    h.update(memoryview(volume.array).cast("B"))
    return h.hexdigest()


def input_record(volume: Volume, path: Path | None, paths: bool) -> dict[str, Any]:
    """The report's ``input``: format, dimensions and voxel hash; with ``paths`` also the path."""
    record: dict[str, Any] = {
        "format": volume.metadata.get("format", ""),
        "dimensions": list(volume.dimensions),
        "voxels_sha256": voxel_hash(volume),
    }
    if paths and path is not None:
        record["path"] = str(path)
    return record

"""``fcvr info PATH|--sample NAME [--series S] [--json]``: what a scan holds, without identifiers.

Prints dimensions, spacing, origin, direction, data type, value range, modality, number of files,
the grid (shear angle, slice spacing variation, resampled or not), the DICOM series found (UID, description, modality, slices, dims), unreadable files and warnings.
Patient identifiers are never read into the output: only ``Volume.metadata`` (which holds none)
and the geometry are printed.
"""

from __future__ import annotations

import argparse
import json
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ..io import DicomScan, LoadWarning, load, scan_dicom
from ..volume import Volume
from .progress import terminal_progress
from .source import add_source_arguments, series_argument, source_path


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("info", help="describe a scan: geometry, values, series, warnings")
    add_source_arguments(p, required=True)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p


def describe(volume: Volume, scan: DicomScan | None) -> dict[str, Any]:
    """The report as plain data (what ``--json`` prints)."""
    meta = {k: v for k, v in volume.metadata.items() if k not in ("warnings", "source")}
    lo, hi = volume.value_range
    report: dict[str, Any] = {
        "path": volume.metadata.get("source", ""),
        "format": meta.pop("format", ""),
        "dims": list(volume.dimensions),
        "spacing": [round(s, 6) for s in volume.spacing],
        "origin": [round(o, 4) for o in volume.origin],
        "direction": [[round(float(x), 6) for x in row] for row in volume.direction],
        "axes": axis_letters(volume.direction),
        "mirrored": volume.mirrored,
        "dtype": str(volume.dtype),
        "value_range": [lo, hi],
        "modality": volume.modality,
        "files": meta.pop("files", 1),
        "metadata": meta,
        "warnings": list(volume.metadata.get("warnings", [])),
    }
    if scan is not None:
        report["series"] = [s.to_dict() for s in scan]
        report["selected_series"] = meta.pop("series_index", None)
        report["unreadable"] = [
            {"file": str(u.path.relative_to(scan.folder)), "reason": u.reason} for u in scan.unreadable
        ]
    return report


def axis_letters(direction) -> str:
    """Where the i, j, k axes point, one patient-direction letter each (the nearest of L/R, P/A,
    S/I in LPS): ``"LPS"`` for an axial scan stored the DICOM way, ``"RPS"`` mirrored along i."""
    out = ""
    for column in np.asarray(direction, float).T:
        world = int(np.abs(column).argmax())
        out += ("LR", "PA", "SI")[world][int(column[world] < 0)]
    return out


def _vector(v) -> str:
    return " ".join(f"{x:g}" for x in v)


def _plain(value: Any) -> str:
    if isinstance(value, dict):
        return ", ".join(f"{k} {_plain(v)}" for k, v in value.items())
    if isinstance(value, list):
        return "; ".join(_plain(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def _grid(g: dict[str, Any]) -> str:
    """``metadata["grid"]`` in words: what was done, then what was measured."""
    if g["resampled"]:
        done = (
            f"resampled onto a regular grid ({', '.join(g['irregular'])}) from "
            f"{' x '.join(map(str, g['source_dims']))} stored voxels"
        )
    else:
        done = "as stored" + (f" although {', '.join(g['irregular'])} (raw grid)" if g.get("irregular") else "")
    return f"{done}; shear {g['shear_deg']:g}°, slice spacing varies {100 * g['spacing_variation']:.3g} %"


def _kind(kind: str) -> str:
    """A derived object's kind in brackets before its description; nothing for an image."""
    return "" if kind == "image" else f"[{kind}] "


def report_text(r: dict[str, Any]) -> str:
    """The report as the lines `fcvr info` prints (also the window's metadata panel)."""
    lines = [
        f"path:        {r['path']}",
        f"format:      {r['format']}",
        f"dimensions:  {' x '.join(map(str, r['dims']))}",
        f"spacing:     {_vector(r['spacing'])} mm",
        f"origin:      {_vector(r['origin'])} mm (LPS)",
        "direction:   "  # the matrix's columns: where the i, j, k axes point in LPS
        + "  ".join(f"{axis}: ({_vector(col)})" for axis, col in zip("ijk", zip(*r["direction"]))),
        f"axes:        {' '.join(f'{a}->{c}' for a, c in zip('ijk', r['axes']))}"
        + (" (a mirrored grid: left-handed)" if r["mirrored"] else ""),
        f"data type:   {r['dtype']}",
        f"value range: {r['value_range'][0]:g} .. {r['value_range'][1]:g}",
        f"modality:    {r['modality'] or '-'}",
        f"files:       {r['files']}",
    ]
    lines += [
        f"{k + ':':<12} {_grid(v) if k == 'grid' else _plain(v)}"
        for k, v in r["metadata"].items()
        if k != "series_uid"
    ]
    if "series" in r:
        lines.append(f"series ({len(r['series'])}):")
        for i, s in enumerate(r["series"]):
            mark = "*" if i == r["selected_series"] else " "
            lines.append(
                f" {mark}{i:3d}  {s['modality'] or '-':6} {s['slices']:5d} slices  "
                f"{'x'.join(map(str, s['dims'])):>14}  {_kind(s['kind'])}{s['description'] or '-'}  {s['uid']}"
            )
        if r["unreadable"]:
            lines.append(f"unreadable files ({len(r['unreadable'])}):")
            lines += [f"  {u['file']}: {u['reason']}" for u in r["unreadable"]]
    lines += [f"warning: {w}" for w in r["warnings"]]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    path = source_path(args)
    progress = terminal_progress()
    scan = scan_dicom(path, progress=progress) if Path(path).is_dir() else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LoadWarning)  # they are part of the report below
        volume = load(scan or path, series_argument(args), progress=progress, raw_grid=args.raw_grid)
    report = describe(volume, scan)
    print(json.dumps(report, indent=2) if args.json else report_text(report))
    return 0


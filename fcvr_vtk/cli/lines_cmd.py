"""``fcvr lines``: contours and suggestive contours of the focus isosurface to a .vtp file.

    fcvr lines (PATH | --sample NAME) [--iso V] [--azimuth A --elevation E] [--kinds ...]
               [--mode full|interactive] -o OUT.vtp [--report OUT.json]

The report holds, per kind, the number of polylines and points and the total length (mm), and the
seconds of the view-independent and view-dependent stages.
"""

from __future__ import annotations

import argparse
import errno
import json
import os
from pathlib import Path

from ..lines import KINDS, MODES, LineExtractor
from ..lines.compare import pieces
from ..lines.extract import MIN_ANGLE_DEG, MIN_STRENGTH
from ..initial_scene import initial_scene
from ..scene import Focus, Lines, SceneCamera
from .output import check_output, write_output
from .report import add_report_arguments, input_record
from .source import add_source_arguments, load_source, source_path
from .values import CAMERA_ANGLE_FLAGS, add_field_flags, number, scene_value


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("lines", help="extract contours / suggestive contours to a .vtp file")
    add_source_arguments(p, required=True)
    p.add_argument(
        "--iso", type=scene_value(Focus, "iso"), metavar="V", help="isovalue (default: the preset's)"
    )
    add_field_flags(p, CAMERA_ANGLE_FLAGS, {"--azimuth": 0.0, "--elevation": 0.0})
    p.add_argument("--zoom", type=scene_value(SceneCamera, "zoom"), default=1.0, metavar="Z")
    p.add_argument("--parallel", action="store_true", help="parallel projection")
    p.add_argument(
        "--kinds",
        nargs="+",
        choices=KINDS,
        default=list(KINDS),
        metavar="KIND",
        help=f"line kinds: {', '.join(KINDS)} (default: both)",
    )
    p.add_argument("--mode", choices=MODES, default="full")
    add_field_flags(
        p,
        (
            ("--min-angle", Lines, "min_angle_deg", "DEG",
             "suggestive contours: least angle between view and surface (θ_c)"),
            ("--min-strength", Lines, "min_strength", "S",
             "suggestive contours: least D_w κ_r · ℓ², ℓ = half the box diagonal (t_d)"),
        ),
        {"--min-angle": MIN_ANGLE_DEG, "--min-strength": MIN_STRENGTH},
    )
    p.add_argument(
        "--sigma",
        type=number(lo=0.0),
        metavar="MM",
        help="scale of the derivatives in mm (default: from the scan's noise level; 0: none)",
    )
    p.add_argument(
        "--threads",
        type=number(lo=1, integer=True),
        metavar="N",
        help="worker threads (default: all CPUs)",
    )
    p.add_argument("-o", "--output", type=Path, required=True, metavar="OUT.vtp")
    add_report_arguments(p, "counts, lengths, timings")
    return p


def _iso(args: argparse.Namespace, volume) -> float:
    """``--iso``, else the focus isovalue the scan opens with in ``fcvr open`` / ``fcvr render``."""
    if args.iso is not None:
        return args.iso
    return initial_scene(volume, sample=args.sample).focus.iso


def summary(lines, extractor: LineExtractor, kinds) -> dict:
    """Counts and lengths per kind and the stage timings (the ``--report`` content)."""
    import numpy as np

    kind = np.asarray(lines.cell_data["kind"])
    report = {"kinds": {}}
    for code, name in enumerate(KINDS):
        if name not in kinds:
            continue
        a, b = pieces(lines, code)
        ids = np.flatnonzero(kind == code)
        report["kinds"][name] = {
            "polylines": int(len(ids)),
            "segments": int(len(a)),
            "length_mm": float(np.linalg.norm(b - a, axis=1).sum()),
        }
    report["points"] = int(lines.n_points)
    report["faces"] = int(len(extractor.surface.faces))
    report.update({k: round(v, 6) for k, v in extractor.timings.items()})
    if extractor.surface.empty_reason:
        report["empty_reason"] = extractor.surface.empty_reason
    return report


def write_vtp(lines, path: Path) -> None:
    """Write polylines as VTK XML PolyData; ``OSError`` when VTK's writer fails (it only logs)."""
    from vtkmodules.vtkCommonMisc import vtkErrorCode
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    writer = vtkXMLPolyDataWriter()
    writer.AddObserver("ErrorEvent", lambda *_: None)  # reported below instead of printed
    writer.SetFileName(str(path))
    writer.SetInputData(lines)
    if not writer.Write() or writer.GetErrorCode():
        if writer.GetErrorCode() == vtkErrorCode.OutOfDiskSpaceError:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        raise OSError(errno.EIO, f"VTK's writer failed ({vtkErrorCode.GetStringFromErrorCode(writer.GetErrorCode())})")


def run(args: argparse.Namespace) -> int:
    check_output(args.output, (".vtp",))
    check_output(args.report, flag="--report")
    volume = load_source(args, "lines")
    iso = _iso(args, volume)
    camera = SceneCamera(
        azimuth=args.azimuth, elevation=args.elevation, zoom=args.zoom, parallel=args.parallel
    )
    extractor = LineExtractor(volume, iso, threads=args.threads, sigma=args.sigma)
    lines = extractor.extract(
        camera, args.kinds, args.mode, min_angle_deg=args.min_angle, min_strength=args.min_strength
    )
    if extractor.surface.empty_reason:
        print(f"fcvr lines: warning: no lines: {extractor.surface.empty_reason}")
    write_output(args.output, lambda p: write_vtp(lines, p))
    report = summary(lines, extractor, args.kinds)
    report.update(iso=iso, camera=camera.to_dict(), mode=args.mode, threads=extractor.threads)
    report["input"] = input_record(volume, source_path(args), args.report_paths)
    if args.report_paths:
        report["output"] = str(args.output)
    counts = ", ".join(
        f"{k}: {v['polylines']} polylines, {v['length_mm']:.0f} mm"
        for k, v in report["kinds"].items()
    )
    print(
        f"{args.output}: {counts} (view-independent {report['view_independent_s']:.3f} s, "
        f"view-dependent {report['view_dependent_s'] * 1000:.1f} ms)"
    )
    if args.report is not None:
        text = json.dumps(report, indent=1) + "\n"
        write_output(args.report, lambda p: p.write_text(text, encoding="utf-8"))
    return 0

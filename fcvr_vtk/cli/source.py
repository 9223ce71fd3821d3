"""The input arguments shared by every sub-command that reads a scan."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from ..errors import FcvrError
from ..samples import sample_path
from ..volume import Volume


def add_source_arguments(parser: argparse.ArgumentParser, required: bool = True) -> None:
    """``PATH | --sample NAME``, ``--series S`` and ``--raw-grid``."""
    parser.add_argument("path", nargs="?", type=Path, help="DICOM folder or volume file")
    parser.add_argument("--sample", metavar="NAME", help="an embedded sample (see `fcvr samples`)")
    parser.add_argument(
        "--series", metavar="S", help="DICOM series: its UID or its index in `fcvr info`"
    )
    parser.add_argument(
        "--raw-grid", action="store_true",
        help="keep a sheared (gantry tilt) or unevenly spaced grid as stored instead of resampling it",
    )
    parser.set_defaults(_source_required=required)


def source_path(args: argparse.Namespace) -> Path | None:
    """The path the user named, or the embedded sample's file."""
    if args.path is not None and args.sample:
        raise FcvrError("give either a PATH or --sample, not both")
    if args.sample:
        return sample_path(args.sample)
    if args.path is None and args._source_required:
        raise FcvrError("no input: give a PATH or --sample NAME (see `fcvr samples`)")
    return args.path


def series_argument(args: argparse.Namespace) -> str | int | None:
    """``--series`` as an index when it is a small integer (a negative one is refused as an
    index too: no UID starts with '-'), else as a UID string."""
    s = args.series
    if s is None:
        return None
    return int(s) if s.removeprefix("-").isdigit() and len(s) < 6 else s


def load_source(args: argparse.Namespace, command: str) -> Volume:
    """Load the scan the arguments name (with a progress bar on a terminal), printing each load warning (uneven slices, 4-D data,
    NaN voxels) as one ``fcvr COMMAND: warning: ...`` line on stderr instead of as a Python
    warning with its source line; they stay in ``volume.metadata["warnings"]``."""
    from ..io import LoadWarning, load
    from .progress import terminal_progress

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LoadWarning)
        volume = load(
            source_path(args), series=series_argument(args), progress=terminal_progress(), raw_grid=args.raw_grid
        )
    for text in volume.metadata.get("warnings", []):
        print(f"fcvr {command}: warning: {text}", file=sys.stderr)
    return volume

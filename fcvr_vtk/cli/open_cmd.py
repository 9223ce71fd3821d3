"""``fcvr open [PATH | --sample NAME]``: the desktop window (or a PNG when there is no display)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..samples import default_sample
from .output import check_output, write_output
from .source import add_source_arguments, load_source

FALLBACK_SIZE = (768, 768)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("open", help="open a scan in the desktop window")
    add_source_arguments(p, required=False)
    p.add_argument("--preset", help="scene preset (default: the sample's, else by modality)")
    p.add_argument(
        "--png", type=Path, help="where to write the image when no display is available"
    )
    return p


def has_display() -> bool:
    if sys.platform != "linux":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def run(args: argparse.Namespace) -> int:
    from .. import render_image
    from ..initial_scene import choose_preset, initial_scene

    if args.path is None and not args.sample:
        args.sample = default_sample().name
    out = args.png or Path(f"fcvr-{args.sample or 'scan'}.png")
    if not has_display():
        check_output(out, (".png",), "--png")
    volume = load_source(args, "open")
    scene = initial_scene(volume, preset=args.preset, sample=args.sample)
    if not has_display():
        result = render_image(volume, scene, size=FALLBACK_SIZE)
        write_output(out, result.save)
        print(f"fcvr open: no display available; rendered the scan to {out.resolve()} instead")
        return 0
    from fcvr_app.launch import open_window  # Qt is imported only here

    return open_window(volume, scene, choose_preset(volume, args.preset, args.sample))

"""``fcvr open [PATH | --sample NAME] [--session S] [--screenshot OUT.png [--quit]]``: the desktop
window (or a PNG when there is no display).

``--session`` opens a saved session (its scan unless PATH names another); ``--screenshot``
saves a picture of the whole main window once it has drawn its first frame, and ``--quit``
then closes it (for docs and smoke tests). Every name and the session file are checked before
anything is loaded.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..errors import FcvrError
from ..samples import default_sample
from .output import check_output, write_output
from .source import add_source_arguments, load_source, source_path

FALLBACK_SIZE = (768, 768)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("open", help="open a scan in the desktop window")
    add_source_arguments(p, required=False)
    p.add_argument("--preset", help="scene preset (default: the sample's, else by modality)")
    p.add_argument("--session", type=Path, metavar="S", help="a session saved from the window")
    p.add_argument(
        "--screenshot", type=Path, metavar="OUT.png",
        help="save a picture of the main window once it has drawn (needs a display)",
    )
    p.add_argument("--quit", action="store_true", help="close the window after --screenshot")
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
    from ..session import read_session

    if args.quit and args.screenshot is None:
        raise FcvrError("--quit closes the window after --screenshot: give --screenshot OUT.png too")
    check_output(args.screenshot, (".png",), "--screenshot")
    if args.screenshot is not None and not has_display():
        raise FcvrError("--screenshot needs a display (run it under xvfb-run on a headless machine)")
    session = read_session(args.session) if args.session is not None else None
    if session is not None and args.path is None and not args.sample:
        if session.data_path is None:
            raise FcvrError(f"{args.session}: the session names no scan; give a PATH")
        args.path, args.series = session.data_path, args.series or session.series_uid
    if args.path is None and not args.sample:
        args.sample = default_sample().name
    out = args.png or Path(f"fcvr-{args.sample or 'scan'}.png")
    if not has_display():
        check_output(out, (".png",), "--png")
    volume = load_source(args, "open")
    source = source_path(args)  # an embedded sample's file too: its sessions can name it
    if session is not None:
        scene, preset = session.scene, session.preset
    else:
        scene = initial_scene(volume, preset=args.preset, sample=args.sample)
        preset = choose_preset(volume, args.preset, args.sample)
    if not has_display():
        result = render_image(volume, scene, size=FALLBACK_SIZE)
        write_output(out, result.save)
        print(f"fcvr open: no display available; rendered the scan to {out.resolve()} instead")
        return 0
    from fcvr_app.launch import open_window  # Qt is imported only here

    return open_window(
        volume, scene, preset, source=source, session=session,
        screenshot=args.screenshot, quit_after=args.quit,
    )

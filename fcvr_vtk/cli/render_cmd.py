"""``fcvr render``: render a scan focus + context to a PNG, optionally with a JSON report."""

from __future__ import annotations

import argparse
import json
import logging
import statistics
import sys
from collections.abc import Callable
from pathlib import Path

from ..errors import FcvrError
from ..initial_scene import initial_scene
from ..scene import SHADING_MODELS, Adaptive, Focus, Sampling, Scene
from ..styles import apply_style, describe_style, style_names
from ..export import OUTPUT_SUFFIXES, check_turntable_output
from .lighting_args import add_lighting_arguments, apply_lighting
from .output import check_output, write_output
from .progress import terminal_progress
from .region_args import add_region_arguments, apply_region
from .report import add_report_arguments, input_record
from .source import add_source_arguments, load_source, source_path
from .values import CAMERA_ANGLE_FLAGS, FieldFlag, add_field_flags, scene_value

#: final-image renders timed for the report's median (after the first, compiling one)
TIMED_FRAMES = 3

log = logging.getLogger(__name__)

#: the flags that set one scene field as given
_VIEW_FLAGS: tuple[FieldFlag, ...] = (
    *CAMERA_ANGLE_FLAGS,
    ("--step", Sampling, "step", "S", "ray step in voxels"),
)
_ADAPTIVE_FLAGS: tuple[FieldFlag, ...] = (
    ("--ratio", Adaptive, "ratio", "R", "adaptive: high / low rate (>= 2)"),
    ("--dilation", Adaptive, "dilation", "K", "adaptive: k x k dilation (0, 3, 5...)"),
)


def _apply_field_flags(args: argparse.Namespace, scene: Scene) -> None:
    """Set the scene field of every table flag given on the command line."""
    for flag, section, field, _, _ in _VIEW_FLAGS + _ADAPTIVE_FLAGS:
        value = getattr(args, flag[2:])
        if value is not None:
            setattr(getattr(scene, section._section), field, value)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("render", help="render a scan focus + context to a PNG")
    add_source_arguments(p, required=True)
    p.add_argument(
        "--iso", type=scene_value(Focus, "iso"), metavar="V", help="focus isovalue in data units"
    )
    p.add_argument(
        "--preset", metavar="P", help="scene preset (default: chosen for the scan, as by fcvr open)"
    )
    p.add_argument("--shading", choices=SHADING_MODELS, help="focus shading model")
    p.add_argument(
        "--size",
        type=int,
        nargs=2,
        metavar=("W", "H"),
        default=(512, 512),
        help="image size in pixels",
    )
    add_field_flags(p, _VIEW_FLAGS)
    p.add_argument(
        "--lines", metavar="KINDS", help="line drawings over the image: contours,suggestive"
    )
    p.add_argument(
        "--adaptive",
        action="store_true",
        help="image-space adaptive sampling: the image is the frame after a uniform high-rate "
        "one of the same view, sampled from its importance map; the report gets the "
        "detected / corrected / missed statistics against that frame",
    )
    add_field_flags(p, _ADAPTIVE_FLAGS)
    p.add_argument(
        "--diagnostics",
        type=Path,
        metavar="DIR",
        help="adaptive: write importance.png, rate.png and classification.png into DIR",
    )
    add_lighting_arguments(p)
    add_region_arguments(p)
    p.add_argument(
        "--style", metavar="NAME", help="an NPR style (see --list-styles), applied over the scene"
    )
    p.add_argument(
        "--list-styles", action="store_true", help="print the styles, one per line, name first"
    )
    p.add_argument("--scene", type=Path, metavar="FILE", help="a scene JSON file to start from")
    p.add_argument(
        "--turntable",
        type=int,
        metavar="N",
        help="a 360-degree turn about the superior axis in N frames: -o OUT.mp4 or OUT.gif "
        "(an animation), or OUT.png (OUT_0000.png, OUT_0001.png...)",
    )
    p.add_argument(
        "--fps", type=float, default=24.0, metavar="F", help="turntable: frames per second (24)"
    )
    p.add_argument(
        "--transparent",
        action="store_true",
        help="a transparent background (PNG with alpha) instead of black",
    )
    p.add_argument("-o", "--output", type=Path, metavar="OUT.png")
    add_report_arguments(p, "parameters and timings")
    return p


def _scene(args: argparse.Namespace, volume, scene: Scene | None) -> Scene:
    """The scene file's ``scene``, else the scan's initial scene (as ``fcvr open`` picks it),
    then flags."""
    if scene is not None:
        if args.preset is not None:
            scene.update_from(initial_scene(volume, args.preset), keep_camera=True)
    else:
        scene = initial_scene(volume, args.preset, args.sample)
    if args.style is not None:
        apply_style(scene, args.style)
    if args.iso is not None:
        lo, hi = volume.value_range
        if not lo <= args.iso <= hi:
            raise FcvrError(f"--iso {args.iso:g} lies outside the data range [{lo:g}, {hi:g}]")
        scene.focus.iso = args.iso
    if args.shading is not None:
        scene.focus.shading = args.shading
    if args.adaptive:
        scene.adaptive.enabled = True
    elif args.ratio is not None or args.dilation is not None or args.diagnostics is not None:
        raise FcvrError("--ratio, --dilation and --diagnostics need --adaptive")
    _apply_field_flags(args, scene)
    apply_lighting(args, scene)
    apply_region(args, scene, volume)
    if args.lines:
        kinds = {k.strip() for k in args.lines.split(",") if k.strip()}
        unknown = kinds - {"contours", "suggestive"}
        if unknown:
            raise FcvrError(
                f"--lines takes contours and/or suggestive, got {', '.join(sorted(unknown))}"
            )
        scene.lines.contours = "contours" in kinds
        scene.lines.suggestive = "suggestive" in kinds
    return scene


def _check_output(args: argparse.Namespace) -> tuple[int, int]:
    """The image size, after checking it, the style and the output names before anything is
    loaded."""
    if args.output is None:
        raise FcvrError("fcvr render needs -o OUT.png (or --list-styles)")
    if args.style is not None and args.style not in style_names():
        raise FcvrError(
            f"unknown style {args.style!r}; fcvr render --list-styles prints the styles"
        )
    width, height = args.size
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise FcvrError(f"--size must be between 16 and 8192 pixels, got {width} {height}")
    if args.turntable is not None:
        if args.adaptive or args.diagnostics is not None or args.report is not None:
            raise FcvrError("--turntable takes no --adaptive, --diagnostics or --report")
        check_turntable_output(args.output, args.turntable, (width, height), args.transparent)
        check_output(args.output, OUTPUT_SUFFIXES)
        return width, height
    check_output(args.output, (".png",))
    check_output(args.report, flag="--report")
    if args.diagnostics is not None and not args.diagnostics.is_dir():
        raise FcvrError(f"--diagnostics {args.diagnostics}: there is no such folder")
    return width, height


def _write(path: Path, write: Callable[[Path], None]) -> None:
    write_output(path, write)
    print(f"fcvr render: wrote {path}")


def _turntable(args: argparse.Namespace, volume, scene: Scene, size: tuple[int, int]) -> int:
    from ..export import Turntable

    bar = terminal_progress()
    turntable = Turntable(
        volume, scene, args.output, args.turntable, size, fps=args.fps, transparent=args.transparent
    )
    written = turntable.run(None if bar is None else lambda done, total: bar(done, total, "turn"))
    for warning in turntable.images.warnings:
        print(f"fcvr render: warning: {warning}", file=sys.stderr)
    shown = f"{written[0]} ... {written[-1].name}" if len(written) > 1 else f"{written[0]}"
    print(f"fcvr render: wrote {shown}")
    return 0


def run(args: argparse.Namespace) -> int:
    from ..offscreen import gl_capabilities
    from ..render import OffscreenRenderer
    from ..render.scene_lines import scene_lines

    if args.list_styles:
        for name in style_names():
            print(f"{name}\t{describe_style(name)}")
        return 0
    width, height = _check_output(args)
    path = source_path(args)
    from_file = None if args.scene is None else Scene.from_file(args.scene)  # before the load
    volume = load_source(args, "render")
    scene = _scene(args, volume, from_file)
    if args.turntable is not None:
        return _turntable(args, volume, scene, (width, height))
    adaptive = None
    with OffscreenRenderer(volume, scene, (width, height)) as renderer:
        renderer.set_lines(scene_lines(volume, scene, width / height))
        if scene.adaptive.enabled:
            from ..render.adaptive_check import adaptive_frame

            adaptive = adaptive_frame(renderer)
            result = adaptive.result
        else:
            result = renderer.render(layers=False)
        frames = renderer.time_frames(TIMED_FRAMES)

    log.info(
        "focus iso %g, %s shading; first frame %.3f s (with the shader build), median of %d "
        "frames %.3f s",
        scene.focus.iso,
        scene.focus.shading,
        result.stats["first_frame_s"],
        len(frames),
        statistics.median(frames),
    )
    for warning in result.warnings:
        print(f"fcvr render: warning: {warning}", file=sys.stderr)
    save = result.save
    if args.transparent:
        from ..export import straight_alpha
        from ..render.layers import write_png

        image = straight_alpha(result.rgba)
        save = lambda path: write_png(path, image)  # noqa: E731
    _write(args.output, save)
    if adaptive is not None and args.diagnostics is not None:
        from ..render.adaptive_check import diagnostic_images
        from ..render.layers import write_png

        for name, image in diagnostic_images(adaptive).items():
            _write(args.diagnostics / f"{name}.png", lambda p, im=image: write_png(p, im))
    if args.report is not None:
        report = {
            "input": input_record(volume, path, args.report_paths),
            "size": [width, height],
            "volume": {
                "dimensions": list(volume.dimensions),
                "spacing": list(volume.spacing),
                "dtype": str(volume.dtype),
                "value_range": list(volume.value_range),
            },
            "scene": scene.to_dict(),
            "gl_renderer": gl_capabilities().renderer,
            "first_frame_s": result.stats["first_frame_s"],
            "median_frame_s": statistics.median(frames),
            "frame_s": frames,
            "texture_bytes": result.stats["texture_bytes"],
            "volume_bytes": result.stats["volume_bytes"],
            "warnings": volume.metadata.get("warnings", []) + result.warnings,
        }
        if adaptive is not None:
            report["adaptive"] = {
                **adaptive.stats.to_dict(),
                "rmse_vs_uniform": adaptive.rmse,
                "important_pct": 100.0 * float(adaptive.importance.mean()),
            }
        if args.report_paths:
            report["output"] = str(args.output)
        text = json.dumps(report, indent=1) + "\n"
        _write(args.report, lambda p: p.write_text(text, encoding="utf-8"))
    return 0

"""A turntable: the scene turned through 360° about the patient's superior axis, as an
animated GIF (or a PNG sequence).

    python examples/turntable.py [--sample ct-abdomen] [--frames 36] [--style Canny] [-o turntable.gif]

One offscreen renderer draws every frame (the shader is compiled once); only the camera's
azimuth changes between frames, and the line drawings a style asks for are extracted for each
frame's own view, keeping the isosurface between frames.
"""

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np

import fcvr_vtk as fc


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", default="ct-abdomen")
    parser.add_argument("--frames", type=int, default=36)
    parser.add_argument("--fps", type=float, default=12.0)
    parser.add_argument("--size", type=int, nargs=2, default=(320, 320), metavar=("W", "H"))
    parser.add_argument("--style", default=None, help="a style name (fcvr render --list-styles)")
    parser.add_argument("-o", "--output", default="turntable.gif", help=".gif, or a folder for PNGs")
    args = parser.parse_args(argv)

    volume = fc.load(fc.sample_path(args.sample))
    scene = fc.initial_scene(volume, sample=args.sample)
    if args.style:
        fc.apply_style(scene, args.style)
    kinds = [k for k in ("contours", "suggestive") if getattr(scene.lines, k)]
    lines = fc.LineExtractor(volume, scene.focus.iso) if kinds else None
    start = scene.camera.azimuth
    frames = []
    with fc.OffscreenRenderer(volume, scene, tuple(args.size)) as renderer:
        for i in range(args.frames):  # the last frame is one step short of the first: a loop
            renderer.scene.camera.azimuth = start + 360.0 * i / args.frames
            if lines is not None:
                renderer.set_lines(lines.extract(renderer.scene.camera, kinds))
            frames.append(renderer.render(layers=False).image())
    out = Path(args.output)
    if out.suffix.lower() == ".gif":
        iio.imwrite(out, np.stack(frames), duration=1000.0 / args.fps, loop=0)
    else:
        out.mkdir(parents=True, exist_ok=True)
        for i, frame in enumerate(frames):
            iio.imwrite(out / f"frame_{i:04d}.png", frame)
    print(f"wrote {len(frames)} frames to {out}")


if __name__ == "__main__":
    try:
        main()
    except fc.FcvrError as exc:  # a bad path, series, style...: one line, exit status 1
        raise SystemExit(f"{__file__}: {exc}") from None

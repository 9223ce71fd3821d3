"""Image-space adaptive sampling (thesis §4.3): how each ray was sampled, and what it cost in
accuracy against the uniform high-rate image of the same view.

    python examples/adaptive_diagnostics.py [--sample ct-abdomen] [--ratio 4] [-o adaptive.png]

The first frame after a reset samples every ray at the high rate (the reference); the second
samples from the first one's importance map — rays through pixels that showed nothing march at
``1 / ratio`` of the rate and switch back when they find something. Writes the adaptive image
beside its sampling-rate view (red high rate, green corrected, blue low rate) and prints the
detected / corrected / missed shares of the significant pixels.
"""

import argparse

import numpy as np
from PIL import Image

import fcvr_vtk as fc
from fcvr_vtk.sampling import adaptive_stats
from fcvr_vtk.sampling.statistics import CORRECTED, HIGH, LOW

RATE_COLOURS = {HIGH: (255, 0, 0), CORRECTED: (0, 255, 0), LOW: (0, 0, 255)}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", default="ct-abdomen")
    parser.add_argument("--ratio", type=float, default=4.0, help="high rate / low rate")
    parser.add_argument("--size", type=int, nargs=2, default=(384, 384), metavar=("W", "H"))
    parser.add_argument("-o", "--output", default="adaptive.png")
    args = parser.parse_args(argv)

    volume = fc.load(fc.sample_path(args.sample))
    scene = fc.initial_scene(volume, sample=args.sample)
    scene.adaptive.enabled = True
    scene.adaptive.ratio = args.ratio
    with fc.OffscreenRenderer(volume, scene, tuple(args.size)) as renderer:
        renderer.adaptive.reset()
        reference = renderer.render(layers=False)  # every pixel important: the high rate
        adaptive = renderer.render(layers=False)  # from the first frame's importance map
        classes = renderer.sampling_classes()
    alpha = reference.rgba[..., 3] / 255.0
    stats = adaptive_stats(alpha, classes, scene.adaptive.threshold)
    rate = np.zeros((*classes.shape, 3), np.uint8)
    for cls, rgb in RATE_COLOURS.items():
        rate[classes == cls] = rgb
    error = np.sqrt(np.mean((adaptive.rgba.astype(float) - reference.rgba.astype(float)) ** 2))
    Image.fromarray(np.hstack([adaptive.image(), rate])).save(args.output)
    low = 100.0 * float((classes == LOW).mean())
    print(
        f"low-rate rays {low:.1f} %; significant pixels {stats.significant}: detected "
        f"{stats.detected_pct:.1f} %, corrected {stats.corrected_pct:.1f} %, missed "
        f"{stats.missed_pct:.1f} %; RMSE vs uniform {error:.2f} / 255 -> {args.output}"
    )


if __name__ == "__main__":
    try:
        main()
    except fc.FcvrError as exc:  # a bad path, series, style...: one line, exit status 1
        raise SystemExit(f"{__file__}: {exc}") from None

"""The 15 styles of the thesis's shape-perception study as one PNG grid (5 x 3), each tile
labelled with its style name.

    python examples/style_gallery.py [-o styles.png] [--sample ct-abdomen] [--tile 256]

One offscreen renderer renders every style (the window, the uploaded volume and the shader are
kept; a style that switches a shader feature rebuilds it once), and one line extractor keeps the
isosurface for the styles that draw contours or suggestive contours.
"""

import argparse

import numpy as np
from PIL import Image, ImageDraw

import fcvr_vtk as fc

STUDY_STYLES = 15  # the study's styles come first in fc.style_names()
COLUMNS = 5


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="styles.png")
    parser.add_argument("--sample", default="ct-abdomen", help="an embedded sample (fcvr samples)")
    parser.add_argument("--tile", type=int, default=256, help="tile size in pixels")
    parser.add_argument("--zoom", type=float, default=1.4, help="camera zoom (1 fits the volume)")
    args = parser.parse_args(argv)

    volume = fc.load(fc.sample_path(args.sample))
    scene = fc.initial_scene(volume, sample=args.sample)
    scene.camera.zoom = args.zoom
    scene.lines.width = 1.0  # thin lines for small tiles
    names = fc.style_names()[:STUDY_STYLES]
    lines = fc.LineExtractor(volume, scene.focus.iso)
    label = 16
    rows = -(-len(names) // COLUMNS)
    grid = Image.new("RGB", (COLUMNS * args.tile, rows * (args.tile + label)), "white")
    draw = ImageDraw.Draw(grid)
    with fc.OffscreenRenderer(volume, scene, (args.tile, args.tile)) as renderer:
        for i, name in enumerate(names):
            fc.apply_style(renderer.scene, name)
            kinds = [k for k in ("contours", "suggestive") if getattr(renderer.scene.lines, k)]
            renderer.set_lines(lines.extract(renderer.scene.camera, kinds) if kinds else None)
            tile = renderer.render(layers=False).image(background=(1.0, 1.0, 1.0))
            x, y = (i % COLUMNS) * args.tile, (i // COLUMNS) * (args.tile + label)
            grid.paste(Image.fromarray(np.ascontiguousarray(tile)), (x, y))
            draw.text((x + 4, y + args.tile + 2), name, fill="black")
    grid.save(args.output)
    print(f"wrote {len(names)} styles to {args.output} ({grid.width}x{grid.height})")


if __name__ == "__main__":
    try:
        main()
    except fc.FcvrError as exc:  # a bad path, series, style...: one line, exit status 1
        raise SystemExit(f"{__file__}: {exc}") from None

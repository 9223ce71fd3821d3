"""Render the pictures of docs/styles.md and the README (docs/images/*.png).

    python docs/make_pictures.py [--tile 200]

Each strip varies one parameter of the scene over the embedded abdomen CT (ct-bone preset, the
rest of the style as named), one offscreen renderer per strip. The style gallery itself is
``examples/style_gallery.py --tile 192 -o docs/images/styles.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

import fcvr_vtk as fc

IMAGES = Path(__file__).with_name("images")

#: file -> (style to start from, scene field, [(value, caption), ...])
STRIPS = {
    "param-sobel-threshold.png": ("Sobel", "style.sobel_threshold",
                                  [(0.3, "sobel_threshold 0.3"), (0.6, "0.6"), (1.2, "1.2")]),
    "param-canny-sigma.png": ("Canny", "style.canny_sigma",
                              [(0.8, "canny_sigma 0.8"), (1.4, "1.4"), (2.5, "2.5")]),
    "param-kuwahara-radius.png": ("Kuwahara", "style.kuwahara_radius",
                                  [(0, "kuwahara_radius 0"), (2, "2"), (5, "5")]),
    "param-saturation.png": ("Saturation variation", "style.saturation",
                             [(1.0, "saturation 1 (off)"), (0.5, "0.5"), (0.0, "0")]),
    "param-order.png": ("Canny / Silhouettes", "style.order",
                        [("lines-last", "order lines-last"), ("lines-under-context", "lines-under-context")]),
    "param-shading.png": ("No style", "focus.shading",
                          [("phong", "shading phong"), ("tone", "tone"), ("cel", "cel")]),
    "param-focus-iso.png": ("No style", "focus.iso",
                            [(150.0, "focus.iso 150 HU"), (300.0, "300"), (600.0, "600")]),
}  # fmt: skip


def _set(scene: fc.Scene, field: str, value) -> None:
    section, name = field.split(".")
    setattr(getattr(scene, section), name, value)


def strip(volume, style: str, field: str, values, tile: int) -> Image.Image:
    label = 18
    out = Image.new("RGB", (len(values) * tile, tile + label), "white")
    draw = ImageDraw.Draw(out)
    scene = fc.Scene.from_preset("ct-bone")
    fc.apply_style(scene, style)
    scene.camera.zoom, scene.lines.width = 1.4, 1.0
    kinds = [k for k in ("contours", "suggestive") if getattr(scene.lines, k)]
    with fc.OffscreenRenderer(volume, scene, (tile, tile)) as renderer:
        for i, (value, caption) in enumerate(values):
            _set(renderer.scene, field, value)
            if kinds:
                extractor = fc.LineExtractor(volume, renderer.scene.focus.iso)
                renderer.set_lines(extractor.extract(renderer.scene.camera, kinds))
            image = renderer.render(layers=False).image(background=(1.0, 1.0, 1.0))
            out.paste(Image.fromarray(np.ascontiguousarray(image)), (i * tile, 0))
            draw.text((i * tile + 4, tile + 3), caption, fill="black")
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tile", type=int, default=200)
    args = parser.parse_args(argv)
    IMAGES.mkdir(exist_ok=True)
    volume = fc.load(fc.sample_path("ct-abdomen"))
    for name, (style, field, values) in STRIPS.items():
        strip(volume, style, field, values, args.tile).save(IMAGES / name)
        print(f"wrote {IMAGES / name}")
    scene = fc.Scene.from_preset("ct-bone")
    fc.apply_style(scene, "Canny / Silhouettes")
    scene.camera.azimuth, scene.camera.elevation, scene.camera.zoom = 25.0, 10.0, 1.3
    fc.render_image(volume, scene, size=(480, 400)).save(IMAGES / "readme.png")
    print(f"wrote {IMAGES / 'readme.png'}")


if __name__ == "__main__":
    main()

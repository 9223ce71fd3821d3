"""Load a DICOM folder and render bone over translucent soft tissue.

    python examples/dicom_bone.py path/to/dicom/folder -o bone.png [--size 512 512] [--series 0]

The largest CT series of the folder is read (``--series`` picks another: an index in
``fcvr info`` or a UID), values in Hounsfield units; the ``ct-bone`` preset draws bone as the
opaque, Phong-shaded focus and soft tissue as the semi-transparent context.
"""

import argparse

import fcvr_vtk as fc


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="a DICOM folder (searched recursively)")
    parser.add_argument("-o", "--output", default="bone.png")
    parser.add_argument("--size", type=int, nargs=2, default=(512, 512), metavar=("W", "H"))
    parser.add_argument("--series", type=int, default=None, help="series index (default: largest)")
    args = parser.parse_args(argv)

    volume = fc.load(args.folder, series=args.series)
    scene = fc.initial_scene(volume, preset="ct-bone")  # fitted to the scan's HU offset
    scene.camera.azimuth = 30.0
    result = fc.render_image(volume, scene, size=tuple(args.size))
    result.save(args.output)
    hit = 100.0 * result.focus_mask.mean()
    print(f"{volume!r}\nbone at {scene.focus.iso:g} HU covers {hit:.1f} % of {args.output}")


if __name__ == "__main__":
    try:
        main()
    except fc.FcvrError as exc:  # a bad path, series, style...: one line, exit status 1
        raise SystemExit(f"{__file__}: {exc}") from None

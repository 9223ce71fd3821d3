"""Contours and suggestive contours of the focus isosurface, exported to a VTK PolyData file.

    python examples/lines_to_vtp.py [PATH | --sample engine] [--iso 150] [--azimuth 30] [-o lines.vtp]

The lines are polylines in patient (LPS) millimetres with cell data ``kind`` (0 contour,
1 suggestive contour) and point data ``strength``; open the .vtp in ParaView or read it back with
``pyvista.read``.
"""

import argparse

import numpy as np

import fcvr_vtk as fc


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("path", nargs="?", help="a scan (DICOM folder, NIfTI, NRRD, .mha, .vti)")
    parser.add_argument("--sample", default="engine", help="an embedded sample when no PATH")
    parser.add_argument("--iso", type=float, default=None, help="isovalue (default: the scene's)")
    parser.add_argument("--azimuth", type=float, default=30.0)
    parser.add_argument("--elevation", type=float, default=20.0)
    parser.add_argument("-o", "--output", default="lines.vtp")
    args = parser.parse_args(argv)

    volume = fc.load(args.path or fc.sample_path(args.sample))
    iso = args.iso if args.iso is not None else fc.initial_scene(volume).focus.iso
    camera = fc.Camera(azimuth=args.azimuth, elevation=args.elevation)
    lines = fc.extract_lines(volume, iso, camera, kinds=("contours", "suggestive"))
    lines.save(args.output)
    kinds = np.asarray(lines.cell_data["kind"]) if lines.n_cells else np.zeros(0)
    print(
        f"iso {iso:g}: {int((kinds == 0).sum())} contour and {int((kinds == 1).sum())} "
        f"suggestive polylines, {lines.n_points} points -> {args.output}"
    )


if __name__ == "__main__":
    try:
        main()
    except fc.FcvrError as exc:  # a bad path, series, style...: one line, exit status 1
        raise SystemExit(f"{__file__}: {exc}") from None

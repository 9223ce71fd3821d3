"""Command-line flags for the scene's ``region`` (focus region) and ``clip`` (cropping box, clip
planes) sections. Shapes are parsed and checked by the scene's own field checks when the command
line is parsed (a one-line usage error before anything loads); the mask file is read against
the scan after it loads.

    --region sphere:X,Y,Z,R          a sphere, LPS mm
    --region box:X0,X1,Y0,Y1,Z0,Z1   a box along the LPS axes (bounds, mm)
    --region lens:CX,CY,R            a screen lens: centre and radius as viewport fractions
    --mask FILE [--labels 1,2]       a label mask (the scan's grid) as the region
    --crop X0,X1,Y0,Y1,Z0,Z1         keep only this box (LPS mm)
    --clip-plane X,Y,Z,NX,NY,NZ      keep the side the normal points to (repeat, up to 4)
"""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import FcvrError, SceneError
from ..region import load_mask
from ..scene import MAX_CLIP_PLANES, Clip, Region, Scene
from ..volume import Volume
from .values import scene_value

__all__ = ["add_region_arguments", "apply_region"]


def _numbers(text: str, n: int, what: str) -> list[float]:
    parts = text.split(",")
    if len(parts) != n:
        raise argparse.ArgumentTypeError(f"{what} takes {n} comma-separated numbers, got {text!r}")
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} takes numbers, got {text!r}") from None


def _bounds(text: str, what: str) -> tuple[list[float], list[float]]:
    """Centre and size of ``X0,X1,Y0,Y1,Z0,Z1``."""
    v = _numbers(text, 6, what)
    lo, hi = v[0::2], v[1::2]
    if not all(a < b for a, b in zip(lo, hi)):
        raise argparse.ArgumentTypeError(f"{what}: each lower bound must be below its upper one")
    return [(a + b) / 2 for a, b in zip(lo, hi)], [b - a for a, b in zip(lo, hi)]


def _checked(section: type, fields: dict[str, Any]) -> dict[str, Any]:
    """``fields`` as the scene section would hold them (its checks raise a usage error)."""
    try:
        return section(**fields).to_dict()
    except SceneError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _region(text: str) -> dict[str, Any]:
    kind, _, values = text.partition(":")
    if kind == "sphere":
        x, y, z, r = _numbers(values, 4, "--region sphere:X,Y,Z,R")
        fields = {"kind": kind, "center": (x, y, z), "radius": r}
    elif kind == "box":
        center, size = _bounds(values, "--region box:X0,X1,Y0,Y1,Z0,Z1")
        fields = {"kind": kind, "center": center, "size": size}
    elif kind == "lens":
        cx, cy, r = _numbers(values, 3, "--region lens:CX,CY,R")
        fields = {"kind": kind, "lens_center": (cx, cy), "lens_radius": r}
    else:
        raise argparse.ArgumentTypeError(
            f"--region takes sphere:X,Y,Z,R, box:X0,X1,Y0,Y1,Z0,Z1 or lens:CX,CY,R, got {text!r}"
        )
    return {k: v for k, v in _checked(Region, fields).items() if k in fields}


def _crop(text: str) -> dict[str, Any]:
    center, size = _bounds(text, "--crop X0,X1,Y0,Y1,Z0,Z1")
    fields = {"crop": True, "crop_center": center, "crop_size": size}
    return {k: v for k, v in _checked(Clip, fields).items() if k in fields}


def _plane(text: str) -> tuple[float, ...]:
    plane = tuple(_numbers(text, 6, "--clip-plane X,Y,Z,NX,NY,NZ"))
    return tuple(_checked(Clip, {"planes": [plane]})["planes"][0])


def _labels(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--labels takes integers: 1,2,3; got {text!r}") from None


def add_region_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("focus region and clipping (the scene's region and clip sections)")
    g.add_argument("--region", type=_region, metavar="SHAPE",
                   help="focus only inside sphere:X,Y,Z,R or box:X0,X1,Y0,Y1,Z0,Z1 (LPS mm), "
                   "or lens:CX,CY,R (viewport fractions, y down)")
    g.add_argument("--mask", metavar="FILE", help="focus only inside a label mask on the scan's grid")
    g.add_argument("--labels", type=_labels, metavar="L,...",
                   help="--mask: the labels of the region (default: every non-zero voxel)")
    g.add_argument("--falloff", type=scene_value(Region, "falloff"), metavar="MM",
                   help="smooth region border width (mm; lens: a fraction of its radius)")
    g.add_argument("--see-through", type=scene_value(Region, "context_opacity"), metavar="S",
                   help="the context's opacity scale inside the region (0 hides it)")
    g.add_argument("--crop", type=_crop, metavar="X0,X1,Y0,Y1,Z0,Z1",
                   help="keep only this box (LPS mm): context, focus, shadows and lines")
    g.add_argument("--clip-plane", type=_plane, action="append", metavar="X,Y,Z,NX,NY,NZ",
                   help=f"keep the side the normal points to (up to {MAX_CLIP_PLANES})")


def _set(section, fields: dict[str, Any]) -> None:
    for name, value in fields.items():
        setattr(section, name, value)


def apply_region(args: argparse.Namespace, scene: Scene, volume: Volume) -> None:
    """Set the region and clip flags on ``scene``; a mask that cannot be used for ``volume`` is
    an :class:`~fcvr_vtk.errors.FcvrError`."""
    if args.region is not None and args.mask is not None:
        raise FcvrError("--region and --mask are two regions: give one")
    if args.labels is not None and args.mask is None:
        raise FcvrError("--labels needs --mask")
    if args.region is not None:
        _set(scene.region, args.region)
    if args.mask is not None:
        scene.region.kind = "mask"
        scene.region.mask = args.mask
        if args.labels is not None:
            scene.region.labels = args.labels
        load_mask(scene.region, volume)  # unreadable, off the scan, empty: an error now
    if args.falloff is not None:
        scene.region.falloff = args.falloff
    if args.see_through is not None:
        scene.region.context_opacity = args.see_through
    if args.crop is not None:
        _set(scene.clip, args.crop)
    if args.clip_plane:
        if len(args.clip_plane) > MAX_CLIP_PLANES:
            raise FcvrError(f"--clip-plane: at most {MAX_CLIP_PLANES} planes")
        scene.clip.planes = args.clip_plane

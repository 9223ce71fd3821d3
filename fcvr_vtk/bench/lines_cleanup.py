"""The suggestive-contour clean-up of the ``lines`` benchmark (issue 12).

*Before*: derivatives at one voxel of the finest spacing (the old default) and every polyline;
*after*: the defaults, σ chosen from the noise level (:mod:`fcvr_vtk.lines.noise`) and suggestive
polylines shorter than :data:`~fcvr_vtk.lines.extract.MIN_LENGTH_VOXELS` voxels dropped. On the
analytic torus the suggestive length kept is measured, on real CTs the share of the polylines
shorter than :data:`SHORT_PX` pixels (in a :data:`VIEW_PX` ² window) that goes; and a
before/after picture of the lines as the camera sees them.
"""

from __future__ import annotations

import io

import numpy as np

from ..camera import Camera, volume_view
from ..lines import CONTOUR, SUGGESTIVE, LineExtractor
from ..volume import Volume
from .result import Image

__all__ = ["VIEW_PX", "SHORT_PX", "CAMERA", "pixel_polylines", "screen_lengths", "cleanup"]

#: the window size at which lengths are judged
VIEW_PX = 512
#: polylines shorter than this many pixels are the clutter the clean-up is for
SHORT_PX = 3.0
CAMERA = Camera(azimuth=30, elevation=20)


def pixel_polylines(poly, volume: Volume, camera, px: int = VIEW_PX, kind: int | None = SUGGESTIVE):
    """The polylines of ``kind`` (None: every kind) of ``poly`` in the pixels of a ``px`` ² window
    (x right, y up, 0 at the centre): a pinhole (or parallel) projection of the view the renderer
    frames for ``camera``, independent of the extractor's own view code."""
    view = volume_view(camera, volume)
    forward = view.direction
    up = view.view_up - np.dot(view.view_up, forward) * forward
    up /= np.linalg.norm(up)
    right = np.cross(forward, up)
    offsets = np.asarray(poly.GetLines().GetOffsetsArray()) if poly.n_lines else np.zeros(1, int)
    conn = np.asarray(poly.GetLines().GetConnectivityArray()) if poly.n_lines else np.zeros(0, int)
    pts, kinds = np.asarray(poly.points, float), np.asarray(poly.cell_data["kind"])
    out = []
    for a, b, k in zip(offsets[:-1], offsets[1:], kinds):
        if kind is not None and k != kind:
            continue
        rel = pts[conn[a:b]] - view.position
        xy = np.stack([rel @ right, rel @ up], axis=1)
        if view.parallel:
            xy /= view.parallel_scale
        else:
            xy /= (rel @ forward)[:, None] * np.tan(np.radians(view.view_angle) / 2)
        out.append(xy * px / 2)
    return out


def screen_lengths(poly, volume: Volume, camera, px: int = VIEW_PX, kind: int = SUGGESTIVE):
    """Projected length (pixels of a ``px`` ² window) of each polyline of ``kind``."""
    lines = pixel_polylines(poly, volume, camera, px, kind)
    return np.asarray([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in lines])


def _length(poly, kind: int) -> float:
    from ..lines.compare import pieces

    a, b = pieces(poly, kind)
    return float(np.linalg.norm(b - a, axis=1).sum())


def before_after(volume: Volume, iso: float, camera=CAMERA):
    """(before, after) polylines and their extractors' σ (mm)."""
    old = LineExtractor(volume, iso, sigma=min(volume.spacing))
    new = LineExtractor(volume, iso)
    before, after = old.extract(camera, min_length=0), new.extract(camera)
    return before, after, old.surface.sigma, new.surface.sigma


def _picture(name: str, volume: Volume, before, after, sigmas) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    fig, axes = plt.subplots(1, 2, figsize=(10.24, 5.12), dpi=100)
    for ax, poly, label, sigma in zip(axes, (before, after), ("before", "after"), sigmas):
        for kind, colour in ((CONTOUR, "black"), (SUGGESTIVE, "tab:blue")):
            lines = pixel_polylines(poly, volume, CAMERA, VIEW_PX, kind)
            ax.add_collection(LineCollection(lines, colors=colour, linewidths=0.6))
        count = int((np.asarray(poly.cell_data["kind"]) == SUGGESTIVE).sum())
        ax.set_title(f"{name} {label}: σ {sigma:.2f} mm, {count} suggestive polylines", fontsize=9)
        ax.set_xlim(-VIEW_PX / 2, VIEW_PX / 2)
        ax.set_ylim(-VIEW_PX / 2, VIEW_PX / 2)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    return buffer.getvalue()


def cleanup(data) -> tuple[list[dict], list[Image]]:
    """Rows of the clean-up table for ``data`` ((name, volume, iso, analytic), the analytic
    shapes first) and the before/after picture of the last (largest real) scan."""
    rows, last = [], None
    for name, volume, iso, analytic in data:
        before, after, sigma_before, sigma_after = before_after(volume, iso)
        short_before = int((screen_lengths(before, volume, CAMERA) < SHORT_PX).sum())
        short_after = int((screen_lengths(after, volume, CAMERA) < SHORT_PX).sum())
        kinds = [np.asarray(p.cell_data["kind"]) for p in (before, after)]
        rows.append(
            {
                "dataset": name,
                "σ before mm": sigma_before,
                "σ after mm": sigma_after,
                "suggestive polylines before": int((kinds[0] == SUGGESTIVE).sum()),
                "suggestive polylines after": int((kinds[1] == SUGGESTIVE).sum()),
                f"< {SHORT_PX:g} px before": short_before,
                f"< {SHORT_PX:g} px after": short_after,
                f"< {SHORT_PX:g} px removed %": (
                    100 * (1 - short_after / short_before) if short_before else float("nan")
                ),
                "suggestive length kept %": (
                    100 * _length(after, SUGGESTIVE) / max(_length(before, SUGGESTIVE), 1e-9)
                ),
                "contour polylines after": int((kinds[1] == CONTOUR).sum()),
            }
        )
        if not analytic:
            last = (name, volume, before, after, (sigma_before, sigma_after))
    images = []
    if last is not None:
        name = last[0]
        images.append(
            Image(
                "cleanup",
                f"Suggestive-contour clean-up on the {name}, {VIEW_PX}² view (azimuth "
                f"{CAMERA.azimuth:g}°, elevation {CAMERA.elevation:g}°): before (σ one voxel, "
                "every polyline) and after (the defaults); contours black, suggestive blue",
                _picture(*last),
            )
        )
    return rows, images

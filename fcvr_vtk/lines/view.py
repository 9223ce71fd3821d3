"""The eye of a view, and which face clusters can hold lines for it.

DeCarlo et al. (2003): v is the unit vector from a surface point towards the eye (a constant, the
reversed view direction, for a parallel projection), w = v − (n·v) n its projection on the tangent
plane, and κ_r = wᵀ S w / |w|² the normal curvature along w (the radial curvature); the compiled
per-vertex functions are in :mod:`.crossings`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..camera import Camera, ViewGeometry, volume_view
from ..errors import FcvrError
from ..volume import Volume
from ..jit import inline, kernel
from .parallel import run_all
from .surface import IsoSurface

__all__ = ["Eye", "eye_of", "cluster_visibility"]

#: angular slack (radians) of the block cull, far above float32 rounding of the normals
CULL_MARGIN = 1e-3
#: fewest tiles of a run of the cull beside another (fewer cost less than handing them over)
CULL_RUN = 1 << 14


@dataclasses.dataclass(frozen=True)
class Eye:
    """Where the scene is seen from: ``position`` (mm), unit ``direction`` (eye → focal point)."""

    position: np.ndarray
    direction: np.ndarray
    parallel: bool


def eye_of(camera, volume: Volume) -> Eye:
    """The eye of a :class:`~fcvr_vtk.camera.Camera` (or any object with its four fields, such as
    ``scene.camera``), a :class:`~fcvr_vtk.camera.ViewGeometry`, or a ``vtkCamera`` (a pyvista
    camera is one). A ``Camera`` is framed on ``volume`` exactly as the renderer frames it."""
    if hasattr(camera, "GetPosition") and hasattr(camera, "GetFocalPoint"):
        position, focal = camera.GetPosition(), camera.GetFocalPoint()
        parallel = bool(camera.GetParallelProjection())
    elif isinstance(camera, ViewGeometry):
        position, focal, parallel = camera.position, camera.focal_point, camera.parallel
    elif hasattr(camera, "azimuth") and hasattr(camera, "elevation"):
        if not isinstance(camera, Camera):
            camera = Camera.of(camera)
        view = volume_view(camera, volume)
        position, focal, parallel = view.position, view.focal_point, view.parallel
    else:
        raise FcvrError(
            f"cannot take a view from a {type(camera).__name__}: give a scene camera "
            "(fcvr_vtk.Camera), a ViewGeometry or a vtkCamera"
        )
    position, focal = np.asarray(position, float), np.asarray(focal, float)
    gap = np.linalg.norm(focal - position)
    if not np.isfinite(gap) or gap == 0:
        raise FcvrError("the camera's position and focal point must be distinct finite points")
    return Eye(position, (focal - position) / gap, parallel)


@inline
def _cone_test(ax, ay, az, cos_a, cx, cy, cz, radius, ex, ey, ez, sp, cos_m, sin_m):
    """(can n·v change sign, can n·v be > 0) over a cluster whose normals lie within α of the
    axis (``ax``, ``ay``, ``az``; cos α = ``cos_a``) and whose vertices lie in the sphere
    (centre (``cx``, ``cy``, ``cz``), ``radius``); e = (``ex``, ``ey``, ``ez``).

    Every view vector lies within β of the direction from the sphere to the eye (sin β =
    r/distance; β = 0 in parallel), so the angle between n and v lies within γ ± s, s = α + β +
    margin, γ the angle between the axis and that direction (triangle inequality on the unit
    sphere). The cluster is all front-facing when γ + s < π/2 and all back-facing when
    γ − s > π/2; both are tested on cosines (cos(γ ± s) from the sums), with no inverse
    trigonometry. Conservative: a cone wider than a hemisphere, or an eye inside the sphere,
    decides nothing. No branch (the undecided cases are selected at the end, their arithmetic
    made safe), so that the loop over the tiles vectorises: 1.39 → 0.71 ms for the chest CT's
    90,826 tiles, the same results.
    """
    rx, ry, rz = ex - sp * cx, ey - sp * cy, ez - sp * cz
    dist = math.sqrt(rx * rx + ry * ry + rz * rz)
    undecided = (cos_a <= 0) | (dist <= sp * radius) | (dist == 0)
    safe = dist if dist > 0 else 1.0
    sin_b = sp * radius / safe
    cos_b = math.sqrt(max(1 - sin_b * sin_b, 0.0))
    sin_a = math.sqrt(max(1 - cos_a * cos_a, 0.0))
    cos_ab, sin_ab = cos_a * cos_b - sin_a * sin_b, sin_a * cos_b + cos_a * sin_b
    cos_s = cos_ab * cos_m - sin_ab * sin_m
    undecided = undecided | (cos_s <= 0)
    sin_s = math.sqrt(max(1 - cos_s * cos_s, 0.0))
    cos_g = min(max((ax * rx + ay * ry + az * rz) / safe, -1.0), 1.0)
    sin_g = math.sqrt(max(1 - cos_g * cos_g, 0.0))
    front = cos_g * cos_s - sin_g * sin_s > 0
    back = cos_g * cos_s + sin_g * sin_s < 0
    return undecided | ~(front | back), undecided | ~back


@kernel
def _cull(b_axis, b_cos, b_center, b_radius, tile_block_start, t_axis, t_cos, t_center, t_radius,
          e, sp, margin, contour, front):
    """Every tile's test, then the tiles of the blocks that decide for all of theirs overwritten
    with the block's answer (flattened (n, 3) arrays: row i at 3 i; the tiles of a run of
    blocks, which start at tile ``tile_block_start[0]``)."""
    cos_m, sin_m = math.cos(margin), math.sin(margin)
    ex, ey, ez = e[0], e[1], e[2]
    ta, tc = t_axis.reshape(-1), t_center.reshape(-1)
    t0 = tile_block_start[0]
    for t in range(len(t_cos)):
        contour[t], front[t] = _cone_test(
            ta[3 * t], ta[3 * t + 1], ta[3 * t + 2], t_cos[t], tc[3 * t], tc[3 * t + 1],
            tc[3 * t + 2], t_radius[t], ex, ey, ez, sp, cos_m, sin_m,
        )
    ba, bc = b_axis.reshape(-1), b_center.reshape(-1)
    for b in range(len(b_cos)):
        c, f = _cone_test(
            ba[3 * b], ba[3 * b + 1], ba[3 * b + 2], b_cos[b], bc[3 * b], bc[3 * b + 1],
            bc[3 * b + 2], b_radius[b], ex, ey, ez, sp, cos_m, sin_m,
        )
        if not c:
            for t in range(tile_block_start[b] - t0, tile_block_start[b + 1] - t0):
                contour[t], front[t] = False, f


def _block_runs(surface: IsoSurface, threads: int) -> list[tuple[int, int]]:
    """The blocks cut into about equal runs of tiles, one a thread, none below
    :data:`CULL_RUN` tiles: (first block, block after the last)."""
    starts = surface.tile_block_start
    count = max(1, min(threads, surface.tiles.count // CULL_RUN))
    cuts = np.searchsorted(starts, [round(i * starts[-1] / count) for i in range(1, count)])
    bounds = [0, *cuts.tolist(), surface.n_blocks]
    return [(a, b) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]


def cluster_visibility(surface: IsoSurface, e: np.ndarray, sp: float, threads: int = 1):
    """Per tile: can n·v change sign in it (contours), and can n·v be > 0 in it (suggestive),
    from the normal cones and bounding spheres of the two levels of face clusters (blocks, then
    their tiles); (e, sp) is the eye as in :func:`.crossings.toward_eye`. Exact: a cluster is
    skipped only when no face in it can hold the line. On runs of blocks, one a thread (the
    first serial step of every view: 0.75 ms on the chest CT's 90,826 tiles on one)."""
    count = surface.tiles.count
    contour, front = np.empty(count, np.bool_), np.empty(count, np.bool_)

    def cull(blocks: tuple[int, int]) -> None:
        # slices, not bounds: a loop from 0 to a length vectorises (no index can be negative),
        # one between bounds read from an array does not (1.86 against 0.75 ms)
        a, b = blocks
        t = slice(surface.tile_block_start[a], surface.tile_block_start[b])
        _cull(
            surface.cone_axis[a:b], surface.cone_cos[a:b], surface.sphere_center[a:b],
            surface.sphere_radius[a:b], surface.tile_block_start[a : b + 1],
            surface.tile_cone_axis[t], surface.tile_cone_cos[t], surface.tile_sphere_center[t],
            surface.tile_sphere_radius[t], e, sp, CULL_MARGIN, contour[t], front[t],
        )

    run_all([lambda r=r: cull(r) for r in _block_runs(surface, threads)], threads)
    return contour, front

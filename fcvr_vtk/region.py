"""The focus region and the clipping of a scene in world coordinates (LPS mm), with numpy.

The shader computes the same things per sample (``glsl_replacements/region_*_dec.glsl``,
``clip_*.glsl``); this module gives them to everything else: the planes and uniforms the
renderer uploads, the line filter (:func:`cut_lines`: lines are cut like the volume), and the
tests' references.

- Clipping (:class:`~fcvr_vtk.scene.Clip`): a point is kept when it lies inside the cropping box
  and on the kept side (the normal's) of every clip plane; :func:`clip_planes` lists them all as
  ``(n, d)`` rows, ``n·x + d >= 0`` keeping ``x``.
- The region (:class:`~fcvr_vtk.scene.Region`): a signed distance to its border, < 0 inside
  (mm for sphere, box and mask, lens radii for the lens), turned into a weight in [0, 1] by
  :func:`fade`: 1 deeper inside than ``falloff``, smoothstep to 0 at the border, 0 outside.
- A label mask (:class:`RegionMask`) must be on the volume's grid; its signed distance field
  (SimpleITK's Maurer distance, mm) is what the shader samples, so the falloff works as for the
  analytic shapes.
"""

from __future__ import annotations

import math
import os
from functools import lru_cache

import numpy as np

from .camera import ViewGeometry
from .errors import FcvrError
from .scene import Clip, Region
from .volume import Volume

__all__ = [
    "clip_planes",
    "clip_kept",
    "fade",
    "region_distance",
    "region_weight",
    "project_fractions",
    "RegionMask",
    "load_mask",
    "cut_lines",
    "cut_scene_lines",
    "MASK_RANGE_MM",
]

#: the mask's signed distance is stored clamped to ± this (a falloff wider than it acts as it)
MASK_RANGE_MM = 256.0


def clip_planes(clip: Clip) -> np.ndarray:
    """(n, 4) world planes ``(nx, ny, nz, d)``, unit normals: the cropping box's six faces (when
    ``crop``) then ``planes``; ``n·x + d >= 0`` keeps ``x``."""
    rows = []
    if clip.crop:
        c, h = np.asarray(clip.crop_center), np.asarray(clip.crop_size) / 2
        for axis in range(3):
            n = np.zeros(3)
            n[axis] = 1.0
            rows.append((*n, -(c[axis] - h[axis])))  # x >= min
            rows.append((*(-n), c[axis] + h[axis]))  # x <= max
    for plane in clip.planes:
        p, n = np.asarray(plane[:3]), np.asarray(plane[3:])
        n = n / np.linalg.norm(n)
        rows.append((*n, -float(n @ p)))
    return np.asarray(rows, float).reshape(-1, 4)


def clip_kept(clip: Clip, points: np.ndarray) -> np.ndarray:
    """Which of the world ``points`` (..., 3) the clip keeps (bool, shape (...))."""
    points = np.asarray(points, float)
    planes = clip_planes(clip)
    if not len(planes):
        return np.ones(points.shape[:-1], bool)
    return np.all(points @ planes[:, :3].T + planes[:, 3] >= 0.0, axis=-1)


def fade(distance: np.ndarray, falloff: float) -> np.ndarray:
    """The region weight at signed ``distance`` (< 0 inside): 1 - smoothstep(-falloff, 0, d), or
    1 inside and on the border, 0 outside for a sharp border (``falloff`` 0)."""
    d = np.asarray(distance, float)
    if falloff <= 0:
        return (d <= 0.0).astype(float)
    t = np.clip((d + falloff) / falloff, 0.0, 1.0)
    return 1.0 - t * t * (3.0 - 2.0 * t)


def project_fractions(view: ViewGeometry, points: np.ndarray, aspect: float) -> np.ndarray:
    """World ``points`` (..., 3) as fractions of the viewport (x right, y down) seen in ``view``
    with the viewport's width / height ``aspect`` (the renderer's projection, VTK's
    vertical view angle)."""
    points = np.asarray(points, float)
    forward = view.direction
    up = view.view_up - (view.view_up @ forward) * forward
    up /= np.linalg.norm(up)
    right = np.cross(forward, up)
    rel = points - view.position
    x, y, z = rel @ right, rel @ up, rel @ forward
    if view.parallel:
        half = view.parallel_scale
        ndc_x, ndc_y = x / (half * aspect), y / half
    else:
        t = math.tan(math.radians(view.view_angle) / 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            ndc_x, ndc_y = x / (z * t * aspect), y / (z * t)
    return np.stack([(ndc_x + 1) / 2, (1 - ndc_y) / 2], axis=-1)


def region_distance(
    region: Region,
    points: np.ndarray,
    mask: RegionMask | None = None,
    view: ViewGeometry | None = None,
    aspect: float = 1.0,
) -> np.ndarray:
    """Signed distance of world ``points`` (..., 3) to the region's border, < 0 inside: mm for
    sphere, box and mask (``mask`` the loaded :class:`RegionMask`), lens radii for the lens
    (``view`` and ``aspect`` place the points on the screen); -inf everywhere without a region."""
    points = np.asarray(points, float)
    kind = region.kind
    if kind == "none":
        return np.full(points.shape[:-1], -np.inf)
    if kind == "sphere":
        return np.linalg.norm(points - np.asarray(region.center), axis=-1) - region.radius
    if kind == "box":
        q = np.abs(points - np.asarray(region.center)) - np.asarray(region.size) / 2
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
        return outside + np.minimum(q.max(axis=-1), 0.0)
    if kind == "mask":
        if mask is None:
            raise ValueError("a mask region needs its RegionMask")
        return mask.distance(points)
    if view is None:
        raise ValueError("a lens region needs the view")
    f = project_fractions(view, points, aspect)
    c = np.asarray(region.lens_center)
    return np.hypot((f[..., 0] - c[0]) * aspect, f[..., 1] - c[1]) / region.lens_radius - 1.0


def region_weight(region: Region, points: np.ndarray, **where) -> np.ndarray:
    """The region's weight in [0, 1] at world ``points`` (see :func:`region_distance` for
    ``where``); 1 everywhere without a region."""
    if region.kind == "none":
        return np.ones(np.shape(points)[:-1])
    return fade(region_distance(region, points, **where), region.falloff)


def _same_grid(a: Volume, b: Volume) -> bool:
    if a.dimensions != b.dimensions:
        return False
    tol = 1e-3 * min(a.spacing)
    return bool(
        np.allclose(a.spacing, b.spacing, atol=tol)
        and np.allclose(a.origin, b.origin, atol=tol)
        and np.allclose(a.direction, b.direction, atol=1e-5)
    )


def _on_grid(mask: Volume, volume: Volume) -> np.ndarray:
    """The mask's labels at ``volume``'s voxel centres [k, j, i]: the mask's nearest voxel (0
    outside it). Exact for a mask on the same voxel lattice in another index order (a label map
    written with flipped or permuted axes); nearest-neighbour resampling otherwise."""
    data = mask.array
    if data.dtype.kind == "f":  # a NaN label is no label
        data = np.where(np.isfinite(data), data, 0)
    if _same_grid(mask, volume):
        return data
    ni, nj, nk = volume.dimensions
    out = np.zeros((nk, nj, ni), data.dtype)
    ij = np.stack(np.meshgrid(np.arange(ni), np.arange(nj), indexing="xy"), -1).reshape(-1, 2)
    for k in range(nk):  # a slice at a time: the index arrays stay small
        world = volume.index_to_world(np.c_[ij, np.full(len(ij), k)])
        m = np.rint(mask.world_to_index(world)).astype(np.int64)
        inside = np.all((m >= 0) & (m < mask.dimensions), axis=1)
        values = np.zeros(len(ij), data.dtype)
        values[inside] = data[m[inside, 2], m[inside, 1], m[inside, 0]]
        out[k] = values.reshape(nj, ni)
    return out


class RegionMask:
    """A label mask for ``volume``, as the region's signed distance field on its grid.

    The mask is taken at the volume's voxel centres (:func:`_on_grid`: exact for the same voxel
    lattice in any index order, nearest-neighbour otherwise); it must overlap the volume.
    ``labels`` are the labels that make the region (empty: every non-zero voxel). The signed
    distance (mm, < 0 inside) of each voxel is the Maurer distance between voxel centres, moved
    by half the smallest spacing so that the border lies half-way between an inside and an
    outside voxel; it is clamped to ±:data:`MASK_RANGE_MM`.
    """

    def __init__(self, mask: Volume, volume: Volume, labels: tuple[int, ...] = ()) -> None:
        data = _on_grid(mask, volume)
        inside = np.isin(data, labels) if labels else data != 0
        if not inside.any():
            which = f"labels {', '.join(map(str, labels))}" if labels else "non-zero voxels"
            raise FcvrError(f"the region mask has no {which} inside the volume")
        self.volume = volume
        self.inside = inside  # [k, j, i]
        self.sdf = _signed_distance(inside, volume.spacing)

    def distance(self, points: np.ndarray) -> np.ndarray:
        """The signed distance at world ``points`` (..., 3), trilinear between voxels (as the
        GPU samples it); outside the grid the distance of the nearest voxel."""
        points = np.asarray(points, float)
        ijk = self.volume.world_to_index(points.reshape(-1, 3))
        return _trilinear(self.sdf, ijk).reshape(points.shape[:-1])

    def bounds_index(self) -> tuple[np.ndarray, np.ndarray]:
        """The smallest and largest (i, j, k) of an inside voxel."""
        k, j, i = np.nonzero(self.inside)
        return np.array([i.min(), j.min(), k.min()]), np.array([i.max(), j.max(), k.max()])


def _signed_distance(inside: np.ndarray, spacing) -> np.ndarray:
    import SimpleITK as sitk

    image = sitk.GetImageFromArray(inside.astype(np.uint8))
    image.SetSpacing(tuple(float(s) for s in spacing))
    # distances between voxel centres: positive outside (to the nearest inside voxel), negative
    # inside (to the nearest outside one)
    sdf = sitk.GetArrayFromImage(
        sitk.SignedMaurerDistanceMap(image, insideIsPositive=False, squaredDistance=False,
                                     useImageSpacing=True)
    ).astype(np.float32)
    half = 0.5 * float(min(spacing))
    sdf = np.where(inside, np.minimum(sdf, 0.0) - half, np.maximum(sdf, 0.0) + half)
    if inside.all():
        sdf[:] = -MASK_RANGE_MM
    return np.clip(sdf, -MASK_RANGE_MM, MASK_RANGE_MM).astype(np.float32)


def _trilinear(field: np.ndarray, ijk: np.ndarray) -> np.ndarray:
    """``field[k, j, i]`` at continuous indices ``ijk`` (n, 3), clamped to the grid."""
    shape = np.array(field.shape[::-1])  # (ni, nj, nk)
    p = np.clip(ijk, 0, shape - 1)
    lo = np.minimum(np.floor(p).astype(int), np.maximum(shape - 2, 0))
    t = p - lo
    hi = np.minimum(lo + 1, shape - 1)
    out = np.zeros(len(p))
    for di in (0, 1):
        for dj in (0, 1):
            for dk in (0, 1):
                i = hi[:, 0] if di else lo[:, 0]
                j = hi[:, 1] if dj else lo[:, 1]
                k = hi[:, 2] if dk else lo[:, 2]
                w = (
                    (t[:, 0] if di else 1 - t[:, 0])
                    * (t[:, 1] if dj else 1 - t[:, 1])
                    * (t[:, 2] if dk else 1 - t[:, 2])
                )
                out += w * field[k, j, i]
    return out


@lru_cache(maxsize=4)
def _load_mask(path: str, mtime: float, volume: Volume, labels: tuple[int, ...]) -> RegionMask:
    from .io import load

    return RegionMask(load(path), volume, labels)


def load_mask(region: Region, volume: Volume) -> RegionMask:
    """The mask file ``region.mask`` for ``volume`` (cached while the file is unchanged); an
    :class:`~fcvr_vtk.errors.FcvrError` says why it cannot be used."""
    if not region.mask:
        raise FcvrError("the mask region has no mask file (region.mask is empty)")
    try:
        mtime = os.stat(region.mask).st_mtime
    except OSError as exc:
        raise FcvrError(f"cannot read the region mask {region.mask}: {exc.strerror}") from None
    return _load_mask(region.mask, mtime, volume, tuple(region.labels))


def cut_lines(
    lines,
    clip: Clip,
    region: Region,
    mask: RegionMask | None = None,
    view: ViewGeometry | None = None,
    aspect: float = 1.0,
):
    """``lines`` (a ``pyvista.PolyData`` of polylines) without what ``clip`` cuts away and what
    lies outside the focus region (weight 0): each polyline is split into its runs of kept
    points; cell and point data go with them. The input is returned when nothing applies."""
    import pyvista as pv

    if not clip.enabled and region.kind == "none":
        return lines
    points = np.asarray(lines.points, float)
    if not len(points):
        return lines
    keep = clip_kept(clip, points)
    if region.kind != "none":
        keep &= region_distance(region, points, mask=mask, view=view, aspect=aspect) <= 0.0
    if keep.all():
        return lines
    cells = np.asarray(lines.lines)
    runs, owners = [], []
    offset, cell = 0, 0
    while offset < len(cells):
        n = int(cells[offset])
        ids = cells[offset + 1 : offset + 1 + n]
        kept = keep[ids]
        # runs of consecutive kept points, two points at least
        edges = np.flatnonzero(np.diff(np.r_[0, kept.astype(np.int8), 0]))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            if stop - start >= 2:
                runs.append(ids[start:stop])
                owners.append(cell)
        offset += n + 1
        cell += 1
    used = np.unique(np.concatenate(runs)) if runs else np.zeros(0, int)
    remap = np.full(len(points), -1)
    remap[used] = np.arange(len(used))
    out = pv.PolyData()
    out.points = points[used] if len(used) else np.zeros((0, 3))
    if runs:
        out.lines = np.concatenate([np.r_[len(r), remap[r]] for r in runs])
    for name in lines.point_data.keys():
        out.point_data[name] = np.asarray(lines.point_data[name])[used]
    for name in lines.cell_data.keys():
        out.cell_data[name] = np.asarray(lines.cell_data[name])[np.asarray(owners, int)]
    return out


def _view(camera, volume: Volume) -> ViewGeometry:
    """The view of a scene :class:`~fcvr_vtk.camera.Camera` (framed on ``volume``) or of a
    ``vtkCamera`` as it is."""
    from .camera import volume_view

    if not hasattr(camera, "GetPosition"):
        return volume_view(camera, volume)
    return ViewGeometry(
        position=np.array(camera.GetPosition()),
        focal_point=np.array(camera.GetFocalPoint()),
        view_up=np.array(camera.GetViewUp()),
        view_angle=camera.GetViewAngle(),
        parallel_scale=camera.GetParallelScale(),
        parallel=bool(camera.GetParallelProjection()),
    )


def cut_scene_lines(lines, volume: Volume, camera, clip: Clip | None, region: Region | None,
                    aspect: float = 1.0, strict: bool = False):
    """:func:`cut_lines` for ``volume`` seen by ``camera`` (a scene
    :class:`~fcvr_vtk.camera.Camera` or a ``vtkCamera``): loads a mask region's mask, places a
    lens; None for ``clip`` or ``region`` cuts nothing. A mask that cannot be used raises an
    :class:`~fcvr_vtk.errors.FcvrError` when ``strict``, else it cuts nothing (as the renderer,
    which says why, draws no region either)."""
    clip = Clip() if clip is None else clip
    region = Region() if region is None else region
    mask = None
    if region.kind == "mask":
        try:
            mask = load_mask(region, volume)
        except FcvrError:
            if strict:
                raise
            region = Region()
    view = _view(camera, volume) if region.kind == "lens" else None
    return cut_lines(lines, clip, region, mask=mask, view=view, aspect=aspect)

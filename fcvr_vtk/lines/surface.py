"""The view-independent stage: the focus isosurface with its differential geometry, per vertex.

Everything here depends only on the volume and the isovalue, so a camera move never recomputes it
(issue 4, "cache what a view change does not invalidate"). Burns et al. (2005) walk the cells the
isosurface passes through and interpolate the contour function inside each; we extract those cells'
isosurface polygons once (VTK's flying edges, threaded with the STDThread SMP backend), and attach
to every polygon vertex what the view-dependent stage needs: the normal n and the geometry tensor S
(thesis Eq 3.5–3.7), from derivatives at the two voxels of the grid edge the vertex lies on,
interpolated along that edge exactly as the isosurface position is.

Faces are sorted into blocks of ``BLOCK`` ³ cells (the thesis's work packets, Listing 3.1). Each
block keeps a cone bounding its normals and a sphere bounding its vertices, so that the contour
search can skip blocks in which n·v cannot change sign for a given eye — an exact cull. Within a
block the faces are sorted by finer tiles (:mod:`.tiles`), the grid interactive mode searches on.
Suggestive contours need κ_r = 0, and κ_r lies between κ2 and κ1: faces whose vertices are all
convex (κ2 ≥ 0) or all concave (κ1 < 0) can never carry one, whatever the view, so only the other
faces (the "hyperbolic" candidates) are kept for that search.

Every pass runs on the extractor's threads, in packets whose results do not depend on how many
there are: the counting sorts and the edge table count per packet, lay the buckets out per
range of keys and place per packet (:mod:`.mesh`), so the surface is bitwise the same for any
number of threads. The first-use renumbering is inherently sequential (0.06–0.1 s on the
3.9 M-face chest CT): it runs on one thread while the others find the vertices' grid edges and
the noise level, on the faces sorted as if every vertex were valid, so that the derivatives
write each vertex's geometry straight into its row of the surface (no gather of 100 MB of
per-vertex arrays afterwards: memory touched for the first time is what this stage pays most
for after the arithmetic, 0.3–1 s per GB measured on a virtual machine). The faces are sorted
and renumbered again after the derivatives only when some vertex is not valid (faces next to
NaN voxels or a vanishing gradient are dropped). What is left on the calling thread is a few
numpy calls; ``IsoSurface.phases`` records wall and CPU per phase.
"""

from __future__ import annotations

import dataclasses
import functools
import threading
import time

import numpy as np

from ..errors import FcvrError
from ..volume import Volume
from . import derivatives as d
from . import mesh
from .noise import NoiseScale, edge_contrast, noise_level, noise_scale
from .parallel import aside, map_ordered, packets
from .tiles import TILE, Tiles, vertex_owners

__all__ = ["IsoSurface", "build_surface", "BLOCK"]

#: edge length, in cells, of a work-packet block (a power of two: :func:`.mesh.face_keys`)
BLOCK = 16
#: held while VTK's default cell storage is switched to 32 bits (:func:`_mesh`)
_CELL_STORAGE = threading.Lock()


@dataclasses.dataclass
class IsoSurface:
    """The triangulated isosurface ``f = iso`` with per-vertex geometry, in world units (mm).

    Attributes
    ----------
    points, normals : (N, 3) float32
        Vertex positions (LPS mm) and unit normals n = −∇f/|∇f| (out of the region above iso),
        numbered in order of first use by the sorted faces (neighbouring faces, neighbouring
        memory).
    shape : (N, 6) float32
        Geometry tensor S = −P H P/|∇f| (1/mm), components in :data:`derivatives.SYM` order.
    k1, k2 : (N,) float32
        Principal curvatures κ1 ≥ κ2 (1/mm).
    gradient : (N,) float32
        |∇f| in data units per mm.
    faces : (F, 3) int32
        Triangles (consistently oriented), sorted by block.
    edges : (E, 2) int32
        The mesh edges, vertex a < vertex b; a zero crossing on edge e is node e.
    face_edges : (F, 3) int32
        Edge of each triangle side: side j joins vertex j to vertex j + 1 (mod 3).
    edge_faces : (E, 2) int32
        The two triangles of each edge (the second is the first again on the volume's faces).
    block_start : (B + 1,) int64
        Faces of block b are ``faces[block_start[b]:block_start[b + 1]]``.
    tiles : Tiles
        Within each block, the faces sorted by ``TILE`` ³-cell tile (interactive mode's grid).
    cone_axis, cone_cos : (B, 3), (B,)
        Normal cone of each block: every vertex normal n has n·axis ≥ cos α.
    sphere_center, sphere_radius : (B, 3), (B,)
        Bounding sphere of each block's vertices.
    tile_cone_axis, tile_cone_cos, tile_sphere_center, tile_sphere_radius : (T, …)
        The same for each tile: the second level of the face-cluster hierarchy.
    tile_block_start : (B + 1,) int64
        Tiles of block b are ``tile_block_start[b]:tile_block_start[b + 1]``.
    tile_own_start, tile_foreign_start, tile_foreign, tile_foreign_owner : (T + 1,) int64,
        (T + 1,) int64, (≈ 0.3 N,) int32, (≈ 0.3 N,) int32
        Vertices tile t evaluates in a view (:func:`.tiles.vertex_owners`): its own
        ``tile_own_start[t]:…[t + 1]``, and the others its faces use,
        ``tile_foreign[tile_foreign_start[t]:…[t + 1]]``, with their owner tiles.
    suggestive_faces : (S,) int64
        Indices of faces that can carry a suggestive contour in some view (sorted).
    suggestive_block_start : (B + 1,) int64
        Candidates of block b are ``suggestive_faces[suggestive_block_start[b]:…[b + 1]]``.
    suggestive_tile_start : (T + 1,) int64
        The same per tile.
    feature_size : float
        ℓ (mm), half the diagonal of the surface's bounding box: the unit of the dimensionless
        suggestive strength D_ŵ κ_r · ℓ², which is then the same for a shape whatever its
        sampling, its size and the box around it (padding or cropping empty space around the
        object changes nothing; 1 for an empty surface).
    gradient_median : float
        Median |∇f| over the vertices: the unit of the contour strength.
    sigma : float
        The derivative scale (mm) the geometry was measured at.
    noise : NoiseScale or None
        What the default σ was chosen from (:mod:`.noise`); None when the caller gave σ.
    seconds : float
        Time this stage took.
    phases : dict
        Wall and process CPU seconds of each phase of this stage, in order (``{name: (wall,
        cpu)}``): CPU over wall is how many cores the phase kept busy.
    empty_reason : str
        Why there is no surface ("" when there is one).
    """

    points: np.ndarray
    normals: np.ndarray
    shape: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    gradient: np.ndarray
    faces: np.ndarray
    edges: np.ndarray
    face_edges: np.ndarray
    edge_faces: np.ndarray
    block_start: np.ndarray
    tiles: Tiles
    cone_axis: np.ndarray
    cone_cos: np.ndarray
    sphere_center: np.ndarray
    sphere_radius: np.ndarray
    tile_cone_axis: np.ndarray
    tile_cone_cos: np.ndarray
    tile_sphere_center: np.ndarray
    tile_sphere_radius: np.ndarray
    tile_block_start: np.ndarray
    tile_own_start: np.ndarray
    tile_foreign_start: np.ndarray
    tile_foreign: np.ndarray
    tile_foreign_owner: np.ndarray
    suggestive_faces: np.ndarray
    suggestive_block_start: np.ndarray
    suggestive_tile_start: np.ndarray
    feature_size: float
    gradient_median: float
    sigma: float = 0.0
    noise: NoiseScale | None = None
    seconds: float = 0.0
    phases: dict[str, tuple[float, float]] = dataclasses.field(default_factory=dict)
    empty_reason: str = ""

    @property
    def n_blocks(self) -> int:
        return len(self.block_start) - 1

    @functools.cached_property
    def irregular_edges(self) -> np.ndarray:
        """:func:`.mesh.irregular_edges` of this mesh, made on first use (the per-view stage's
        suggestive nodes read it; 15–20 ms on the chest CT) and shared by every extractor of
        the surface (:meth:`.LineExtractor.clone`)."""
        return mesh.irregular_edges(self.face_edges, len(self.edges))

    @functools.cached_property
    def candidate_tiles(self) -> np.ndarray:
        """Per tile: does it hold a candidate face of suggestive contours (made on first
        use, for every view's selection)."""
        return np.diff(self.suggestive_tile_start) > 0

    @classmethod
    def empty(cls, reason: str) -> IsoSurface:
        f3, i0 = np.zeros((0, 3), np.float32), np.zeros(0, np.int64)
        return cls(
            points=f3,
            normals=f3,
            shape=np.zeros((0, 6), np.float32),
            k1=f3[:, 0],
            k2=f3[:, 0],
            gradient=f3[:, 0],
            faces=np.zeros((0, 3), np.int32),
            edges=np.zeros((0, 2), np.int32),
            face_edges=np.zeros((0, 3), np.int32),
            edge_faces=np.zeros((0, 2), np.int32),
            block_start=np.zeros(1, np.int64),
            tiles=Tiles.empty(),
            cone_axis=f3,
            cone_cos=f3[:, 0],
            sphere_center=f3,
            sphere_radius=f3[:, 0],
            tile_cone_axis=f3,
            tile_cone_cos=f3[:, 0],
            tile_sphere_center=f3,
            tile_sphere_radius=f3[:, 0],
            tile_block_start=np.zeros(1, np.int64),
            tile_own_start=np.zeros(1, np.int64),
            tile_foreign_start=np.zeros(1, np.int64),
            tile_foreign=np.zeros(0, np.int32),
            tile_foreign_owner=np.zeros(0, np.int32),
            suggestive_faces=i0,
            suggestive_block_start=np.zeros(1, np.int64),
            suggestive_tile_start=np.zeros(1, np.int64),
            feature_size=1.0,
            gradient_median=1.0,
            empty_reason=reason,
        )


def _check(volume: Volume, iso: float) -> str:
    """Raise for volumes no curvature can be computed on; return why the surface is empty, or ""."""
    if min(volume.dimensions) < 3:
        raise FcvrError(
            f"line extraction needs at least 3 samples along every axis to compute curvature; "
            f"this volume has {volume.dimensions}"
        )
    if not np.isfinite(iso):
        raise FcvrError(f"the isovalue must be a finite number, got {iso}")
    lo, hi = volume.value_range
    if not np.isfinite(lo):
        return "the volume has no finite voxel"
    if lo == hi:
        return f"the volume is constant ({lo:g}): it has no isosurface"
    if not lo < iso <= hi:
        return f"isovalue {iso:g} is outside the data range ({lo:g}, {hi:g}]"
    return ""


def _mesh(array: np.ndarray, iso: float, threads: int) -> tuple[np.ndarray, np.ndarray]:
    """Flying-edges isosurface of ``array`` (z, y, x; finite) in index coordinates: points
    (N, 3) float32, faces (F, 3) int32 (views of VTK's own arrays).

    The filter runs on an index-space copy of the geometry (unit spacing, no direction) so that
    each vertex's grid edge can be read off its coordinates. Non-finite voxels are set below the
    isovalue for the filter; the faces next to them are dropped later, when their derivatives come
    out non-finite. Its triangles are stored with 32-bit vertex ids (VTK's cell arrays take
    the storage of :meth:`vtkCellArray.SetDefaultStorageIs64Bit` when they are made): half the
    memory of 64-bit ids, and the faces need no narrowing copy (on the chest CT: 47 MB instead
    of 94 MB touched for the first time, and 47 + 24 MB of copies fewer). Other threads making
    cell arrays meanwhile get 32-bit storage too, which every VTK algorithm accepts.
    """
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkSMPTools
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData
    from vtkmodules.vtkFiltersCore import vtkFlyingEdges3D

    image = vtkImageData()
    image.SetDimensions(*array.shape[::-1])
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(array.reshape(-1), deep=False))
    vtkSMPTools.SetBackend("STDThread")
    vtkSMPTools.Initialize(threads)
    fe = vtkFlyingEdges3D()
    fe.SetInputData(image)
    fe.SetValue(0, float(iso))
    fe.ComputeNormalsOff()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    with _CELL_STORAGE:
        wide = vtkCellArray.GetDefaultStorageIs64Bit()
        vtkCellArray.SetDefaultStorageIs64Bit(False)
        try:
            fe.Update()
        finally:
            vtkCellArray.SetDefaultStorageIs64Bit(wide)
    out = fe.GetOutput()
    if out.GetNumberOfCells() == 0:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.int32)
    pts = numpy_support.vtk_to_numpy(out.GetPoints().GetData())
    conn = numpy_support.vtk_to_numpy(out.GetPolys().GetConnectivityArray())
    return pts, conn.astype(np.int32, copy=False).reshape(-1, 3)


class _Clock:
    """Wall and process CPU seconds of consecutive phases."""

    def __init__(self) -> None:
        self.phases: dict[str, tuple[float, float]] = {}
        self._wall, self._cpu = time.perf_counter(), time.process_time()

    def lap(self, name: str) -> None:
        """End the phase ``name`` (begun at the previous lap)."""
        wall, cpu = time.perf_counter(), time.process_time()
        self.phases[name] = (wall - self._wall, cpu - self._cpu)
        self._wall, self._cpu = wall, cpu


def _read_only(array: np.ndarray) -> np.ndarray:
    """A read-only view of the voxels. numba compiles a kernel once per argument type, and
    read-only is part of the type: scans loaded through SimpleITK come read-only, arrays made
    in memory (the warm-up's) writable, so every voxel kernel sees read-only arrays, the
    types :mod:`.warmup` compiles."""
    view = array.view()
    view.flags.writeable = False
    return view


def _run(threads: int, tasks) -> list:
    """The results of the callables ``tasks``, run on ``threads`` threads."""
    return map_ordered(lambda task: task(), list(tasks), threads)


def _take(threads: int, x: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``x[index]`` (rows), gathered in packets on ``threads`` threads."""
    flat = x.reshape(len(x), -1)
    out = np.empty((len(index), flat.shape[1]), x.dtype)
    _run(
        threads,
        (
            lambda lo=lo, hi=hi: mesh.take_rows(flat, index[lo:hi], out[lo:hi])
            for lo, hi in packets(len(index), threads)
        ),
    )
    return out.reshape((len(index), *x.shape[1:]))


def _face_order(
    pts: np.ndarray, faces: np.ndarray, ok: np.ndarray, dims, threads: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Stable order of the faces all of whose vertices are ``ok``, by block and, within a
    block, by tile; the tiles' sort keys and where each tile's faces start in that order; the
    blocks per axis. (The other faces, next to non-finite voxels or a vanishing gradient, go
    to a last key of their own and are cut off.)"""
    dims = np.asarray(dims, np.int64)
    key = np.empty(len(faces), np.int64)
    (n_keys, nb), *_ = _run(
        threads,
        (
            lambda lo=lo, hi=hi: mesh.face_keys(
                pts, faces[lo:hi], ok, dims, BLOCK.bit_length() - 1, TILE.bit_length() - 1,
                key[lo:hi],
            )
            for lo, hi in packets(len(faces), threads)
        ),
    )
    order, first = mesh.counting_order(key, int(n_keys) + 1, threads)
    tile_key = np.flatnonzero(first[1:-1] > first[:-2])
    return order[: first[n_keys]], tile_key, first[tile_key], nb


def _sorted_faces(pts: np.ndarray, faces: np.ndarray, ok: np.ndarray, dims, threads: int):
    """:func:`_face_order` of the faces whose vertices are all ``ok``, and a callable waiting
    for those faces renumbered (:func:`.mesh.renumber`, begun :func:`.parallel.aside`); the
    tile keys are None when no face is left."""
    order, tile_key, tile_first, nb = _face_order(pts, faces, ok, dims, threads)
    if len(order) == 0:
        return None, None, None, nb
    ordered = _take(threads, faces, order)
    return aside(lambda: mesh.renumber(ordered, len(pts)), threads), tile_key, tile_first, nb


def _blocks(
    tile_key: np.ndarray, tile_first: np.ndarray, n_faces: int, nb: np.ndarray
) -> tuple[np.ndarray, Tiles]:
    """The block boundaries and the tiles of the sorted faces (:func:`_face_order`)."""
    per = BLOCK // TILE
    block_key, local_key = np.divmod(tile_key, per**3)
    new_block = np.r_[True, block_key[1:] != block_key[:-1]]
    start = np.r_[tile_first[new_block], n_faces].astype(np.int64)
    b = block_key[new_block]
    block_of_tile = np.cumsum(new_block) - 1
    block_cell = np.stack([b % nb[0], (b // nb[0]) % nb[1], b // (nb[0] * nb[1])], 1)
    local_cell = np.stack([local_key % per, (local_key // per) % per, local_key // per**2], 1)
    coords = block_cell[block_of_tile] * per + local_cell
    tiles = Tiles.build(np.r_[tile_first, n_faces].astype(np.int64), block_of_tile, coords)
    return start, tiles


def build_surface(
    volume: Volume, iso: float, threads: int, sigma: float | None = None
) -> IsoSurface:
    """Run the view-independent stage for ``volume`` at ``iso`` with ``threads`` threads.

    The isosurface is that of the data itself (the one the renderer shows); its derivatives are
    measured at scale ``sigma`` mm (see :mod:`.derivatives`; default: chosen from the scan's
    noise level, :mod:`.noise`; 0: raw central differences).

    Raises :class:`FcvrError` for a volume thinner than 3 samples or a non-finite isovalue;
    returns an empty surface (with ``empty_reason``) when the isovalue is outside the data, on a
    flat plateau or only next to NaN voxels.

    A mirrored grid is meshed as its :meth:`~fcvr_vtk.volume.Volume.right_handed` twin, so that
    the triangles (and with them the lines' orientation) wind the same way in patient space
    whatever order the voxels are stored in.
    """
    t0 = time.perf_counter()
    clock = _Clock()
    volume = volume.right_handed()
    iso = float(iso)
    reason = _check(volume, iso)
    if reason:
        return IsoSurface.empty(reason)
    finite = _read_only(volume.finite_array())
    clock.lap("checks")
    pts, faces = _mesh(finite, iso, threads)
    clock.lap("flying edges")
    if len(faces) == 0:
        return IsoSurface.empty(f"the volume has no isosurface at {iso:g}")
    lo, hi = volume.value_range
    min_gradient = 1e-6 * (hi - lo) / max(volume.spacing)
    dims = volume.dimensions
    # the faces in block order, renumbered on one thread while the others find the vertices'
    # grid edges and the noise level: the final order when every vertex comes out valid
    renumbered, tile_key, tile_first, nb = _sorted_faces(
        pts, faces, np.ones(len(pts), np.bool_), dims, threads
    )
    clock.lap("blocks")
    # the noise level (of the volume) beside the vertices' grid edges (of the mesh)
    grid_edges, edge_packets = d.vertex_edges(pts, dims)
    _run(threads, edge_packets)
    del edge_packets  # (they hold the grid edges, 63 MB on the chest CT, past their last use)
    noise = None
    if sigma is None:
        level, contrast = _run(
            threads,
            (lambda: noise_level(finite), lambda: edge_contrast(finite, *grid_edges[:2])),
        )
        noise = noise_scale(level, contrast, volume.spacing)
        sigma = noise.sigma
    del finite
    sorted_faces, used, slot = renumbered()
    del renumbered  # (with one thread, it holds the sorted faces)
    clock.lap("grid edges, noise, renumbering aside")
    sigma = float(sigma)
    # the geometry measured straight into the surface's numbering
    normals, shape, k1, k2, gmag, valid = d.vertex_geometry(
        _read_only(volume.array), volume.spacing, volume.direction, grid_edges, slot, len(used),
        sigma, min_gradient, threads,
    )
    del grid_edges
    clock.lap("derivatives")
    if not valid.all():  # faces to drop: sort and renumber the others again
        ok = np.zeros(len(pts), np.bool_)
        ok[used] = valid
        renumbered, tile_key, tile_first, nb = _sorted_faces(pts, faces, ok, dims, threads)
        if tile_key is None:
            return IsoSurface.empty(f"the isosurface at {iso:g} has no defined normal")
        sorted_faces, kept, _ = renumbered()
        del renumbered
        rows = slot[kept]  # (their rows in the first numbering)
        normals, shape, k1, k2, gmag = (
            _take(threads, x, rows) for x in (normals, shape, k1, k2, gmag)
        )
        used = kept
    faces = sorted_faces
    del sorted_faces
    start, tiles = _blocks(tile_key, tile_first, len(faces), nb)
    clock.lap("renumber again, tiles")
    points = np.empty((len(used), 3), np.float32)
    geometry = [np.asarray(x, float) for x in (volume.origin, volume.spacing, volume.direction)]
    corners = _run(
        threads,
        (
            lambda lo=lo, hi=hi: mesh.to_world(pts, used[lo:hi], *geometry, points[lo:hi])
            for lo, hi in packets(len(used), threads)
        ),
    )
    del pts, used, slot  # (the stage's peak memory comes next, in the edge table)
    low = np.min([c[0] for c in corners], axis=0)
    high = np.max([c[1] for c in corners], axis=0)
    feature = float(np.linalg.norm(high - low) / 2) or 1.0
    clock.lap("world points")

    def median() -> float:
        return float(np.median(gmag)) or 1.0

    edges, face_edges, edge_faces = mesh.edges(faces, len(points), threads)
    clock.lap("edges")
    # the independent passes side by side (packets of the cones and spheres, and sequential
    # kernels or numpy calls)
    tile_block_start = np.searchsorted(tiles.block, np.arange(len(start))).astype(np.int64)
    (block_bounds, tile_bounds), bound_packets = mesh.cluster_bounds(
        points, normals, faces, start, tiles.start, tile_block_start, threads
    )
    owners, gmed, sfaces, *_ = _run(
        threads,
        (
            lambda: vertex_owners(faces, tiles.start, len(points)),
            median,
            lambda: mesh.hyperbolic_faces(faces, k1, k2),
            *bound_packets,
        ),
    )
    del bound_packets
    clock.lap("bounds, owners")
    cone_axis, cone_cos, center, radius = block_bounds
    return IsoSurface(
        points=points,
        normals=normals,
        shape=shape,
        k1=k1,
        k2=k2,
        gradient=gmag,
        faces=faces,
        edges=edges,
        face_edges=face_edges,
        edge_faces=edge_faces,
        block_start=start,
        tiles=tiles,
        cone_axis=cone_axis,
        cone_cos=cone_cos,
        sphere_center=center,
        sphere_radius=radius,
        tile_cone_axis=tile_bounds[0],
        tile_cone_cos=tile_bounds[1],
        tile_sphere_center=tile_bounds[2],
        tile_sphere_radius=tile_bounds[3],
        tile_block_start=tile_block_start,
        tile_own_start=owners[0],
        tile_foreign_start=owners[1],
        tile_foreign=owners[2],
        tile_foreign_owner=owners[3],
        suggestive_faces=sfaces,
        suggestive_block_start=np.searchsorted(sfaces, start),
        suggestive_tile_start=np.searchsorted(sfaces, tiles.start),
        feature_size=feature,
        gradient_median=gmed,
        sigma=sigma,
        noise=noise,
        seconds=time.perf_counter() - t0,
        phases=clock.phases,
    )

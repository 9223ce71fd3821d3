"""Contours and suggestive contours of the focus isosurface, as chained polylines.

The object-space line drawings of Burns et al. (2005), as extended by the thesis (§3.3.4.2): the
whole isosurface is searched (full mode, no line missed) on all cores, in blocks of neighbouring
cells. Two stages:

1. view-independent (:func:`~fcvr_vtk.lines.surface.build_surface`, cached by
   :class:`LineExtractor`): isosurface, normals, geometry tensor, block bounds;
2. per view: n·v at every vertex, κ_r at the vertices of faces that can carry a suggestive
   contour, zero crossings on faces → oriented segments → polylines.

Suggestive contours (DeCarlo et al. 2003, §3–4) are the zeros of κ_r where D_w κ_r > 0, on the
front-facing surface, kept only where

* the angle between v and the tangent plane is at least ``min_angle_deg`` (θ_c: close to a
  contour the radial curvature's zero is unstable and duplicates the contour), and
* the dimensionless strength D_ŵ κ_r · ℓ² is at least ``min_strength`` (t_d; ℓ is the feature
  size, half the diagonal of the volume's box, so that a shape gives the same strengths whatever
  its sampling): weak zero crossings, where κ_r barely changes sign, are the flicker DeCarlo et
  al. filter out.

D_ŵ κ_r is the derivative of κ_r along ŵ = w/|w| on the surface, from the area-weighted gradient of
the linear κ_r over the two triangles that share each crossing point.

**Interactive** mode (thesis §3.3.4.2: "exchanges line drawing reliability for reduced
computational costs"; Burns et al. seed from the previous frame) searches only the faces near the
previous frame's lines of the same kind — the tiles (:mod:`.tiles`) that held them and the tiles
around them, more rings of them the more the camera turned — and evaluates n·v and κ_r only at
those faces' vertices; a camera move of a few degrees shifts lines by less than that reach, so
little is missed (BENCHMARKS.md measures how little). The first call, or a call after one that
found no lines, searches everything. It saves only the search: the crossing points, their
filters and the chaining cost what the lines drawn cost, in either mode. Where lines are sparse
(smooth shapes) that halves a view; on real scans, whose lines lie within a few cells of almost
every face and whose line-proportional work is most of a view, it saves next to nothing.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence

import numpy as np

from ..errors import FcvrError, ParameterError
from ..volume import Volume
from . import chain, nodes, tiles
from .parallel import map_ordered, map_runs, packets, pooled, resolve_threads
from .surface import IsoSurface, build_surface
from .view import Eye, block_visibility, dot, eye_of, radial_curvature, view_vectors

__all__ = ["LineExtractor", "extract_lines", "KINDS", "MODES", "CONTOUR", "SUGGESTIVE"]

KINDS = ("contours", "suggestive")
MODES = ("full", "interactive")
#: values of the cell array ``kind``
CONTOUR, SUGGESTIVE = 0, 1
#: default thresholds (DeCarlo et al.'s θ_c and t_d)
MIN_ANGLE_DEG = 5.0
MIN_STRENGTH = 2.0
#: n·v slack of the cheap per-face front-facing pre-test of suggestive contours (the exact test
#: is at the crossing points)
FRONT_SLACK = 0.05
#: interactive mode computes n·v and κ_r only at the searched faces' vertices when it searches
#: fewer faces than this share of the surface
SUBSET_FACES = 0.5
#: smallest per-view packet (faces, vertices or crossing points) run beside another. Two threads
#: gain nothing on numpy calls over fewer elements, and lose: each call then lasts about as long
#: as handing the GIL back to the thread that waits for it (BENCHMARKS.md, "Thread scaling of
#: numpy work against packet size"). Surfaces of up to ~2.5·10⁵ faces therefore run per view on
#: one thread, larger ones on all.
VIEW_PACKET = 1 << 17


def _kinds(kinds: str | Iterable[str]) -> tuple[str, ...]:
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    unknown = [k for k in kinds if k not in KINDS]
    if unknown:
        raise FcvrError(f"unknown line kind {', '.join(unknown)}; known: {', '.join(KINDS)}")
    return kinds


def _checked_sigma(volume: Volume, sigma: float) -> float:
    """``sigma`` when it is a finite scale from 0 to the volume's diagonal (a wider Gaussian only
    flattens the whole volume, and a huge one cannot be built)."""
    diagonal = float(np.linalg.norm((np.asarray(volume.dimensions) - 1) * volume.spacing))
    value = float(sigma)
    if not (math.isfinite(value) and 0 <= value <= diagonal):
        raise ParameterError(
            f"sigma must be between 0 and {diagonal:.4g} mm (the volume's diagonal), got {value:g}"
        )
    return value


class LineExtractor:
    """Line extraction from one volume at one isovalue, keeping the view-independent stage.

    Parameters
    ----------
    volume : Volume
        The scan; derivatives use its spacing and direction matrix.
    iso : float
        The focus isovalue, in the volume's units. The region above it is "inside": normals point
        out of it.
    threads : int, optional
        Worker threads (default: every CPU). The output does not depend on it.
    sigma : float, optional
        Scale (mm) at which derivatives are measured: the standard deviation of a Gaussian
        applied before differencing (default: the finest voxel spacing; 0: none). Curvature of
        raw scans is mostly noise; see :func:`~fcvr_vtk.lines.surface.smoothed`.

    Examples
    --------
    >>> ex = LineExtractor(volume, iso=300)                     # doctest: +SKIP
    >>> lines = ex.extract(Camera(azimuth=30), mode="full")      # doctest: +SKIP
    >>> ex.timings["view_dependent_s"]                           # doctest: +SKIP
    """

    def __init__(
        self, volume: Volume, iso: float, threads: int | None = None, sigma: float | None = None
    ) -> None:
        self.volume = volume
        self.iso = float(iso)
        self.threads = resolve_threads(threads)
        self.sigma = None if sigma is None else _checked_sigma(volume, sigma)
        self._surface: IsoSurface | None = None
        self._previous: dict[str, np.ndarray] = {}
        self._previous_eye: Eye | None = None
        self.timings: dict[str, float] = {}

    def clone(self) -> LineExtractor:
        """A new extractor sharing this one's view-independent stage, with its own interactive
        state (the previous frame's lines), e.g. for a second view of the same surface."""
        other = LineExtractor(self.volume, self.iso, self.threads, self.sigma)
        other._surface = self.surface
        other.timings = {"view_independent_s": self.surface.seconds}
        return other

    @property
    def surface(self) -> IsoSurface:
        """The view-independent stage, computed on first use."""
        if self._surface is None:
            self._surface = build_surface(self.volume, self.iso, self.threads, self.sigma)
            self.timings["view_independent_s"] = self._surface.seconds
        return self._surface

    def extract(
        self,
        camera,
        kinds: str | Sequence[str] = KINDS,
        mode: str = "full",
        threads: int | None = None,
        min_angle_deg: float = MIN_ANGLE_DEG,
        min_strength: float = MIN_STRENGTH,
    ):
        """Lines of ``kinds`` for ``camera`` as a ``pyvista.PolyData`` of polylines.

        Cell data ``kind`` (0 contour, 1 suggestive); point data ``strength``: |∇f| relative to its
        median on the surface for contours, D_ŵ κ_r · ℓ² for suggestive contours. ``camera`` is a
        scene camera, a ``ViewGeometry`` or a ``vtkCamera``. ``mode`` is ``"full"`` or
        ``"interactive"`` (see the module docstring).
        """
        kinds = _kinds(kinds)
        if mode not in MODES:
            raise FcvrError(f"unknown mode {mode!r}; known: {', '.join(MODES)}")
        if not (math.isfinite(min_angle_deg) and 0 <= min_angle_deg < 90):
            raise FcvrError(f"min_angle_deg must be in [0, 90), got {min_angle_deg}")
        if not math.isfinite(min_strength):
            raise FcvrError(f"min_strength must be finite, got {min_strength}")
        surface = self.surface
        eye = eye_of(camera, self.volume)
        t0 = time.perf_counter()
        threads = self.threads if threads is None else resolve_threads(threads)
        parts: dict[str, tuple] = {}
        if len(surface.faces):
            selected = self._select(surface, eye, kinds, mode)
            searched = sum(len(f) for f in selected.values())
            if mode == "full" or searched > SUBSET_FACES * len(surface.faces):
                # (nearly) every vertex is used: finding which would cost more than it saves
                every = {"contours": None, "suggestive": surface.suggestive_vertices}
                where = {k: every[k] for k in kinds}
            else:
                where = {
                    k: _vertices_of(surface, f, k == "suggestive") for k, f in selected.items()
                }
            nv, kr = self._vertex_functions(surface, eye, where, threads)
            thresholds = (min_angle_deg, min_strength)
            parts = self._lines(surface, eye, selected, nv, kr, threads, *thresholds)
        self.timings["view_dependent_s"] = time.perf_counter() - t0
        return _polydata(parts)

    # -- per-view steps -------------------------------------------------------------------
    def _lines(
        self,
        surface: IsoSurface,
        eye: Eye,
        selected: dict[str, np.ndarray],
        nv: np.ndarray,
        kr: np.ndarray,
        threads: int,
        min_angle_deg: float,
        min_strength: float,
    ) -> dict[str, tuple]:
        """(points, strength, (offsets, connectivity)) of each kind's lines on the ``selected``
        faces, in two pooled passes: segments on runs of faces, then values at runs of their
        crossing points (:mod:`.nodes`); the faces carrying lines seed interactive mode."""
        near = nv >= math.sin(math.radians(min_angle_deg)) - FRONT_SLACK
        phi = {"contours": (nv, None), "suggestive": (kr, near)}
        parts = {}
        segments = map_runs(
            lambda kind, ids: nodes.segments(surface, ids, *phi[kind]),
            selected,
            threads,
            VIEW_PACKET,
        )
        numbered = {
            k: nodes.number(len(surface.edges), start, end)
            for k, (start, end, _) in segments.items()
        }

        def values(kind: str, edges: np.ndarray) -> tuple:
            if kind == "contours":
                return nodes.contour_nodes(surface, edges, nv)
            return nodes.suggestive_nodes(surface, eye, edges, kr, min_angle_deg, min_strength)

        found = map_runs(values, {k: n[0] for k, n in numbered.items()}, threads, VIEW_PACKET)
        self._previous.update((k, np.zeros(0, np.int64)) for k in selected)
        for kind, (points, strength, *ok) in found.items():
            _, start, end = numbered[kind]
            fids = segments[kind][2]
            if ok:  # suggestive: both ends must pass the thresholds
                start, end, fids, points, strength = nodes.compact(
                    ok[0].take(start) & ok[0].take(end), start, end, fids, points, strength
                )
            parts[kind] = (points, strength, start, end)
            self._previous[kind] = fids
        self._previous_eye = eye
        chained = map_ordered(
            lambda k: chain.polylines(parts[k][2], parts[k][3], len(parts[k][0])),
            list(parts),
            pooled(threads, (len(p[2]) for p in parts.values()), VIEW_PACKET),
        )
        return {k: (*parts[k][:2], lines) for k, lines in zip(list(parts), chained)}

    def _vertex_functions(self, surface: IsoSurface, eye: Eye, where: dict, threads: int):
        """n·v and κ_r at the vertices ``where[kind]`` (None: all) each kind needs, in packets.

        Both are needed at a suggestive candidate (n·v for the front-facing test), so n·v is
        computed on the union.
        """
        n = len(surface.points)
        nv = np.zeros(n, np.float32)
        kr = np.zeros(n, np.float32)

        def functions(task):
            idx, curvature = task
            v = view_vectors(eye, np.take(surface.points, idx, axis=0))
            normals = np.take(surface.normals, idx, axis=0)
            if not curvature:
                nv[idx] = dot(v, normals)
                return
            mean = (surface.k1.take(idx) + surface.k2.take(idx)) / 2
            kr[idx], nv[idx] = radial_curvature(
                v, normals, np.take(surface.shape, idx, axis=0), mean
            )

        tasks = []
        for kind, curvature in (("contours", False), ("suggestive", True)):
            if kind in where:
                idx = np.arange(n) if where[kind] is None else where[kind]
                tasks += [
                    (idx[a:b], curvature)
                    for a, b in packets(len(idx), threads, VIEW_PACKET, per_thread=1)
                ]
        map_ordered(functions, tasks, pooled(threads, (len(t[0]) for t in tasks), VIEW_PACKET))
        return nv, kr

    def _select(self, surface: IsoSurface, eye: Eye, kinds, mode: str) -> dict[str, np.ndarray]:
        """Face indices each kind searches: culled blocks out; in interactive mode only the
        tiles around the previous frame's lines."""
        contour_blocks, front_blocks = block_visibility(surface, eye)
        turn = _turn_deg(self._previous_eye, eye)
        out = {}
        for kind in kinds:
            blocks = contour_blocks if kind == "contours" else front_blocks
            suggestive = kind == "suggestive"
            previous = self._previous.get(kind)
            if mode == "interactive" and previous is not None and len(previous):
                rings = tiles.rings_for(kind, turn)
                near = blocks.take(surface.tiles.block) & surface.tiles.around(previous, rings)
                faces = surface.suggestive_faces if suggestive else slice(None)
                chosen = np.flatnonzero(near.take(surface.tiles.face_tile[faces]))
            else:
                start = surface.suggestive_block_start if suggestive else surface.block_start
                chosen = _ranges(start, blocks)
            out[kind] = surface.suggestive_faces.take(chosen) if suggestive else chosen
        return out


def _turn_deg(previous: Eye | None, eye: Eye) -> float:
    """The angle (degrees) between the view directions of ``previous`` and ``eye``."""
    if previous is None:
        return 0.0
    cos = float(np.clip(np.dot(previous.direction, eye.direction), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def _ranges(start: np.ndarray, selected: np.ndarray) -> np.ndarray:
    """Indices ``i`` with ``start[r] <= i < start[r + 1]`` for the ``selected`` ranges r."""
    starts, stops = start[:-1][selected], start[1:][selected]
    sizes = stops - starts
    total = int(sizes.sum())
    if total == start[-1]:
        return np.arange(total)
    offsets = np.repeat(starts - np.r_[0, np.cumsum(sizes)[:-1]], sizes)
    return np.arange(total) + offsets


def _vertices_of(surface: IsoSurface, face_ids: np.ndarray, across_edges: bool) -> np.ndarray:
    """Sorted vertices of the faces ``face_ids`` and, ``across_edges``, of the faces that share
    an edge with them: D_ŵ κ_r at a crossing point reads κ_r on both triangles of its edge, one
    of which may lie outside the faces searched."""
    if across_edges:
        sides = np.take(surface.face_edges, face_ids, axis=0).reshape(-1)
        face_ids = np.take(surface.edge_faces, sides, axis=0).reshape(-1)
    used = np.zeros(len(surface.points), bool)
    used[np.take(surface.faces, face_ids, axis=0).reshape(-1)] = True
    return np.flatnonzero(used)


def _polydata(parts: dict):
    """``pyvista.PolyData`` of the polylines of every kind, contours first."""
    import pyvista as pv

    points, strength, offsets, conn, kind = [], [], [np.zeros(1, np.int64)], [], []
    n_points = n_conn = 0
    for code, name in enumerate(KINDS):
        if name not in parts:
            continue
        p, st, (off, cn) = parts[name]
        points.append(p)
        strength.append(st)
        offsets.append(off[1:] + n_conn)
        conn.append(cn + n_points)
        kind.append(np.full(len(off) - 1, code, np.uint8))
        n_points += len(p)
        n_conn += len(cn)
    poly = pv.PolyData()
    if n_points:
        poly.points = np.concatenate(points).astype(np.float32)
        poly.lines = pv.CellArray.from_arrays(np.concatenate(offsets), np.concatenate(conn))
    poly.point_data["strength"] = np.concatenate(strength or [np.zeros(0)]).astype(np.float32)
    poly.cell_data["kind"] = np.concatenate(kind or [np.zeros(0, np.uint8)])
    return poly


def extract_lines(
    volume: Volume,
    iso: float,
    camera,
    kinds: str | Sequence[str] = KINDS,
    mode: str = "full",
    threads: int | None = None,
    **thresholds: float,
):
    """Contours and suggestive contours of ``volume``'s isosurface at ``iso`` seen by ``camera``.

    A one-shot :class:`LineExtractor`; keep one of those to move the camera without recomputing
    the view-independent stage. ``thresholds``: ``min_angle_deg`` (default
    :data:`MIN_ANGLE_DEG`) and ``min_strength`` (default :data:`MIN_STRENGTH`).
    Returns a ``pyvista.PolyData`` of polylines with cell data ``kind`` (0 contour,
    1 suggestive) and point data ``strength``; it is empty when ``iso`` is outside the data or
    the surface is flat.
    """
    unknown = set(thresholds) - {"min_angle_deg", "min_strength"}
    if unknown:
        raise FcvrError(f"unknown threshold {', '.join(sorted(unknown))}")
    return LineExtractor(volume, iso, threads).extract(camera, kinds, mode, **thresholds)

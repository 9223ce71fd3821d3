"""Contours and suggestive contours of the focus isosurface, as chained polylines.

The object-space line drawings of Burns et al. (2005), as extended by the thesis (§3.3.4.2): the
whole isosurface is searched (full mode, no line missed) on all cores, in blocks of neighbouring
cells. Two stages:

1. view-independent (:func:`~fcvr_vtk.lines.surface.build_surface`, cached by
   :class:`LineExtractor`): isosurface, normals, geometry tensor, block bounds;
2. per view: n·v and κ_r once at each vertex of the face clusters the hierarchy of normal cones
   cannot rule out, zero crossings on their faces → oriented segments → polylines.

Suggestive contours (DeCarlo et al. 2003, §3–4) are the zeros of κ_r where D_w κ_r > 0, on the
front-facing surface, kept only where

* the angle between v and the tangent plane is at least ``min_angle_deg`` (θ_c: close to a
  contour the radial curvature's zero is unstable and duplicates the contour), and
* the dimensionless strength D_ŵ κ_r · ℓ² is at least ``min_strength`` (t_d; ℓ is the feature
  size, half the diagonal of the surface's bounding box, so that a shape gives the same
  strengths whatever its sampling and the box around it): weak zero crossings, where κ_r barely changes sign, are the flicker DeCarlo et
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
filters and the chaining cost what the lines drawn cost, in either mode, and the seeded search
costs time of its own. On smooth shapes, whose lines are sparse, a view costs up to an eighth
less than in full mode; on real scans, whose lines lie within a few cells of almost every face
and whose line-proportional work is most of a view, it costs more (BENCHMARKS.md; in five runs
1.03–1.43× a full view on the shared scans, with one 0.94×), and the window's "auto" mode then
drags in full mode.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence

import numpy as np

from ..errors import FcvrError, ParameterError
from ..scene import Clip, Region
from ..volume import Volume
from ..volume_input import VolumeLike, as_volume
from ..jit import kernel
from . import chain, crossings, tiles
from .parallel import Graph, packets, resolve_threads
from .surface import IsoSurface, build_surface
from .view import Eye, cluster_visibility, eye_of

__all__ = ["LineExtractor", "extract_lines", "KINDS", "MODES", "CONTOUR", "SUGGESTIVE"]

KINDS = ("contours", "suggestive")
MODES = ("full", "interactive")
#: values of the cell array ``kind``
CONTOUR, SUGGESTIVE = 0, 1
#: default thresholds (DeCarlo et al.'s θ_c and t_d)
MIN_ANGLE_DEG = 5.0
MIN_STRENGTH = 2.0
#: default minimum length of a suggestive polyline, in voxels of the finest spacing
MIN_LENGTH_VOXELS = 3.0
#: n·v slack of the cheap per-face front-facing pre-test of suggestive contours (the exact test
#: is at the crossing points)
FRONT_SLACK = 0.05
#: fewest faces (or crossing points) per per-view packet run beside another: below that,
#: handing a packet to a second thread costs more than it saves
VIEW_PACKET = 1 << 14
#: shares of the tile pass's weight dealt out in rounds of one run a thread, largest first
#: (:func:`_guided_shares`)
GUIDED_ROUNDS = (0.7, 0.2, 0.1)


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
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`); derivatives use its spacing and direction
        matrix.
    iso : float
        The focus isovalue, in the volume's units. The region above it is "inside": normals point
        out of it.
    threads : int, optional
        Worker threads (default: every CPU). The output does not depend on it.
    sigma : float, optional
        Scale (mm) at which derivatives are measured: the standard deviation of a Gaussian
        applied before differencing (default: chosen from the scan's noise level relative to
        the isovalue's contrast, from one voxel of the finest spacing for a noise-free shape to
        2.5; see :mod:`fcvr_vtk.lines.noise`; 0: none). Curvature of raw scans is mostly noise;
        ``extractor.surface.sigma`` is the scale used.
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array.

    Examples
    --------
    >>> ex = LineExtractor(volume, iso=300)                     # doctest: +SKIP
    >>> lines = ex.extract(Camera(azimuth=30), mode="full")      # doctest: +SKIP
    >>> ex.timings["view_dependent_s"]                           # doctest: +SKIP
    """

    def __init__(
        self,
        volume: VolumeLike,
        iso: float,
        threads: int | None = None,
        sigma: float | None = None,
        *,
        spacing: Sequence[float] | None = None,
    ) -> None:
        volume = as_volume(volume, spacing)
        self.volume = volume
        self.iso = float(iso)
        self.threads = resolve_threads(threads)
        self.sigma = None if sigma is None else _checked_sigma(volume, sigma)
        self._surface: IsoSurface | None = None
        self._previous: dict[str, np.ndarray] = {}
        self._previous_eye: Eye | None = None
        self._scratch: _Scratch | None = None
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
        min_length: float | None = None,
    ):
        """Lines of ``kinds`` for ``camera`` as a ``pyvista.PolyData`` of polylines.

        Cell data ``kind`` (0 contour, 1 suggestive); point data ``strength``: |∇f| relative to its
        median on the surface for contours, D_ŵ κ_r · ℓ² for suggestive contours. ``camera`` is a
        scene camera, a ``ViewGeometry`` or a ``vtkCamera``. ``mode`` is ``"full"`` or
        ``"interactive"`` (see the module docstring). Suggestive polylines shorter than
        ``min_length`` mm are dropped (default :data:`MIN_LENGTH_VOXELS` of the finest voxel
        spacing; 0 keeps all): on real scans the short ones are loops around noise.
        """
        kinds = _kinds(kinds)
        if mode not in MODES:
            raise FcvrError(f"unknown mode {mode!r}; known: {', '.join(MODES)}")
        if not (math.isfinite(min_angle_deg) and 0 <= min_angle_deg < 90):
            raise FcvrError(f"min_angle_deg must be in [0, 90), got {min_angle_deg}")
        if not math.isfinite(min_strength):
            raise FcvrError(f"min_strength must be finite, got {min_strength}")
        if min_length is None:
            min_length = MIN_LENGTH_VOXELS * min(self.volume.spacing)
        if not (math.isfinite(min_length) and min_length >= 0):
            raise FcvrError(f"min_length must be a length ≥ 0 (mm), got {min_length}")
        surface = self.surface
        # the view's whole cost as a caller waits for it, output included (its PolyData, 0.7 ms
        # on the chest CT, serial, is a part of every view the window draws)
        t0 = time.perf_counter()
        eye = eye_of(camera, self.volume)
        threads = self.threads if threads is None else resolve_threads(threads)
        output = None
        if len(surface.faces):
            selected = self._select(surface, eye, kinds, mode, threads)
            output = self._lines(
                surface, eye, selected, threads, min_angle_deg, min_strength, min_length
            )
        lines = _polydata(output)
        self.timings["view_dependent_s"] = time.perf_counter() - t0
        return lines

    # -- per-view steps -------------------------------------------------------------------
    def _lines(
        self,
        surface: IsoSurface,
        eye: Eye,
        selected: dict[str, np.ndarray],
        threads: int,
        min_angle_deg: float,
        min_strength: float,
        min_length: float = 0.0,
    ) -> _Output:
        """The lines of each kind on the ``selected`` tiles, in compiled packets: segments on
        runs of tiles, then per kind the crossed edges numbered, values at runs of their
        crossing points and the chaining; the faces carrying lines seed interactive mode. The
        packets are the tasks of one :class:`.parallel.Graph`, so that a thread done early
        starts the next step of either kind instead of waiting at a barrier for the other (a
        contour's chaining needs only its node numbers, so it runs beside the suggestive
        contours' node values or their chaining). Each kind's steps write their results into
        the view's :class:`_Output` in place."""
        view = _view(eye)
        if self._scratch is None:
            self._scratch = _Scratch(surface)
        scratch = self._scratch
        near_min = math.sin(math.radians(min_angle_deg)) - FRONT_SLACK
        count = surface.tiles.count
        off = np.zeros(count, bool)
        contour_on = selected.get("contours", off)
        suggestive_on = selected.get("suggestive", off)
        visited = scratch.buffer("visited", count, np.bool_)
        union = scratch.buffer("union", count, np.int64)
        sums = scratch.buffer("tile sums", count, np.int64, 3)
        n = _visited_tiles(contour_on, suggestive_on, scratch.tile_faces, scratch.tile_candidates,
                           scratch.tile_vertices, visited, union, sums)
        union, sums = union[:n], sums[:n]
        faces, candidates = (int(sums[-1, 1]), int(sums[-1, 2])) if n else (0, 0)
        self.timings["faces_visited"] = (faces + candidates) / max(
            1, len(surface.faces) * len(selected)
        )
        parts, room = _split_ids(union, sums, threads)
        with_radial = "suggestive" in selected
        # each part's segments in its own slice of buffers with room for all of its faces
        total_c, total_s = faces, candidates
        buffers = [scratch.buffer(f"contour {i}", total_c, np.int32) for i in range(3)], [
            scratch.buffer(f"suggestive {i}", total_s, np.int32) for i in range(3)
        ] + [scratch.buffer("gradient", total_s, np.float32, 4)]
        at = np.cumsum([(0, 0)] + room, axis=0)

        counts = [(0, 0)] * len(parts)

        def segments(index):
            part, (c0, s0), (nc, ns) = parts[index], at[index], room[index]
            c = [b[c0 : c0 + nc] for b in buffers[0]]
            s = [b[s0 : s0 + ns] for b in buffers[1]]
            counts[index] = crossings.tile_segments(
                part, visited, contour_on, suggestive_on, surface.tile_own_start,
                surface.tile_foreign_start, surface.tile_foreign, surface.tile_foreign_owner,
                surface.tiles.start, scratch.candidate, surface.faces, surface.face_edges,
                surface.points, surface.normals, surface.shape, surface.k1, surface.k2, *view,
                near_min, with_radial, scratch.flags, scratch.facing, scratch.kr, *c, *s,
            )

        nodes, values, seeds = {}, {}, {}
        kinds = [kind for kind in KINDS if kind in selected]
        output: list[_Output] = []  # made by the first kind's numbering

        def numbered(kind):
            # the parts' runs moved up behind one another, in place: (start, end, face, gradient)
            column = KINDS.index(kind)
            n = 0
            for offset, count in zip(at[:, column], counts):
                if offset != n:
                    for b in buffers[column]:
                        b[n : n + count[column]] = b[offset : offset + count[column]]
                n += count[column]
            start, end, face, *gradient = (b[:n] for b in buffers[column])
            gradient = gradient[0] if gradient else _NO_GRADIENT
            if kind == "contours":  # the next view's seeds (the suggestive ones: kept's)
                face = face.copy()
            m = len(start)
            node_edge = scratch.buffer(f"node edge {kind}", 2 * m, np.int32)
            first, last = (scratch.buffer(f"{s} {kind}", m, np.int32) for s in ("first", "last"))
            count = crossings.number(start, end, *scratch.numbering(kind), node_edge, first, last)
            node_edge = node_edge[:count]
            if kind == "suggestive":  # which triangles' gradients the segments hold
                ends = [scratch.buffer(f"node {side}", count, np.int32) for side in ("from", "to")]
                crossings.node_segments(first, last, *ends)
            else:
                ends = (_NONE, _NONE)
            nodes[kind] = node_edge, first, last, *ends, face, gradient
            if kind == kinds[0]:  # its nodes are the output's first points
                # a later kind's m segments have at most 2 m nodes
                later = sum(c[KINDS.index(k)] for c in counts for k in kinds[1:])
                segments = sum(c[KINDS.index(k)] for c in counts for k in kinds)
                output.append(_Output(count + 2 * later, segments))
            if kind == "contours":
                values[kind] = output[0].points[:count], output[0].strength[:count], None
            else:  # renumbered into the output when chained
                values[kind] = (
                    scratch.buffer(f"points {kind}", count, np.float32, 3),
                    scratch.buffer(f"strength {kind}", count, np.float32),
                    scratch.buffer("ok", count, np.bool_),
                )

        node_values = self._node_values(
            surface, eye, selected, nodes, values, min_angle_deg, min_strength, visited
        )

        def polylines(kind):
            _, start, end, _, _, face, _ = nodes[kind]
            points, strength, ok = values[kind]
            out = output[0]
            if ok is not None:  # suggestive: both ends must pass the thresholds
                m = len(start)
                kept = [scratch.buffer(f"kept {n}", m, np.int32) for n in ("start", "end")]
                kept.append(np.empty(m, face.dtype))  # the next view's seeds: not scratch
                count = crossings.kept(ok, start, end, face, *kept)
                start, end, face = (b[:count] for b in kept)
            m, n = len(start), len(points)
            p0, l0, c0 = out.end
            # contours straight into the output; suggestive ones into scratch, then filtered
            # into the output after the contours
            if ok is None:
                lines = out.offsets[l0:], out.conn[c0:]
            else:
                lines = (scratch.buffer("chain offsets", m + 1, np.int64),
                         scratch.buffer("chain connectivity", 2 * m, np.int64))
            offsets, conn = chain.polylines(
                start, end, n, scratch.buffer(f"chain {kind}", 2 * n + m, np.int32),
                scratch.buffer(f"marks {kind}", 2 * m, np.bool_),
                scratch.buffer(f"links {kind}", 4 * m + 1, np.int64), lines,
            )
            if ok is not None:
                into = out.offsets[l0:], out.conn[c0:], out.points[p0:], out.strength[p0:]
                offsets, conn, points, _ = chain.drop_short(
                    offsets, conn, points, strength, min_length, into, (p0, c0)
                )
            out.end = p0 + len(points), l0 + len(offsets) - 1, c0 + len(conn)
            out.lines[kind] = len(offsets) - 1
            seeds[kind] = face

        # ranks: the suggestive contours' chain of steps is the longest, so its steps go first
        graph = Graph()
        segmented = [graph.add(lambda i=i: segments(i), rank=6) for i in range(len(parts))]
        chained = []
        for kind, kind_room in zip(KINDS, (total_c, total_s)):
            if kind not in kinds:
                continue
            suggestive = kind == "suggestive"
            done = graph.add(lambda k=kind: numbered(k), segmented, rank=5 if suggestive else 4)
            # the node count is known only when numbered: each packet takes its share of it
            shares = len(packets(2 * kind_room, threads, VIEW_PACKET, per_thread=2))
            valued = [
                graph.add(lambda k=kind, j=j, n=shares: node_values(k, j, n), [done],
                          rank=3 if suggestive else 0)
                for j in range(shares)
            ]
            # a contour's chaining needs only its node numbers; suggestive ones are kept by
            # their nodes' tests, and follow the contours in the output (made by the first
            # kind's numbering)
            after = [done, *valued, *chained] if suggestive else [done]
            chained.append(graph.add(lambda k=kind: polylines(k), after,
                                     rank=2 if suggestive else 1))
        graph.run(threads)

        self._previous.update((k, np.zeros(0, np.int64)) for k in selected)
        self._previous.update(seeds)
        self._previous_eye = eye
        return output[0]

    def _node_values(
        self, surface, eye, kinds, nodes, values, min_angle_deg, min_strength, visited
    ):
        """A function computing share ``j`` of ``shares`` of the crossing points of a kind:
        their points, strengths and (suggestive) threshold tests, into ``values[kind]`` (κ_r is
        known at the vertices of the ``visited`` tiles)."""
        view = _view(eye)
        min_sin = math.sin(math.radians(min_angle_deg))
        # made here (first use), not by two packets at once
        irregular = surface.irregular_edges if "suggestive" in kinds else None

        def run(kind, j, shares):
            node_edge, _, _, node_from, node_to, face, gradient = nodes[kind]
            points, strength, ok = values[kind]
            lo, hi = (round(i * len(node_edge) / shares) for i in (j, j + 1))
            if kind == "contours":
                crossings.contour_nodes(
                    surface.edges, node_edge, lo, hi, surface.points, self._scratch.facing,
                    surface.gradient, surface.gradient_median, points, strength,
                )
            else:
                crossings.suggestive_nodes(
                    surface.edges, surface.edge_faces, irregular, surface.faces,
                    node_edge, node_from, node_to, face, gradient, lo, hi, surface.points,
                    surface.normals, surface.shape, surface.k1, surface.k2, *view,
                    self._scratch.kr, surface.tiles.face_tile, visited, min_sin, min_strength,
                    surface.feature_size**2, points, strength, ok,
                )

        return run

    def _select(
        self, surface: IsoSurface, eye: Eye, kinds, mode: str, threads: int = 1
    ) -> dict[str, np.ndarray]:
        """The tiles (bool per tile) each kind searches: those the face-cluster hierarchy cannot
        rule out (for suggestive contours, of those with candidate faces); in interactive mode
        only those around the previous frame's lines."""
        contour_tiles, front_tiles = cluster_visibility(surface, *_view(eye), threads)
        front_tiles = front_tiles & surface.candidate_tiles
        turn = _turn_deg(self._previous_eye, eye)
        out = {}
        for kind in kinds:
            tiles_ = contour_tiles if kind == "contours" else front_tiles
            previous = self._previous.get(kind)
            if mode == "interactive" and previous is not None and len(previous):
                rings = tiles.rings_for(kind, turn)
                tiles_ = tiles_ & surface.tiles.around(previous, rings)
            out[kind] = tiles_
        return out


_NONE = np.zeros(0, np.int32)
_NO_GRADIENT = np.zeros((0, 4), np.float32)


class _Scratch:
    """Per-view work arrays of one extractor, allocated once: flag bytes
    (:data:`.crossings.FACING` …), n·v (float64) and κ_r (float32) per vertex, the candidate
    faces of suggestive contours as one byte per face, and per kind the numbering's scratch
    (:meth:`numbering`), so that both kinds are numbered side by side; and the work arrays of a
    view's steps (:meth:`buffer`), kept from view to view.
    On the chest CT fresh arrays each view cost ~6500 page faults, ~20 ms of system time (load
    ~2, this machine)."""

    def __init__(self, surface: IsoSurface) -> None:
        self.flags = np.zeros(len(surface.points), np.uint8)
        self.facing = np.zeros(len(surface.points), np.float64)
        self.kr = np.zeros(len(surface.points), np.float32)
        self.candidate = np.zeros(len(surface.faces), np.uint8)
        self.candidate[surface.suggestive_faces] = 1
        # per tile: faces, suggestive candidates, vertices evaluated (the weights of a view's
        # split; 0.6 of a view's 1.3 ms before its first packet, made each view)
        self.tile_faces = np.diff(surface.tiles.start)
        self.tile_candidates = np.diff(surface.suggestive_tile_start)
        self.tile_vertices = np.diff(surface.tile_own_start) + np.diff(surface.tile_foreign_start)
        self.n_edges = len(surface.edges)
        self._numbering: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self._buffers: dict[str, np.ndarray] = {}

    def buffer(self, name: str, n: int, dtype, width: int = 0) -> np.ndarray:
        """The first ``n`` rows (of ``width`` columns when given) of the work array ``name``,
        grown by a quarter when short. Its contents are left from the previous view; a name
        belongs to one step of one view at a time."""
        shape = (n, width) if width else (n,)
        buffer = self._buffers.get(name)
        fits = buffer is not None and buffer.shape[1:] == shape[1:] and buffer.dtype == dtype
        if not fits or len(buffer) < n:
            grown = n if not fits else max(n, len(buffer) + len(buffer) // 4)
            buffer = self._buffers[name] = np.empty((grown, *shape[1:]), dtype)
        return buffer[:n]

    def numbering(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """The scratch of :func:`.crossings.number` for ``kind``: a node per mesh edge (never
        initialised: read only where written in the same call), and a bit per mesh edge, all 0
        (the call leaves them 0)."""
        if kind not in self._numbering:
            self._numbering[kind] = (
                np.empty(self.n_edges, np.int32), np.zeros((self.n_edges + 63) >> 6, np.uint64)
            )
        return self._numbering[kind]


def _view(eye: Eye) -> tuple[np.ndarray, float]:
    """(e, sp) of :func:`.crossings.toward_eye`: the vector towards the eye from p is e − sp p."""
    if eye.parallel:
        return -np.asarray(eye.direction, float), 0.0
    return np.asarray(eye.position, float), 1.0


def _turn_deg(previous: Eye | None, eye: Eye) -> float:
    """The angle (degrees) between the view directions of ``previous`` and ``eye``."""
    if previous is None:
        return 0.0
    cos = float(np.clip(np.dot(previous.direction, eye.direction), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def tiles_of(surface: IsoSurface, face_ids: np.ndarray) -> np.ndarray:
    """The tiles (bool per tile) holding ``face_ids``."""
    out = np.zeros(surface.tiles.count, bool)
    out[surface.tiles.face_tile.take(face_ids)] = True
    return out


@kernel
def _visited_tiles(contour_on, suggestive_on, tile_faces, tile_candidates, tile_vertices,
                   visited, union, sums):
    """The tiles either kind searches: ``visited`` (one bool per tile), their ids in order into
    ``union`` and, in the rows of ``sums``, the running totals over them of the split's weight
    (vertices evaluated and faces searched), of the contour faces and of the suggestive
    candidates; returns how many. One pass, not a dozen numpy passes over every tile (0.8 ms of
    the chest CT view's serial start). Serial: on two threads, the second run's rows moved up
    behind the first's and its totals shifted cost more than the thread saves (0.70 against
    0.50 ms on the chest CT)."""
    n = weight = faces = candidates = 0
    for t in range(len(visited)):
        on = contour_on[t] | suggestive_on[t]
        visited[t] = on
        if on:
            f, c = tile_faces[t] * contour_on[t], tile_candidates[t] * suggestive_on[t]
            weight += tile_vertices[t] + f + c
            faces += f
            candidates += c
            union[n] = t
            sums[n, 0], sums[n, 1], sums[n, 2] = weight, faces, candidates
            n += 1
    return n


def _split_ids(ids: np.ndarray, sums: np.ndarray, threads: int):
    """``ids`` cut into runs by weight, from the running totals of :func:`_visited_tiles`:
    with several threads the shares of :func:`_guided_shares`, largest first; with each run's
    (contour faces, suggestive candidates)."""
    if len(ids) == 0:
        return [], []
    cum = sums[:, 0]
    ends = np.cumsum(_guided_shares(int(cum[-1]), threads))[:-1]
    cuts = np.searchsorted(cum, [round(f * cum[-1]) for f in ends])
    bounds = [0, *cuts.tolist(), len(ids)]
    parts, room = [], []
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b > a:
            before = sums[a - 1, 1:] if a else (0, 0)
            parts.append(ids[a:b])
            room.append((int(sums[b - 1, 1] - before[0]), int(sums[b - 1, 2] - before[1])))
    return parts, room


def _guided_shares(weight: int, threads: int) -> list[float]:
    """The tile pass's runs as shares of its ``weight``, in the order the graph hands them out:
    a round of :data:`GUIDED_ROUNDS`' shares split over the threads, largest round first, and
    none below :data:`VIEW_PACKET` (a round too small is left in the first).

    Equal runs, one a thread, finish together only when every thread runs at full speed. When
    another tenant of the host takes part of one CPU, the thread on it ends its run late and
    the others wait for it, since every later step needs all the segments (a 2-thread timeline
    on the chest CT, with a process taking 40 % of one CPU: a thread idle 15 ms of a 74 ms
    view; docs/lines.md). With the small last rounds the slowed thread
    takes fewer runs. Chest CT, 2 threads, 48 views each, the two splits interleaved: on a quiet
    machine 49.8 against 49.5 ms median (noise); with a process pinned to one CPU taking 40 % of
    it, 65.8 against 70.0 ms median, 56.2 against 59.9 best."""
    count = max(1, min(threads, weight // VIEW_PACKET))
    if count < threads or threads == 1:
        return [1 / count] * count
    small = [f for f in GUIDED_ROUNDS[1:] if f * weight / threads >= VIEW_PACKET]
    rounds = [1 - sum(small), *small]
    return [f / threads for f in rounds for _ in range(threads)]


class _Output:
    """A view's polylines, contours first: arrays the steps of :meth:`LineExtractor._lines`
    write into in place, so that none copies another's result and the view's last serial step
    only wraps them (:func:`_polydata`; it copied them, 1.7 ms on the chest CT). Allocated
    when the first kind is numbered, with room for bounds: that kind's nodes and at most 2 m
    nodes of a later kind's m segments; at most a polyline per segment, and a polyline's
    connectivity at most twice its segments. ``end`` = (points, lines, connectivity entries)
    written so far, ``lines`` the lines of each kind."""

    def __init__(self, nodes: int, segments: int) -> None:
        self.points = np.empty((nodes, 3), np.float32)
        self.strength = np.empty(nodes, np.float32)
        self.offsets = np.empty(segments + 1, np.int64)
        self.offsets[0] = 0
        self.conn = np.empty(2 * segments, np.int64)
        self.end = (0, 0, 0)
        self.lines: dict[str, int] = {}


def _polydata(output: _Output | None):
    """``pyvista.PolyData`` of the polylines of ``output`` (none: empty), on the starts of its
    arrays. Built on VTK's own classes, then wrapped: pyvista's setters cost 0.72 against 0.52 ms
    on the chest CT, on a view's serial end."""
    import pyvista as pv
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    if output is None:
        output = _Output(0, 0)
    n_points, n_lines, n_conn = output.end
    kind = np.empty(n_lines, np.uint8)
    l0 = 0
    for name, count in output.lines.items():
        kind[l0 : l0 + count] = KINDS.index(name)
        l0 += count
    poly = vtkPolyData()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(output.points[:n_points]))
    poly.SetPoints(points)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(output.offsets[: n_lines + 1]), numpy_to_vtk(output.conn[:n_conn]))
    poly.SetLines(cells)
    for data, name, values in ((poly.GetPointData(), "strength", output.strength[:n_points]),
                               (poly.GetCellData(), "kind", kind)):
        array = numpy_to_vtk(values)
        array.SetName(name)
        data.AddArray(array)
    return pv.PolyData(poly)


def extract_lines(
    volume: VolumeLike,
    iso: float,
    camera,
    kinds: str | Sequence[str] = KINDS,
    mode: str = "full",
    threads: int | None = None,
    *,
    spacing: Sequence[float] | None = None,
    sigma: float | None = None,
    clip: Clip | None = None,
    region: Region | None = None,
    aspect: float = 1.0,
    **thresholds: float,
):
    """Contours and suggestive contours of ``volume``'s isosurface at ``iso`` seen by ``camera``.

    A one-shot :class:`LineExtractor`; keep one of those to move the camera without recomputing
    the view-independent stage.

    Parameters
    ----------
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`).
    iso : float
        The isovalue, in the volume's units.
    camera : Camera, scene.camera, ViewGeometry or vtkCamera
        The view (a pyvista plotter's ``plotter.camera`` is a ``vtkCamera``).
    kinds : str or sequence of str
        ``"contours"`` and/or ``"suggestive"``.
    mode : str
        ``"full"`` (every line) or ``"interactive"`` (near the previous frame's lines).
    threads : int, optional
        Worker threads (default every CPU).
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array.
    sigma : float, optional
        Derivative scale (mm; default: from the noise level, see :class:`LineExtractor`).
    clip, region : scene.clip (Clip), scene.region (Region), optional
        Cut the lines as they cut the volume (:func:`fcvr_vtk.region.cut_lines`): no line where
        the clip cuts away or outside the focus region.
    aspect : float
        The viewport's width / height, which places a lens region.
    **thresholds : float
        ``min_angle_deg`` (default :data:`MIN_ANGLE_DEG`), ``min_strength`` (default
        :data:`MIN_STRENGTH`) and ``min_length`` (mm; default :data:`MIN_LENGTH_VOXELS` voxels).

    Returns
    -------
    pyvista.PolyData
        Polylines with cell data ``kind`` (0 contour, 1 suggestive) and point data
        ``strength``; empty when ``iso`` is outside the data or the surface is flat.
        ``lines.save("lines.vtp")`` writes them.

    Examples
    --------
    >>> import numpy as np, fcvr_vtk as fc
    >>> z, y, x = np.mgrid[-1:1:40j, -1:1:40j, -1:1:40j]
    >>> ball = 1 - np.sqrt(x**2 + y**2 + z**2)
    >>> lines = fc.extract_lines(ball, 0.5, fc.Camera(azimuth=30), kinds="contours")
    >>> lines.n_lines >= 1 and set(lines.cell_data["kind"]) == {0}
    True
    """
    unknown = set(thresholds) - {"min_angle_deg", "min_strength", "min_length"}
    if unknown:
        raise FcvrError(f"unknown threshold {', '.join(sorted(unknown))}")
    extractor = LineExtractor(volume, iso, threads, sigma, spacing=spacing)
    lines = extractor.extract(camera, kinds, mode, **thresholds)
    if clip is None and region is None:
        return lines
    from ..region import cut_scene_lines

    return cut_scene_lines(lines, extractor.volume, camera, clip, region, aspect, strict=True)

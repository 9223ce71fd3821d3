"""Tiles: the fine grid on which interactive mode follows the previous frame's lines.

Burns et al. (2005) keep line drawings interactive by seeding each frame's search from the
previous frame's lines, since a small camera move shifts them only a little. Searching whole
16³-cell blocks around them gains nothing on real scans, whose lines touch almost every block;
the search region must hug the lines. Within each block the faces are therefore also sorted by
``TILE`` ³-cell tile, so that a tile is a contiguous run of faces, and each tile knows its 26
neighbours: interactive mode searches the tiles that held lines and the tiles up to ``rings``
tiles away from them, i.e. every face within ``TILE`` · ``rings`` cells of the previous lines.
A line on a surface of curvature radius R moves by about R·θ when the view turns by θ, so the
number of rings grows with the angle the camera turned since the previous frame: one ring per
``RING_DEG`` degrees.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..jit import kernel

__all__ = ["Tiles", "TILE", "RING_DEG", "rings_for", "vertex_owners"]

#: edge length, in cells, of a tile (a power of two that divides the block edge)
TILE = 4
#: camera turn (degrees) covered by each ring of tiles searched around the previous lines, per
#: kind: suggestive contours move faster than contours (κ_r's zeros slide along the flat
#: direction of saddles, DeCarlo et al. 2003 §4)
RING_DEG = {"contours": 5.0, "suggestive": 2.0}


def rings_for(kind: str, turn_deg: float) -> int:
    """Rings of tiles to search for ``kind`` after the camera turned by ``turn_deg`` degrees."""
    return max(1, math.ceil(turn_deg / RING_DEG[kind] - 1e-9))


@dataclasses.dataclass
class Tiles:
    """Tiles of the isosurface's faces (which are sorted by block, then by tile).

    Attributes
    ----------
    start : (T + 1,) int64
        Faces of tile t are ``faces[start[t]:start[t + 1]]``.
    block : (T,) int64
        The block each tile lies in.
    neighbours : (T, 27) int32
        Row t: the tiles at the 27 offsets of tile t's 3×3×3 neighbourhood (offset 0 included),
        T where none; a tile's row is contiguous for :meth:`around`'s search.
    face_tile : (F,) int32
        The tile of each face.
    """

    start: np.ndarray
    block: np.ndarray
    neighbours: np.ndarray
    face_tile: np.ndarray

    @property
    def count(self) -> int:
        return len(self.start) - 1

    @classmethod
    def empty(cls) -> Tiles:
        i0 = np.zeros(0, np.int64)
        return cls(np.zeros(1, np.int64), i0, np.zeros((0, 27), np.int32), i0.astype(np.int32))

    @classmethod
    def build(cls, start: np.ndarray, block: np.ndarray, coords: np.ndarray) -> Tiles:
        """Tiles from their face ranges ``start``, blocks and integer tile coordinates (T, 3)."""
        count = len(block)
        neighbours = np.empty((count, 27), np.int32)
        _neighbour_table(np.asarray(coords, np.int64), neighbours)
        face_tile = np.repeat(np.arange(count, dtype=np.int32), np.diff(start))
        return cls(start, block, neighbours, face_tile)

    def around(self, face_ids: np.ndarray, rings: int) -> np.ndarray:
        """Tiles within ``rings`` tiles of the tiles of ``face_ids`` (bool per tile).

        A breadth-first search from the seed tiles, each ring from the previous ring's new
        tiles only. It replaced a dilation of the whole grid per ring (27 gathers of every
        tile's flag): on the chest CT's 90,826 tiles, at a 3° step, 16–21 ms per view against
        6.4–7.6 ms (both beside a test run), on the view's serial path (docs/lines.md).
        A face id outside the surface raises ``IndexError``."""
        on = np.zeros(self.count + 1, np.uint8)
        frontier = np.empty(self.count, np.uint32)
        bad = _around(
            self.face_tile.view(np.uint32), face_ids, self.neighbours.view(np.uint32), rings, on,
            frontier,
        )
        if bad >= 0:
            faces = len(self.face_tile)
            raise IndexError(f"face {face_ids[bad]} is not one of the surface's {faces}")
        return on[: self.count].view(bool)


@kernel
def _around(face_tile, face_ids, neighbours, rings, on, frontier):
    """:meth:`Tiles.around` into ``on`` (T + 1 zeros; entry T, "no neighbour", is held on
    during the search so that it is never listed, and cleared at the end); ``frontier`` is
    scratch for T tile ids. Tile indices unsigned (:mod:`fcvr_vtk.jit`, negative indices).
    Returns −1, or the position in ``face_ids`` of the first id that is not a face (the kernel
    reads without bounds checks: a bad id would read past ``face_tile``)."""
    count = len(on) - 1
    n_faces = len(face_tile)
    for i in range(len(face_ids)):
        if face_ids[i] < 0 or face_ids[i] >= n_faces:
            return i
    on[count] = 1
    n = 0
    for i in range(len(face_ids)):
        t = face_tile[face_ids[i]]
        if on[t] == 0:
            on[t] = 1
            frontier[n] = t
            n += 1
    first = 0
    for _ in range(rings):
        last = n
        for i in range(first, last):
            t = frontier[i]
            for j in range(27):
                u = neighbours[t, j]
                if on[u] == 0:
                    on[u] = 1
                    frontier[n] = u
                    n += 1
        first = last
    on[count] = 0
    return -1


@kernel
def _neighbour_table(coords, out):
    """``out[t, j]``: the tile at offset j (i fastest, then j, then k, each −1, 0, 1) of tile t,
    whose integer coordinates are ``coords[t]``; T where there is none. A dense grid of tile
    numbers with a margin of one tile, so that no lookup wraps around or leaves it."""
    count = coords.shape[0]
    lo = np.empty(3, np.int64)
    dims = np.empty(3, np.int64)
    for c in range(3):
        lo[c] = coords[:, c].min() - 1
        dims[c] = coords[:, c].max() - lo[c] + 2
    grid = np.full((dims[2], dims[1], dims[0]), count, np.int32)
    for t in range(count):
        grid[coords[t, 2] - lo[2], coords[t, 1] - lo[1], coords[t, 0] - lo[0]] = t
    for t in range(count):
        x, y, z = coords[t, 0] - lo[0], coords[t, 1] - lo[1], coords[t, 2] - lo[2]
        col = 0
        for k in range(-1, 2):
            for j in range(-1, 2):
                for i in range(-1, 2):
                    out[t, col] = grid[z + k, y + j, x + i]
                    col += 1


@kernel
def _vertex_owners(faces, start, owner, stamp, own, foreign_start, foreign):
    """:func:`vertex_owners` into the given arrays (``stamp`` all −1 on entry; ``foreign``
    sized for every face corner); returns how many foreign entries there are."""
    count = len(start) - 1
    used = n = 0
    for t in range(count):
        own[t] = used
        foreign_start[t] = n
        for f in range(start[t], start[t + 1]):
            for j in range(3):
                v = faces[f, j]
                if v >= used:  # first use (first-use numbering: v == used)
                    for u in range(used, v + 1):
                        owner[u] = t
                    used = v + 1
                elif owner[v] != t and stamp[v] != t:
                    stamp[v] = t
                    foreign[n] = v
                    n += 1
    own[count] = used
    foreign_start[count] = n
    return n


def vertex_owners(
    faces: np.ndarray, start: np.ndarray, n_vertices: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Which tile evaluates each vertex once per view: its owner, the tile of the first face
    using it. Vertices are numbered in order of first use by the sorted faces, so tile t owns
    the contiguous run ``own[t]:own[t + 1]``; the other vertices its faces use (owned by an
    earlier tile, which a view may skip) are ``foreign[foreign_start[t]:foreign_start[t + 1]]``,
    each once, with their owners in ``foreign_owner``. Returns (own, foreign_start, foreign,
    foreign_owner). (Arrays allocated by numpy, :mod:`fcvr_vtk.jit` "big arrays"; ``foreign``
    is a view of a buffer sized for every face corner, whose pages beyond it are never
    touched.)"""
    count = len(start) - 1
    owner = np.empty(n_vertices, np.int32)
    own = np.empty(count + 1, np.int64)
    foreign_start = np.empty(count + 1, np.int64)
    foreign = np.empty(3 * len(faces), np.int32)
    n = _vertex_owners(
        faces, start, owner, np.full(n_vertices, -1, np.int32), own, foreign_start, foreign
    )
    foreign = foreign[:n]
    return own, foreign_start, foreign, owner.take(foreign)

"""Interactive mode: searched only near the previous frame's lines, and missing little."""

from __future__ import annotations

import numpy as np
import pytest
from lines_fixtures import torus_distance

from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import LineExtractor
from fcvr_vtk.lines.compare import missed_fraction
from fcvr_vtk.lines.view import eye_of


@pytest.fixture(scope="module")
def extractor():
    return LineExtractor(torus_distance(64), 0.0)


@pytest.mark.parametrize("step", [2.0, 5.0])
def test_interactive_mode_misses_under_one_percent_of_the_length(extractor, step):
    follow = extractor.clone()
    follow.extract(Camera(azimuth=30, elevation=20))
    for i in range(1, 6):
        camera = Camera(azimuth=30 + i * step, elevation=20)
        fast = follow.extract(camera, mode="interactive")
        assert missed_fraction(extractor.extract(camera), fast, tolerance=1.0) < 0.01


def test_interactive_mode_searches_near_the_previous_lines_farther_after_a_larger_turn(
    extractor, monkeypatch
):
    from fcvr_vtk.lines import extract as extract_module

    every = lambda surface, *_: (np.ones(surface.tiles.count, bool),) * 2  # noqa: E731
    monkeypatch.setattr(extract_module, "cluster_visibility", every)  # the rings alone
    follow = extractor.clone()
    follow.extract(Camera(azimuth=30, elevation=20))
    surface = extractor.surface

    def searched(azimuth: float) -> np.ndarray:
        eye = eye_of(Camera(azimuth=azimuth, elevation=20), extractor.volume)
        tiles = follow._select(surface, eye, ("contours",), "interactive")["contours"]
        return np.flatnonzero(tiles.take(surface.tiles.face_tile))

    small, large = searched(32), searched(42)
    assert 0 < len(small) < 0.8 * len(surface.faces) and len(large) > len(small)
    assert np.isin(small, large).all()


def test_tile_neighbourhoods_are_symmetric_and_hold_the_tile(extractor):
    tiles = extractor.surface.tiles
    own = np.arange(tiles.count)
    assert (tiles.neighbours == own[:, None]).any(axis=1).all()
    rows, offsets = np.nonzero(tiles.neighbours < tiles.count)
    pairs = set(zip(rows.tolist(), tiles.neighbours[rows, offsets].tolist()))
    assert all((b, a) in pairs for a, b in pairs)
    assert np.array_equal(np.bincount(tiles.face_tile), np.diff(tiles.start))


def _dilated(tiles, face_ids: np.ndarray, rings: int) -> np.ndarray:
    """The slow obvious :meth:`Tiles.around`: the seed tiles, then ``rings`` times every tile
    with a neighbour on (a whole-grid dilation over the neighbour table)."""
    on = np.zeros(tiles.count + 1, bool)
    on[tiles.face_tile[face_ids]] = True
    for _ in range(rings):
        on[: tiles.count] = np.logical_or.reduce(on[tiles.neighbours], axis=1)
    return on[: tiles.count]


@pytest.mark.parametrize("kind", ["contours", "suggestive"])
def test_the_tiles_around_the_lines_are_those_a_dilation_of_the_grid_reaches(extractor, kind):
    follow = extractor.clone()
    follow.extract(Camera(azimuth=35, elevation=15))
    tiles, seeds = extractor.surface.tiles, follow._previous[kind]
    assert len(seeds)
    reached = []
    for rings in range(5):
        near = tiles.around(seeds, rings)
        assert near.dtype == bool and np.array_equal(near, _dilated(tiles, seeds, rings))
        reached.append(near.sum())
    assert reached[0] < reached[1] < reached[2] < tiles.count  # a real search, not everything
    assert not tiles.around(seeds[:0], 3).any()
    for bad in (-1, len(tiles.face_tile)):
        with pytest.raises(IndexError, match=f"face {bad} is not one of the surface's"):
            tiles.around(np.append(seeds, bad), 1)


def test_small_packets_on_many_threads_give_bitwise_the_same_lines(extractor, monkeypatch):
    """Packets small enough that every pass is split and pooled, in both modes."""
    from test_lines_robust import assert_same

    from fcvr_vtk.lines import extract as extract_module

    monkeypatch.setattr(extract_module, "VIEW_PACKET", 64)
    paths = []
    for threads in (1, 2, 5):
        follow = extractor.clone()
        paths.append(
            [follow.extract(Camera(azimuth=30, elevation=20), threads=threads)]
            + [
                follow.extract(
                    Camera(azimuth=30 + 4 * i, elevation=20), mode="interactive", threads=threads
                )
                for i in range(1, 4)
            ]
        )
    for other in paths[1:]:
        for a, b in zip(paths[0], other):
            assert_same(a, b)


def test_a_search_of_only_the_line_faces_finds_the_full_mode_lines(extractor):
    """κ_r is needed beyond the faces searched: D_ŵ κ_r reads both triangles of a crossed edge."""
    from test_lines_robust import assert_same

    from fcvr_vtk.lines.extract import MIN_ANGLE_DEG, MIN_STRENGTH, _polydata, tiles_of

    full = extractor.clone()
    camera = Camera(azimuth=40, elevation=25)
    lines = full.extract(camera, min_length=0)  # _lines does not drop short polylines
    surface, eye = full.surface, eye_of(camera, full.volume)
    selected = {k: tiles_of(surface, f) for k, f in full._previous.items() if len(f)}
    found = full._lines(surface, eye, selected, 1, MIN_ANGLE_DEG, MIN_STRENGTH)
    assert_same(lines, _polydata(found))


def test_every_vertex_has_one_owner_tile_and_each_tile_lists_the_others_it_uses(extractor):
    """The own runs partition the vertices; a tile's faces use its own run and its foreign
    list, exactly (a slow per-tile set comparison)."""
    surface = extractor.surface
    own, fstart = surface.tile_own_start, surface.tile_foreign_start
    assert own[0] == 0 and own[-1] == len(surface.points) and (np.diff(own) >= 0).all()
    for t in range(0, surface.tiles.count, 7):
        used = set(surface.faces[surface.tiles.start[t] : surface.tiles.start[t + 1]].ravel())
        mine = set(range(own[t], own[t + 1]))
        foreign = surface.tile_foreign[fstart[t] : fstart[t + 1]]
        assert len(set(foreign)) == len(foreign)
        assert used == mine | set(foreign) and not mine & set(foreign)
        owners = np.searchsorted(own, foreign, side="right") - 1
        assert np.array_equal(surface.tile_foreign_owner[fstart[t] : fstart[t + 1]], owners)


def test_a_view_of_a_few_tiles_evaluates_the_vertices_their_skipped_neighbours_own(extractor):
    """Searching only the line tiles of view A, right after a view B that left every vertex
    value stale, gives view A's full-mode lines: the vertices those tiles share with skipped
    tiles were evaluated for A."""
    from test_lines_robust import assert_same

    from fcvr_vtk.lines.extract import MIN_ANGLE_DEG, MIN_STRENGTH, _polydata, tiles_of

    a, b = Camera(azimuth=40, elevation=25), Camera(azimuth=130, elevation=-30)
    full = extractor.clone()
    lines = full.extract(a, min_length=0)
    selected = {k: tiles_of(full.surface, f) for k, f in full._previous.items() if len(f)}
    follow = extractor.clone()
    follow.extract(b)
    found = follow._lines(
        follow.surface, eye_of(a, follow.volume), selected, 1, MIN_ANGLE_DEG, MIN_STRENGTH
    )
    assert_same(lines, _polydata(found))

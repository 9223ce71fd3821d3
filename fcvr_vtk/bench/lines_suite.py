"""Benchmark ``lines``: the object-space line extractor (issue 4).

- view-independent stage time, per-view time of contours, suggestive contours and both (full and
  interactive mode), peak memory, on synthetic tori (64³, 128³, 256³), the classic engine and
  aneurism, and an abdominal CT;
- thread scaling 1 → 2 threads of both stages;
- interactive against full mode along a camera path: time against missed length (the share of
  full-mode line length farther than one voxel from every interactive-mode line);
- the app's extractor against a per-cell Python reference (:mod:`.lines_reference`): speed ratio
  and agreement (share of each one's length within one voxel of the other's lines).
"""

from __future__ import annotations

import statistics
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..camera import Camera, volume_view
from ..lines import CONTOUR, KINDS, SUGGESTIVE, LineExtractor
from ..lines.compare import missed_fraction
from ..lines.extract import MIN_ANGLE_DEG, MIN_STRENGTH, _polydata, tiles_of
from ..lines.tiles import RING_DEG, TILE
from ..lines.view import eye_of
from ..volume import Volume
from .lines_reference import reference_lines, smoothed
from .load_suite import shared_data
from .result import Plot, Series, SuiteResult, Table

#: (name, file under ../shared/data, isovalue)
SHARED = (
    ("engine", "classic/engine.vti", 180.0),
    ("aneurism", "classic/aneurism.vti", 80.0),
    ("ct-abdomen", "ct-abdomen-nifti/example_ct.nii.gz", 220.0),
)
VIEWS = 8
STEP_DEG = 3.0
PATH_STEPS_DEG = (2.0, 5.0, 10.0)
GOAL_VIEW_MS = 50.0
GOAL_VI_S = 1.5
GOAL_SCALING = 1.6
THRESHOLDS = (MIN_ANGLE_DEG, MIN_STRENGTH)


def torus_volume(n: int, major: float, minor: float) -> Volume:
    """Signed distance (positive inside) to a torus about z, centred in an n³ box of 1-mm voxels."""
    axis = np.arange(n) - (n - 1) / 2
    x, y, z = np.meshgrid(axis, axis, axis, indexing="ij")
    field = minor - np.hypot(np.hypot(x, y) - major, z)
    return Volume.from_array(field.astype(np.float32), origin=[axis[0]] * 3, order="xyz")


def _datasets(quick: bool) -> list[tuple[str, Volume, float]]:
    from ..io import load

    sizes = (64, 128) if quick else (64, 128, 256)
    out = [(f"torus {n}³", torus_volume(n, 0.28 * n, 0.12 * n), 0.0) for n in sizes]
    for name, rel, iso in SHARED[:1] if quick else SHARED:
        path = Path(shared_data()) / rel
        if path.exists():
            out.append((name, load(path), iso))
    return out


def _path(step: float, count: int = VIEWS) -> list[Camera]:
    return [Camera(azimuth=30 + i * step, elevation=20) for i in range(count)]


def _view_ms(ex: LineExtractor, kinds, mode: str = "full", threads: int | None = None) -> float:
    """Median per-view milliseconds along the camera path (interactive: seeded frame by frame)."""
    follow = ex.clone()
    times = []
    for camera in _path(STEP_DEG):
        follow.extract(camera, kinds, mode, threads=threads)
        times.append(follow.timings["view_dependent_s"])
    return 1000 * statistics.median(times)


def _peak_mb(volume: Volume, iso: float) -> tuple[float, float]:
    """Peak numpy memory (MB) of the view-independent stage and of one full view."""
    tracemalloc.start()
    ex = LineExtractor(volume, iso)
    assert ex.surface is not None  # the view-independent stage, computed here
    stage = tracemalloc.get_traced_memory()[1]
    tracemalloc.reset_peak()
    before = tracemalloc.get_traced_memory()[0]
    ex.extract(_path(STEP_DEG)[0])
    view = tracemalloc.get_traced_memory()[1] - before
    tracemalloc.stop()
    return stage / 2**20, view / 2**20


def _stages(data) -> Table:
    rows = []
    for name, volume, iso in data:
        ex = LineExtractor(volume, iso)
        surface = ex.surface
        lines = ex.extract(_path(STEP_DEG)[0])
        stage_mb, view_mb = _peak_mb(volume, iso)
        kinds = np.asarray(lines.cell_data["kind"])
        rows.append(
            {
                "dataset": name,
                "dims": "×".join(map(str, volume.dimensions)),
                "iso": iso,
                "faces": len(surface.faces),
                "view-indep. s": surface.seconds,
                "contours ms": _view_ms(ex, ("contours",)),
                "suggestive ms": _view_ms(ex, ("suggestive",)),
                "both ms": _view_ms(ex, KINDS),
                "both interactive ms": _view_ms(ex, KINDS, "interactive"),
                "polylines c/s": f"{(kinds == CONTOUR).sum()}/{(kinds == SUGGESTIVE).sum()}",
                "peak MB stage/view": f"{stage_mb:.0f}/{view_mb:.0f}",
            }
        )
    return Table(
        "Stage times (2 threads)",
        list(rows[0]),
        rows,
        note=(
            f"Median over {VIEWS} views {STEP_DEG:g}° apart (elevation 20°). Goals: "
            f"view-independent ≤ {GOAL_VI_S} s, both kinds full ≤ {GOAL_VIEW_MS:g} ms per view "
            "for a 256³ isosurface. Peak MB: numpy allocations of the stage (tracemalloc), "
            "beyond the volume."
        ),
    )


def _interleaved(run, rounds: int = 3) -> dict[int, tuple[float, float]]:
    """Median wall and CPU seconds of ``run(threads)`` for 1 and 2 threads, alternated
    ``rounds`` times so that both see the same load from the machine's other users."""
    wall: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(rounds):
        for t in wall:
            t0, c0 = time.perf_counter(), time.process_time()
            run(t)
            wall[t].append(time.perf_counter() - t0)
            cpu[t].append(time.process_time() - c0)
    return {t: (statistics.median(wall[t]), statistics.median(cpu[t])) for t in wall}


def _scaling(data) -> Table:
    rows = []
    for name, volume, iso in data:
        stage = _interleaved(
            lambda t, v=volume, i=iso: LineExtractor(v, i, threads=t).surface, rounds=3
        )
        ex = LineExtractor(volume, iso)
        cameras = _path(STEP_DEG)

        def views(t: int, e: LineExtractor = ex, path: list = cameras) -> None:
            for camera in path:
                e.extract(camera, threads=t)

        view = _interleaved(views, rounds=5)
        n = len(cameras)
        rows.append(
            {
                "dataset": name,
                "stage 1 thread s": stage[1][0],
                "stage 2 threads s": stage[2][0],
                "stage speed-up": stage[1][0] / stage[2][0],
                "view 1 thread ms": 1000 * view[1][0] / n,
                "view 2 threads ms": 1000 * view[2][0] / n,
                "view CPU 1/2 threads ms": "/".join(f"{1000 * view[t][1] / n:.1f}" for t in (1, 2)),
                "view speed-up": view[1][0] / view[2][0],
            }
        )
    return Table(
        "Thread scaling 1 → 2 threads",
        list(rows[0]),
        rows,
        note=(
            f"Goal ≥ {GOAL_SCALING}× (the thesis gained 40–67 %, Table 3.1). Medians of runs "
            "alternating 1 and 2 threads (the machine is shared; CPU: process time). Per view: "
            f"the {VIEWS} views of the path, per view. Outputs are identical."
        ),
    )


def _interactive(data) -> tuple[Table, Plot]:
    rows, series = [], []
    for name, volume, iso in data:
        ex = LineExtractor(volume, iso)
        voxel = float(np.mean(volume.spacing))
        xs, ys = [0.0], [_view_ms(ex, KINDS)]
        for step in PATH_STEPS_DEG:
            follow = ex.clone()
            cameras = _path(step)
            follow.extract(cameras[0])
            missed: dict[str, list[float]] = {k: [] for k in (*KINDS, "all")}
            times, full_times, searched, floor = [], [], [], []
            for camera in cameras[1:]:
                searched.append(_searched_share(follow, camera))
                floor.append(_floor_s(ex, camera))
                fast = follow.extract(camera, mode="interactive")
                times.append(follow.timings["view_dependent_s"])
                full = ex.extract(camera)
                full_times.append(ex.timings["view_dependent_s"])
                for code, kind in enumerate(KINDS):
                    missed[kind].append(missed_fraction(full, fast, voxel, code))
                missed["all"].append(missed_fraction(full, fast, voxel))
            ms = 1000 * statistics.median(times)
            full_ms = 1000 * statistics.median(full_times)
            row = {
                "dataset": name,
                "step °": step,
                "faces searched %": 100 * float(np.mean(searched)),
                "interactive ms": ms,
                "full ms": full_ms,
                "interactive / full": ms / full_ms,
                "floor / full": 1000 * statistics.median(floor) / full_ms,
            }
            for kind, values in missed.items():
                row[f"missed {kind} %"] = 100 * float(np.mean(values))
            rows.append(row)
            xs.append(row["missed all %"])
            ys.append(ms)
        series.append(Series(name, xs, ys))
    table = Table(
        "Interactive against full mode",
        list(rows[0]),
        rows,
        note=(
            f"A camera path of {VIEWS} views `step` degrees apart; interactive mode searches the "
            f"{TILE}³-cell tiles that held the previous frame's lines and the rings of tiles "
            "around them, one ring per "
            + " / ".join(f"{d:g}° ({k})" for k, d in RING_DEG.items())
            + " the camera turned (faces searched: share of the faces full mode searches, both "
            "kinds). Full and interactive views alternate (medians, 2 threads). Missed: share of "
            "full-mode length farther than one voxel from every interactive-mode line (mean "
            "over the path). Floor: a view that searches only the faces the full-mode lines lie "
            "on (the same lines), the least any search seeded from the previous frame costs: "
            "the crossing points, their filters and the chaining are paid for every line drawn."
        ),
    )
    plot = Plot(
        "interactive",
        "Interactive vs full: per-view time against missed length",
        "missed line length (%, both kinds)",
        "per-view time (ms)",
        series,
    )
    return table, plot


def _searched_share(ex: LineExtractor, camera: Camera) -> float:
    """Faces the next interactive view of ``ex`` searches, as a share of a full view's."""
    eye = eye_of(camera, ex.volume)
    near = ex._select(ex.surface, eye, KINDS, "interactive")
    every = ex._select(ex.surface, eye, KINDS, "full")
    faces = np.diff(ex.surface.tiles.start)
    return sum(faces[m].sum() for m in near.values()) / max(
        1, sum(faces[m].sum() for m in every.values())
    )


def _floor_s(ex: LineExtractor, camera: Camera) -> float:
    """Seconds of a view of ``camera`` that searches only the tiles its full-mode lines lie in
    (it finds exactly those lines): the cost no seeded search can go below without misses."""
    full = ex.clone()
    full.extract(camera)
    surface, eye = full.surface, eye_of(camera, full.volume)
    t0 = time.perf_counter()
    selected = {k: tiles_of(surface, f) for k, f in full._previous.items() if len(f)}
    _polydata(full._lines(surface, eye, selected, full.threads, *THRESHOLDS))
    return time.perf_counter() - t0


def _soup(segments: dict[str, np.ndarray]):
    """A ``pyvista.PolyData`` of the reference's segments with the cell array ``kind``."""
    import pyvista as pv

    parts = [segments[k] for k in KINDS]
    pts = np.concatenate(parts).reshape(-1, 3) if any(len(p) for p in parts) else np.zeros((0, 3))
    ids = np.arange(len(pts)).reshape(-1, 2)
    poly = (
        pv.PolyData(pts, lines=np.hstack([np.full((len(ids), 1), 2), ids]).ravel())
        if len(pts)
        else pv.PolyData()
    )
    poly.cell_data["kind"] = np.concatenate(
        [np.full(len(p), c, np.uint8) for c, p in enumerate(parts)]
    )
    return poly


def _reference(data) -> Table:
    rows = []
    for name, volume, iso in data:
        ex = LineExtractor(volume, iso, threads=1)
        camera = _path(STEP_DEG)[0]
        t0 = time.perf_counter()
        ours = ex.extract(camera)
        ours_s = time.perf_counter() - t0
        field = smoothed(volume, min(volume.spacing))
        t0 = time.perf_counter()
        ref = _soup(
            reference_lines(
                volume, field, iso, volume_view(camera, volume), MIN_ANGLE_DEG, MIN_STRENGTH
            )
        )
        ref_s = time.perf_counter() - t0
        voxel = float(np.mean(volume.spacing))
        row = {
            "dataset": name,
            "reference s": ref_s,
            "ours s (both stages, 1 thread)": ours_s,
            "speed ratio": ref_s / ours_s,
        }
        for code, kind in enumerate(KINDS):
            row[f"{kind}: ref found %"] = 100 * (1 - missed_fraction(ref, ours, voxel, code))
            row[f"{kind}: ours in ref %"] = 100 * (1 - missed_fraction(ours, ref, voxel, code))
        rows.append(row)
    return Table(
        "Against the per-cell reference",
        list(rows[0]),
        rows,
        note=(
            "The reference (bench/lines_reference.py) loops in Python over every crossed cell, "
            "splits it into 6 tetrahedra and interpolates n·v and κ_r per triangle (no shared "
            "code). `ref found`: share of the reference's length within one voxel of our lines; "
            "`ours in ref`: the converse. Same derivative scale and thresholds for both."
        ),
    )


def run(quick: bool = False) -> SuiteResult:
    data = _datasets(quick)
    LineExtractor(torus_volume(16, 4.5, 2.0), 0.0).extract(Camera())  # warm up imports and VTK
    stages = _stages(data)
    scaling = _scaling(data)
    interactive, plot = _interactive(data)
    small = [d for d in data if np.prod(d[1].dimensions) <= 70**3]
    from ..io import load

    head = Path(shared_data()) / "ct-head-64-dicom"
    if not quick and head.exists():
        small.append(("ct-head", load(head), 500.0))
    reference = _reference(small)
    big = [r for r in stages.rows if r["dataset"] == "torus 256³"]
    summary = (
        f"Per view, both kinds, full mode: {big[0]['both ms']:.0f} ms on the 256³ torus"
        if big
        else "Quick run"
    )
    tables = [stages, scaling, interactive, reference]
    return SuiteResult("lines", summary, tables, [plot])

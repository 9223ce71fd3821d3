"""Benchmark ``lines``: the object-space line extractor (issues 4 and 12).

- view-independent stage time, per-view time of contours, suggestive contours and both (full and
  interactive mode), the share of faces a view visits (face-cluster hierarchy), peak memory, on
  synthetic tori (64³, 128³, 256³), the classic engine and aneurism, an abdominal CT, an MR head
  and a full-size 512×512×275 chest CT;
- numba's compile time, cold and from the on-disk cache;
- thread scaling 1 → 2 threads of both stages;
- interactive against full mode along a camera path: time against missed length (the share of
  full-mode line length farther than one voxel from every interactive-mode line);
- the suggestive-contour clean-up (:mod:`.lines_cleanup`): before/after on the torus, the
  embedded abdomen CT and the full-size chest CT, with a picture;
- the app's extractor against a per-cell Python reference (:mod:`.lines_reference`): speed ratio
  and agreement (share of each one's length within one voxel of the other's lines).
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from ..camera import Camera, volume_view
from ..lines import CONTOUR, KINDS, SUGGESTIVE, LineExtractor
from ..lines.compare import missed_fraction
from ..lines.extract import MIN_ANGLE_DEG, MIN_LENGTH_VOXELS, MIN_STRENGTH, _polydata, tiles_of
from ..lines.warmup import warm_up
from ..lines.tiles import RING_DEG, TILE
from ..lines.view import eye_of
from ..volume import Volume
from .lines_reference import reference_lines, smoothed
from .lines_cleanup import SHORT_PX, VIEW_PX, cleanup
from .lines_process import compile_seconds, first_lines, on_worker
from .load_suite import shared_data
from .memory_probe import random_read_ns, two_thread_read_speedup
from .result import Image, Plot, Series, SuiteResult, Table

#: (name, file under ../shared/data, isovalue; None: the opening scene's)
SHARED = (
    ("engine", "classic/engine.vti", 180.0),
    ("aneurism", "classic/aneurism.vti", 80.0),
    ("ct-abdomen", "ct-abdomen-nifti/example_ct.nii.gz", 220.0),
    ("mr-head", "mr-head-nifti-with-masks/MR.nii.gz", None),
    (FULL_CT := "ct-chest 512", "ct-chest-512-dicom", 220.0),
)
VIEWS = 8
STEP_DEG = 3.0
#: sweeps of the camera path a per-view time of the stage table is the median of, the sweeps of
#: its kind sets taking turns: these machines' memory slows down for a second or so every few
#: seconds (docs/lines.md, session 10), and one sweep (under half a second on the chest CT)
#: can lie within such a spell
SWEEPS = 5
#: the thread-scaling table's column of the machine's own scaling (memory_probe)
MACHINE_READS = "machine's reads speed-up before/after"
PATH_STEPS_DEG = (2.0, 5.0, 10.0)
#: issue 12's goals: per view (both kinds, full) on a ~4 M-face and on a ~0.6 M-face surface,
#: the view-independent stage and the thread scaling on the full-size CT, peak memory
GOAL_VIEW_MS = 50.0
GOAL_VIEW_SMALL_MS = 15.0
GOAL_VI_S = 2.0
GOAL_FIRST_LINES_S = 3.0
GOAL_SCALING = 1.7
GOAL_MEMORY = "4 × volume + 300 MB"
#: fresh processes whose median first lines a scan's row reports (the stage's time varies from
#: one to the next with the cost of the memory it touches first, which the machine sets)
FIRST_RUNS = 5
THRESHOLDS = (MIN_ANGLE_DEG, MIN_STRENGTH)


def torus_volume(n: int, major: float, minor: float) -> Volume:
    """Signed distance (positive inside) to a torus about z, centred in an n³ box of 1-mm voxels."""
    axis = np.arange(n) - (n - 1) / 2
    x, y, z = np.meshgrid(axis, axis, axis, indexing="ij")
    field = minor - np.hypot(np.hypot(x, y) - major, z)
    return Volume.from_array(field.astype(np.float32), origin=[axis[0]] * 3, order="xyz")


def _datasets(quick: bool) -> list[tuple[str, Volume, float, Path | None]]:
    from ..initial_scene import initial_scene
    from ..io import load

    sizes = (64, 128) if quick else (64, 128, 256)
    out = [(f"torus {n}³", torus_volume(n, 0.28 * n, 0.12 * n), 0.0, None) for n in sizes]
    for name, rel, iso in SHARED[:1] if quick else SHARED:
        path = Path(shared_data()) / rel
        if path.exists():
            volume = load(path)
            iso = initial_scene(volume).focus.iso if iso is None else iso
            out.append((name, volume, float(iso), path))
    return out


def _path(step: float, count: int = VIEWS) -> list[Camera]:
    return [Camera(azimuth=30 + i * step, elevation=20) for i in range(count)]


def _sweep(ex: LineExtractor, kinds, mode: str) -> tuple[list[float], list[float]]:
    """Seconds and shares of the surface's faces visited of each view along the camera path
    (interactive: seeded frame by frame). The path's first view is drawn once untimed, as the
    window has drawn the first lines before the camera moves: a new extractor's work arrays
    grow during its first views (about 2× the per-view time on the MR head, median of 8
    views)."""
    follow = ex.clone()
    follow.extract(_path(STEP_DEG)[0], kinds, mode)
    times, visited = [], []
    for camera in _path(STEP_DEG):
        follow.extract(camera, kinds, mode)
        times.append(follow.timings["view_dependent_s"])
        visited.append(follow.timings["faces_visited"])
    return times, visited


def _views(ex: LineExtractor, settings) -> list[dict]:
    """For each (kinds, mode) of ``settings``: the median per-view milliseconds over
    :data:`SWEEPS` sweeps of the camera path (the settings' sweeps taking turns), the lowest and
    highest of the sweeps' medians, and the median share of the faces a view visited."""
    times: list[list[float]] = [[] for _ in settings]
    medians: list[list[float]] = [[] for _ in settings]
    visited: list[list[float]] = [[] for _ in settings]
    for _ in range(SWEEPS):
        for i, (kinds, mode) in enumerate(settings):
            t, v = _sweep(ex, kinds, mode)
            times[i] += t
            medians[i].append(1000 * statistics.median(t))
            visited[i] += v
    return [
        {"ms": 1000 * statistics.median(t), "range": (min(m), max(m)),
         "visited": statistics.median(v)}
        for t, m, v in zip(times, medians, visited)
    ]


def _first_in_new_processes(path: Path, iso: float) -> dict:
    """The median (by first lines) of :data:`FIRST_RUNS` :func:`.lines_process.first_lines`
    runs, with the ranges of their stages and first lines and the largest of their peaks."""
    runs = sorted(
        (first_lines(str(path), iso) for _ in range(FIRST_RUNS)), key=lambda r: r["first_lines_s"]
    )
    median = dict(runs[len(runs) // 2])
    median["first_lines_range"] = (runs[0]["first_lines_s"], runs[-1]["first_lines_s"])
    stages = [r["stage_s"] for r in runs]
    median["stage_range"] = (min(stages), max(stages))
    median["peak_bytes"] = max(r["peak_bytes"] for r in runs)
    return median


def _stages(data) -> tuple[Table, Table | None]:
    rows, phases = [], None
    for name, volume, iso, path in data:
        ex = LineExtractor(volume, iso)
        t0, c0 = time.perf_counter(), time.process_time()
        on_worker(lambda e=ex: e.surface)
        stage = {"stage_s": ex.surface.seconds, "stage_cpu_s": time.process_time() - c0}
        lines = []
        on_worker(lambda e=ex: lines.append(e.extract(_path(STEP_DEG)[0])))
        stage["first_lines_s"] = time.perf_counter() - t0
        surface = ex.surface
        kinds = np.asarray(lines[0].cell_data["kind"])
        memory_before = random_read_ns()
        both, contours, suggestive, interactive = _views(
            ex, [(KINDS, "full"), (("contours",), "full"), (("suggestive",), "full"),
                 (KINDS, "interactive")]
        )
        memory_after = random_read_ns()
        first = _first_in_new_processes(path, iso) if path is not None else stage
        row = {
            "dataset": name,
            "dims": "×".join(map(str, volume.dimensions)),
            "iso": iso,
            "faces": len(surface.faces),
            "σ mm": surface.sigma,
            "view-indep. s": first["stage_s"],
            "view-indep. CPU s": first["stage_cpu_s"],
            "view-indep. range s": "{:.2f}–{:.2f}".format(*first["stage_range"])
            if path is not None
            else "—",
            "iso → first lines s": first["first_lines_s"],
            "first lines range s": "{:.2f}–{:.2f}".format(*first["first_lines_range"])
            if path is not None
            else "—",
            "contours ms": contours["ms"],
            "suggestive ms": suggestive["ms"],
            "both ms": both["ms"],
            "both sweeps ms": "{:.1f}–{:.1f}".format(*both["range"]),
            "memory ns/read": f"{memory_before:.0f}/{memory_after:.0f}",
            "faces visited %": 100 * both["visited"],
            "both interactive ms": interactive["ms"],
            "polylines c/s": f"{(kinds == CONTOUR).sum()}/{(kinds == SUGGESTIVE).sum()}",
        }
        if path is not None:
            budget = 4 * first["volume_bytes"] + 300 * 2**20
            row["peak MB"] = first["peak_bytes"] / 2**20
            row["memory goal MB"] = budget / 2**20
        else:
            row["peak MB"] = row["memory goal MB"] = "—"
        rows.append(row)
        if name == FULL_CT:
            phases = _phase_table(first["phases"])
    table = Table(
        "Stage times (2 threads)",
        list(rows[0]),
        rows,
        note=(
            f"Median over {SWEEPS} sweeps of a path of {VIEWS} views {STEP_DEG:g}° apart "
            "(elevation 20°), each after the path's first view drawn once untimed (as the window "
            "draws the first lines before the camera moves), the sweeps of both kinds, "
            "contours, suggestive contours and both in interactive mode taking turns; both "
            "sweeps: the lowest and the highest of the both-kinds sweeps' medians. A view's time "
            "is its whole `extract` call, the output PolyData included. "
            "Goals (issue 12): "
            f"both kinds full ≤ {GOAL_VIEW_MS:g} ms per view on the ~4 M-face CT surface and "
            f"≤ {GOAL_VIEW_SMALL_MS:g} ms on ~0.6 M faces; view-independent ≤ {GOAL_VI_S:g} s on "
            f"the full-size CT, and an isovalue change to the first lines ≤ {GOAL_FIRST_LINES_S:g} s "
            "(iso → first lines: the view-independent stage and the first full-mode view, as the "
            "window runs them, each on a worker thread, frame not included); "
            f"peak memory ≤ {GOAL_MEMORY}. Scans read from files: view-indep. (wall and process "
            "CPU), first lines and peak memory are the first isovalue a user sees, in a fresh "
            "process (kernels warmed up from the on-disk cache as the window does at start-up, "
            f"the scan loaded, then both stages), the median of {FIRST_RUNS} such processes "
            "(ranges: their fastest and slowest stages and first lines; peak: their largest); the "
            "synthetic tori are measured in this process. σ: the derivative scale chosen from "
            "the noise level (fcvr_vtk.lines.noise). Faces visited: the faces of the "
            "tiles the face-cluster hierarchy (normal cones of blocks, then of their tiles) "
            "cannot rule out, per kind, as a share of all faces. Memory ns/read: a random read "
            "of a table far beyond the caches, just before and just after the sweeps "
            "(fcvr_vtk.bench.memory_probe): the memory of these machines changes speed within "
            "seconds, and the views are bound by its latency. Peak MB: the peak resident "
            "memory of both stages and one view (VmHWM), beyond the loaded "
            "volume and the compiled kernels."
        ),
    )
    return table, phases


def _phase_table(phases: dict) -> Table:
    rows = [
        {"phase": name, "wall s": wall, "CPU s": cpu, "CPU / wall": cpu / wall if wall else 0.0}
        for name, (wall, cpu) in phases.items()
    ]
    return Table(
        "View-independent stage by phase (full-size CT, first isovalue, 2 threads)",
        list(rows[0]),
        rows,
        note=(
            "The phases of the median fresh-process run of the stage table's full-size CT row "
            "(IsoSurface.phases): wall and process CPU seconds; CPU / wall is how many of the "
            "two cores the phase kept busy (about 1: a serial phase, or another user of the machine "
            "held the other core)."
        ),
    )


def _compile_table() -> Table:
    with tempfile.TemporaryDirectory() as cache:
        cold, warm = compile_seconds(cache)
    return Table(
        "numba compile time",
        ["first call, empty cache s", "first call, cached s"],
        [{"first call, empty cache s": cold, "first call, cached s": warm}],
        note=(
            "fcvr_vtk.lines.warmup.warm_up (every kernel, one extraction on a small torus) in a "
            "fresh process, NUMBA_CACHE_DIR pointing at an empty folder, then again with the "
            "cache that run wrote. The window runs it on a worker thread at start-up, and the "
            "surface builder waits for it, so the GUI thread never compiles."
        ),
    )


def _interleaved(run, rounds: int = 3) -> tuple[dict[int, tuple[float, float]], str]:
    """Median wall and CPU seconds of ``run(threads)`` for 1 and 2 threads, alternated
    ``rounds`` times so that both see the same load from the machine's other users; and the
    lowest and highest speed-up of a round (its 1-thread wall over its 2-thread wall), which
    shows how far the machine moved the median."""
    wall: dict[int, list[float]] = {1: [], 2: []}
    cpu: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(rounds):
        for t in wall:
            t0, c0 = time.perf_counter(), time.process_time()
            run(t)
            wall[t].append(time.perf_counter() - t0)
            cpu[t].append(time.process_time() - c0)
    speed_ups = [a / b for a, b in zip(wall[1], wall[2])]
    medians = {t: (statistics.median(wall[t]), statistics.median(cpu[t])) for t in wall}
    return medians, f"{min(speed_ups):.2f}–{max(speed_ups):.2f}"


def _scaling(data) -> Table:
    rows = []
    for name, volume, iso, *_ in data:
        stage, stage_rounds = _interleaved(
            lambda t, v=volume, i=iso: LineExtractor(v, i, threads=t).surface, rounds=3
        )
        ex = LineExtractor(volume, iso)
        cameras = _path(STEP_DEG)
        for t in (1, 2):  # the surface built and the work arrays made, untimed, before the rounds
            ex.extract(cameras[0], threads=t)

        def views(t: int, e: LineExtractor = ex, path: list = cameras) -> None:
            for camera in path:
                e.extract(camera, threads=t)

        machine = [two_thread_read_speedup()]
        view, view_rounds = _interleaved(views, rounds=5)
        machine.append(two_thread_read_speedup())
        n = len(cameras)
        rows.append(
            {
                "dataset": name,
                "stage 1 thread s": stage[1][0],
                "stage 2 threads s": stage[2][0],
                "stage speed-up": stage[1][0] / stage[2][0],
                "stage rounds' speed-ups": stage_rounds,
                "stage CPU 1/2 threads s": "/".join(f"{stage[t][1]:.2f}" for t in (1, 2)),
                "view 1 thread ms": 1000 * view[1][0] / n,
                "view 2 threads ms": 1000 * view[2][0] / n,
                "view CPU 1/2 threads ms": "/".join(f"{1000 * view[t][1] / n:.1f}" for t in (1, 2)),
                "view speed-up": view[1][0] / view[2][0],
                "view rounds' speed-ups": view_rounds,
                MACHINE_READS: "/".join(f"{m:.2f}" for m in machine),
            }
        )
    return Table(
        "Thread scaling 1 → 2 threads",
        list(rows[0]),
        rows,
        note=(
            f"Goal ≥ {GOAL_SCALING}× (the thesis gained 40–67 %, Table 3.1). Medians of runs "
            "alternating 1 and 2 threads (the machine is shared; CPU: process time); rounds' "
            "speed-ups: the lowest and highest of a round's 1-thread over its 2-thread time. "
            "Per view: "
            f"the {VIEWS} views of the path, per view. Outputs are identical. Machine's reads: "
            "the same random reads as the memory probe on 1 and on 2 threads, just before and "
            "just after the views (memory_probe.two_thread_read_speedup): what latency-bound "
            "work gained from the second CPU at that moment."
        ),
    )


def _interactive(data) -> tuple[Table, Plot]:
    rows, series = [], []
    for name, volume, iso, *_ in data:
        ex = LineExtractor(volume, iso)
        voxel = float(np.mean(volume.spacing))
        xs, ys = [0.0], [_views(ex, [(KINDS, "full")])[0]["ms"]]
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
    t0 = time.perf_counter()
    surface, eye = full.surface, eye_of(camera, full.volume)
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
    for name, volume, iso, *_ in data:
        ex = LineExtractor(volume, iso, threads=1)
        camera = _path(STEP_DEG)[0]
        t0 = time.perf_counter()
        ours = ex.extract(camera)
        ours_s = time.perf_counter() - t0
        field = smoothed(volume, ex.surface.sigma)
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
            "`ours in ref`: the converse. Same derivative scale (the default, from the noise "
            "level) and thresholds for both."
        ),
    )


def run(quick: bool = False) -> SuiteResult:
    import os

    load_before = os.getloadavg()
    started = time.perf_counter()
    compile_table = _compile_table()
    data = _datasets(quick)
    warm_up()
    stages, phases = _stages(data)
    scaling = _scaling(data)
    interactive, plot = _interactive(data)
    small = [d for d in data if np.prod(d[1].dimensions) <= 70**3]
    from ..io import load

    head = Path(shared_data()) / "ct-head-64-dicom"
    if not quick and head.exists():
        small.append(("ct-head", load(head), 500.0))
    reference = _reference(small)
    cleanup_table, images = _cleanup(data)
    load_after = os.getloadavg()
    full = [r for r in stages.rows if r["dataset"] == FULL_CT]
    full_scaling = [r for r in scaling.rows if r["dataset"] == FULL_CT]
    summary = (
        f"Full-size chest CT ({full[0]['faces'] / 1e6:.2f} M faces, σ {full[0]['σ mm']:.2f} mm "
        f"from the noise level): view-independent {full[0]['view-indep. s']:.2f} s "
        f"({full_scaling[0]['stage speed-up']:.2f}× from 1 to 2 threads), isovalue change to "
        f"first lines {full[0]['iso → first lines s']:.2f} s, per view (both kinds, full) "
        f"{full[0]['both ms']:.0f} ms (its {SWEEPS} sweeps' medians {full[0]['both sweeps ms']} "
        f"ms; memory {full[0]['memory ns/read']} ns per random read "
        f"before/after; {full_scaling[0]['view speed-up']:.2f}× from 1 to 2 threads, the "
        "machine's random reads "
        f"{full_scaling[0][MACHINE_READS]}× before/after), "
        f"{full[0]['faces visited %']:.0f} % of the faces visited"
        if full
        else "Quick run (no full-size CT)"
    )
    kept = {r["dataset"]: r for r in cleanup_table.rows}
    summary += ". Suggestive-contour clean-up: " + ", ".join(
        f"{name} {row['suggestive length kept %']:.0f} % of the length kept"
        if name.startswith("torus")
        else f"{name} {row[f'< {SHORT_PX:g} px removed %']:.0f} % of the polylines < "
        f"{SHORT_PX:g} px removed"
        for name, row in kept.items()
    )
    summary += (
        f". Machine load (1-min average, other users included) {load_before[0]:.1f} at the start,"
        f" {load_after[0]:.1f} at the end, on {os.cpu_count()} CPUs; the run took "
        f"{(time.perf_counter() - started) / 60:.1f} min"
    )
    tables = [stages, *([phases] if phases else []), scaling, compile_table, interactive,
              reference, cleanup_table]
    return SuiteResult("lines", summary, tables, [plot], images)


def _cleanup(data) -> tuple[Table, list[Image]]:
    from ..io import load
    from ..samples import sample_path

    scans = [("torus 64³", torus_volume(64, 18.0, 8.0), 0.0, True)]
    scans.append(("ct-abdomen (embedded)", load(sample_path("ct-abdomen")), 220.0, False))
    scans += [(name, volume, iso, False) for name, volume, iso, _ in data if name == FULL_CT]
    rows, images = cleanup(scans)
    table = Table.of_rows(
        "Suggestive-contour clean-up",
        rows,
        note=(
            "Before: derivatives at one voxel of the finest spacing (the old default), every "
            "polyline; after: the defaults (σ from the noise level, suggestive polylines shorter "
            f"than {MIN_LENGTH_VOXELS:g} voxels dropped). One full-mode view (azimuth 30°, "
            f"elevation 20°), lengths in pixels of a {VIEW_PX}² window. Goal (issue 12): keep "
            f"≥ 90 % of the suggestive length on the torus and remove ≥ 80 % of the polylines "
            f"shorter than {SHORT_PX:g} px on a real CT (tests/test_lines_cleanup.py asserts "
            "both on the torus and the embedded CT)."
        ),
    )
    return table, images

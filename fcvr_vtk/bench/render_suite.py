"""Benchmark ``render``: speed against error of the focus + context renderer.

- ray step {0.25, 0.5, 1, 2, 4} voxels x refinement (none, the thesis's 10 bisection steps, the
  scene's default), on an analytic sphere and two shared CTs: median frame time, RMSE of the RGBA
  image (0-255) against a 0.125-voxel reference render with bisection, and the focus depth error
  (voxels) against that reference (and against the analytic sphere);
- the refinement methods (bisection, secant) at several iteration counts and with the early-stop
  tolerance: time against depth error at steps 1, 2, 4 (``render_refinement``);
- the gradient estimator at the hit: central differences against an on-the-fly 3-D Sobel operator
  (normal error on the sphere, read back through tone shading, against frame time);
- cost against VTK's plain composite of the same context at the same step (with the thesis's
  bisection and with the default refinement), and against VTK's iso-surface blend mode, measured
  back to back in the same run;
- the layer passes' cost, and the GPU memory used against the volume's size.
"""

from __future__ import annotations

import os
import statistics
from pathlib import Path

import numpy as np

from ..render import OffscreenRenderer
from ..render.probes import analytic_eye_normals, angle_deg, distance_sphere, eye_normals
from ..render.reference import VTKReference
from ..scene import Scene
from ..volume import Volume
from .load_suite import shared_data
from .render_refinement import (
    DEFAULT,
    NONE,
    THESIS,
    Variants,
    analytic_depth_error_vox,
    depth_error_vox,
    normal_rows,
    refinement_rows,
)
from .result import Plot, Series, SuiteResult, Table

STEPS = (0.25, 0.5, 1.0, 2.0, 4.0)
REFERENCE_STEP = 0.125
COST_GOAL = 1.15
SPHERE_RADIUS_FRACTION = 0.33

#: shared CTs (path under ../shared/data) rendered with the ct-bone preset
SHARED_CTS = {
    "ct-abdomen": "ct-abdomen-nifti/example_ct.nii.gz",
    "ct-lung": "ct-lung-mha/3DCT_lung.mha",
}


def _sphere_scene(step: float) -> Scene:
    scene = Scene()
    scene.focus.iso = 0.0
    scene.sampling.step = step
    scene.context.color_points = ((-40.0, 0.2, 0.4, 1.0), (0.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((-40.0, 0.0), (-12.0, 0.0), (0.0, 0.02))
    return scene


def _datasets(quick: bool) -> list[tuple[str, Volume, Scene, float | None]]:
    """(name, volume, scene, analytic sphere radius or None)."""
    from ..io import load

    n = 48 if quick else 96
    radius = SPHERE_RADIUS_FRACTION * n
    out = [(f"sphere {n}³", distance_sphere(n, radius), _sphere_scene(0.5), radius)]
    root = shared_data()
    for name, rel in SHARED_CTS.items():
        path = Path(root) / rel
        if path.exists():
            out.append((name, load(path), Scene.from_preset("ct-bone"), None))
    return out


def _median_time(renderer, repeats: int) -> float:
    return statistics.median(renderer.time_frames(repeats))


def _rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a.astype(float) - b.astype(float)) ** 2)))


def _speed_configs() -> tuple:
    """No refinement, the thesis's bisection and (if it differs) the scene's default."""
    return tuple(dict.fromkeys((NONE, THESIS, DEFAULT)))


def _speed_vs_error(name, volume, scene, radius, size, repeats, rows, cost_rows, series):
    """Fill the speed-against-error and cost rows of one dataset; returns the reference render."""
    spacing = min(volume.spacing)
    configs = _speed_configs()
    points: dict[str, list[tuple[float, float]]] = {c.label: [] for c in configs}
    with Variants(volume, scene, size) as variants:
        variants.set_step(REFERENCE_STEP)
        reference = variants.use(THESIS).render()
        for step in STEPS:
            variants.set_step(step)
            results = {c: variants.use(c).render() for c in configs}
            times = variants.median_times(configs, repeats)
            for c in configs:
                row = {
                    "dataset": name,
                    "step (voxels)": step,
                    "refinement": c.label,
                    "median frame (s)": times[c],
                    "RGBA RMSE": _rmse(results[c].rgba, reference.rgba),
                    "depth error vs ref (voxels)": depth_error_vox(results[c], reference, spacing),
                    "depth error vs analytic (voxels)": analytic_depth_error_vox(
                        results[c], radius, spacing
                    ),
                }
                rows.append(row)
                points[c.label].append((times[c], row["RGBA RMSE"]))
            cost_rows.append(_cost_row(name, volume, scene, size, repeats, step, variants))
    for label, pts in points.items():
        series.append(Series(f"{name}, {label}", [p[0] for p in pts], [p[1] for p in pts]))
    return reference


def _cost_row(name, volume, scene, size, repeats, step, variants) -> dict:
    """Ours (thesis bisection and default refinement) and VTK's two modes, one frame each in
    turn (the machine's load drifts)."""
    scene = scene.copy()
    scene.sampling.step = step
    refs = {
        blend: VTKReference(volume, scene, size, blend) for blend in ("composite", "isosurface")
    }
    for ref in refs.values():
        ref.frame()  # compile
    ours = tuple(dict.fromkeys((THESIS, DEFAULT)))
    samples: dict[object, list[float]] = {k: [] for k in (*ours, "composite", "isosurface")}
    for _ in range(2 * repeats):
        for c in ours:
            samples[c] += variants.use(c).time_frames(1)
        for blend, ref in refs.items():
            samples[blend].append(ref.frame())
    for ref in refs.values():
        ref.close()
    t = {k: statistics.median(v) for k, v in samples.items()}
    return {
        "dataset": name,
        "step (voxels)": step,
        "ours, bisection 10 (s)": t[THESIS],
        f"ours, {DEFAULT.label} (s)": t[DEFAULT],
        "VTK composite (s)": t["composite"],
        "VTK isosurface (s)": t["isosurface"],
        "bisection 10 / composite": t[THESIS] / t["composite"],
        "default / composite": t[DEFAULT] / t["composite"],
        "default / isosurface": t[DEFAULT] / t["isosurface"],
    }


def _gradient_rows(quick: bool, size, repeats) -> list[dict]:
    n = 48 if quick else 96
    radius = SPHERE_RADIUS_FRACTION * n
    volume = distance_sphere(n, radius)
    rows = []
    scene = _sphere_scene(0.5)
    with OffscreenRenderer(volume, scene, size) as r:
        for estimator in ("central", "sobel"):
            scene.focus.gradient = estimator
            r.render(layers=False)  # compile the rebuilt shader before timing
            t = _median_time(r, repeats)
            normals, result = eye_normals(r)
            hit = result.focus_mask
            err = angle_deg(normals[hit], analytic_eye_normals(result, np.zeros(3))[hit])
            rows.append(
                {
                    "estimator": estimator,
                    "fetches per hit": 6 if estimator == "central" else 18,
                    "median frame (s)": t,
                    "median normal error (°)": float(np.median(err)),
                    "90th pct normal error (°)": float(np.percentile(err, 90)),
                }
            )
    return rows


def _layer_and_memory_rows(datasets, size, repeats) -> tuple[list[dict], list[dict]]:
    layer_rows, memory_rows = [], []
    for name, volume, scene, _ in datasets:
        scene.sampling.step = 0.5
        scene.focus.bisection = 10
        with OffscreenRenderer(volume, scene, size) as r:
            r.render()
            results = [r.render() for _ in range(repeats)]
        result = results[-1]
        final = statistics.median(x.stats["frame_s"] for x in results)
        layers = statistics.median(x.stats["layers_s"] for x in results)
        layer_rows.append(
            {
                "dataset": name,
                "final pass (s)": final,
                "layer pass (s)": layers,
                "layers / final": layers / final,
            }
        )
        memory_rows.append(
            {
                "dataset": name,
                "dimensions": "×".join(str(d) for d in volume.dimensions),
                "dtype": str(volume.dtype),
                "volume (MiB)": volume.nbytes / 2**20,
                "GPU textures (MiB)": result.stats["texture_bytes"] / 2**20,
                "GPU / volume": result.stats["texture_bytes"] / volume.nbytes,
            }
        )
    return layer_rows, memory_rows


def _cost_summary(cost_rows: list[dict]) -> str:
    """Per step: the median cost ratio over the datasets, thesis bisection -> default."""
    parts = []
    for step in STEPS:
        at = [r for r in cost_rows if r["step (voxels)"] == step]
        before = statistics.median(r["bisection 10 / composite"] for r in at)
        after = statistics.median(r["default / composite"] for r in at)
        parts.append(f"{step:g}: {before:.2f} → {after:.2f}")
    return "; ".join(parts)


def _refinement_summary(refine_rows: list[dict]) -> str:
    """How far apart the refinement configurations' frame times are, against their errors."""
    ratios = [r["time / bisection 10"] for r in refine_rows]
    default = [
        r["depth error vs ref (voxels)"] for r in refine_rows if r["refinement"] == DEFAULT.label
    ]
    thesis = [
        r["depth error vs ref (voxels)"] for r in refine_rows if r["refinement"] == THESIS.label
    ]
    return (
        f"Refinement table: every configuration's frame time is {min(ratios):.2f}–"
        f"{max(ratios):.2f}× that of 10 bisection steps in the same run, so the refinement's "
        f"cost is within the frame-time noise here; median depth error vs the reference, "
        f"default {statistics.median(default):.5f} voxels, 10 bisection steps "
        f"{statistics.median(thesis):.5f} voxels."
    )


def _refinement_plot(refine_rows: list[dict]) -> Plot:
    """Time (relative to bisection 10, same run) against depth error at the coarsest step."""
    coarsest = max(r["step (voxels)"] for r in refine_rows)
    series = []
    for name in dict.fromkeys(r["dataset"] for r in refine_rows):
        for method in ("bisection", "secant"):
            pts = [
                r
                for r in refine_rows
                if r["dataset"] == name
                and r["method"] == method
                and r["step (voxels)"] == coarsest
                and r["tolerance (voxels)"] == 0
            ]
            series.append(
                Series(
                    f"{name}, {method}",
                    [r["time / bisection 10"] for r in pts],
                    [max(r["depth error vs ref (voxels)"], 1e-5) for r in pts],
                )
            )
    return Plot(
        "refinement",
        f"Refinement at a {coarsest:g}-voxel step (points: iteration counts)",
        "frame time / frame time with 10 bisection steps (same run)",
        "median focus depth error vs reference (voxels)",
        series,
        logy=True,
    )


def run(quick: bool = False) -> SuiteResult:
    size = (128, 128) if quick else (256, 256)
    repeats = 2 if quick else 5
    load_before = os.getloadavg()
    datasets = _datasets(quick)
    rows: list[dict] = []
    cost_rows: list[dict] = []
    refine_rows: list[dict] = []
    series: list[Series] = []
    for name, volume, scene, radius in datasets:
        reference = _speed_vs_error(
            name, volume, scene, radius, size, repeats, rows, cost_rows, series
        )
        refine_rows += refinement_rows(name, volume, scene, radius, reference, size, repeats)
    normals = normal_rows(48 if quick else 96, _sphere_scene(1.0), size)
    gradient_rows = _gradient_rows(quick, size, repeats)
    layer_rows, memory_rows = _layer_and_memory_rows(datasets, size, repeats)
    load_after = os.getloadavg()
    ratios = [r["default / composite"] for r in cost_rows]
    default_ratios = [r["default / composite"] for r in cost_rows if r["step (voxels)"] == 0.5]
    iso_ratios = [r["default / isosurface"] for r in cost_rows]
    summary = (
        f"Viewport {size[0]}×{size[1]}, median of {repeats} frames; load average "
        f"{load_before[0]:.1f} before, {load_after[0]:.1f} after (2 cores; ratios within one "
        "run, not absolute times). Cost of the two-level "
        f"renderer (default refinement: {DEFAULT.label}) against VTK's plain composite of the "
        f"same context at the same step: median {statistics.median(ratios):.2f}×, "
        f"range {min(ratios):.2f}–{max(ratios):.2f}× "
        f"(default 0.5-voxel step: {', '.join(f'{x:.2f}' for x in default_ratios)}×; goal ≤ "
        f"{COST_GOAL}×); against VTK's unshaded iso-surface mode: median "
        f"{statistics.median(iso_ratios):.2f}×. Median ratio per step (voxels), the thesis's 10 "
        f"bisection steps → the default: {_cost_summary(cost_rows)}. "
        f"{_refinement_summary(refine_rows)} Rays end at the opaque focus, so a frame can cost "
        "less than the plain composite; at coarse steps the fixed per-hit work (refinement, 6 "
        "gradient fetches, shading) weighs more."
    )
    labels = [c.label for c in _speed_configs()]
    depth_series = [
        Series(
            f"{name}, {label}",
            [r["step (voxels)"] for r in rows if r["dataset"] == name and r["refinement"] == label],
            [
                max(r["depth error vs ref (voxels)"], 1e-5)
                for r in rows
                if r["dataset"] == name and r["refinement"] == label
            ],
        )
        for name, *_ in datasets
        for label in labels
    ]
    return SuiteResult(
        suite="render",
        summary=summary,
        tables=[
            Table.of_rows(
                "Speed against error (step × refinement)",
                rows,
                note=f"Errors against a {REFERENCE_STEP}-voxel reference render with 10 "
                "bisection steps; the analytic depth error is the distance along each ray to "
                "the true sphere. The refinements take turns frame by frame.",
            ),
            Table.of_rows(
                "Hit refinement: time against error (method × iterations)",
                refine_rows,
                note="bisection n: n halvings; secant n: at most n regula-falsi (Illinois) "
                "fetches, started from the straight line through the two bracketing samples; "
                "≤n, tol t: stop once the hit is known to t voxels. All configurations of a "
                "step take turns frame by frame (time / bisection 10 is a same-run ratio); "
                "errors against the reference above.",
            ),
            Table.of_rows(
                "Hit refinement: depth and normal error (analytic sphere)",
                normals,
                note="Central-difference gradient at the refined hit; normals read back via "
                "tone shading.",
            ),
            Table.of_rows(
                "Cost against VTK's own rendering (same run, same step)",
                cost_rows,
                note="composite: the same context transfer function with no focus code; "
                "isosurface: VTK's iso-surface blend mode at the focus isovalue (no refinement, "
                "unshaded). Ours with the thesis's 10 bisection steps and with the default "
                "refinement, and VTK's two modes, take turns frame by frame; medians of "
                "twice the repeat count.",
            ),
            Table.of_rows(
                "Gradient estimator at the hit (analytic sphere, step 0.5)",
                gradient_rows,
                note="Both run once per ray, outside the sample loop; normals read back via "
                "tone shading.",
            ),
            Table.of_rows(
                "Layer cost (focus-only diffuse + depth pass, on request)",
                layer_rows,
            ),
            Table.of_rows(
                "GPU memory against the volume (no gradient or normal volume)",
                memory_rows,
                note="3-D texture (one channel; 32-bit integers as 32-bit floats) plus the "
                "1024-entry colour and opacity tables.",
            ),
        ],
        plots=[
            Plot(
                "time_vs_error",
                "Frame time against image error (points: steps 0.25 … 4 voxels)",
                "median frame time (s)",
                "RGBA RMSE vs 0.125-voxel reference",
                series,
                logx=True,
                logy=True,
            ),
            _refinement_plot(refine_rows),
            Plot(
                "depth_error",
                "Focus depth error against the ray step (vs the 0.125-voxel reference)",
                "ray step (voxels)",
                "median focus depth error (voxels)",
                depth_series,
                logx=True,
                logy=True,
            ),
        ],
    )

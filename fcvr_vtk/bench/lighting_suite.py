"""Benchmark ``lighting``: focus shadows and context ambient occlusion (thesis chapter 5).

- Table 5.1 analogue: frame time and shadow IoU for the adaptive-sampling quality, jitter on and
  off, and the transition range N, on the analytic sphere over a slab (also against its exact
  shadow) and on a CT's bone; the IoU is against a reference shadow sampled uniformly 8 times
  finer (quality 0, no jitter);
- Table 5.3 analogue: frame time of the Phong-only two-level render against shadows, AO and both,
  on three shared datasets (with VTK's per-sample Phong context for scale);
- VTK's volumetric shadows (a shadow ray from every sample) on the analytic scene and a CT, at
  their shadow IoU: our time / VTK's;
- AO: 6 neighbours against the 26-neighbour reference (time, image error), and VTK's
  ``vtkSSAOPass`` on the context against the same reference.

Every comparison takes turns frame by frame (the machine's load drifts); the load average is
recorded with the results.
"""

from __future__ import annotations

import os
import statistics
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..render import OffscreenRenderer
from ..render.shadow_probes import iou, sphere_over_slab
from ..scene import Scene
from ..volume import Volume
from .lighting_vtk import vtk_shaded, vtk_ssao, vtk_surface_shadows
from .load_suite import shared_data
from .result import SuiteResult, Table

QUALITIES = (0.0, 0.01, 0.02, 0.05, 0.1, 1.0)
TRANSITIONS = (1, 5, 10, 20)
#: the shadow step of the quality table, in voxels: coarse enough for adaptive sampling to matter
SHADOW_STEP = 2.0
COST_GOAL = 1.25
VTK_GOAL = 0.33

#: shared datasets of the Table 5.3 analogue (path under ../shared/data), as fcvr open shows them
DATASETS = {
    "engine": "classic/engine.vti",
    "ct-abdomen": "ct-abdomen-nifti/example_ct.nii.gz",
    "ct-lung": "ct-lung-mha/3DCT_lung.mha",
}


def _load(name: str) -> tuple[Volume, Scene] | None:
    from ..initial_scene import initial_scene
    from ..io import load

    path = Path(shared_data()) / DATASETS[name]
    if not path.exists():
        return None
    volume = load(path)
    return volume, initial_scene(volume)


def _interleaved(frames: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    """Median seconds of each named frame function, one frame of each in turn."""
    for f in frames.values():
        f()  # warm-up (shader build)
    samples: dict[str, list[float]] = {k: [] for k in frames}
    for _ in range(repeats):
        for k, f in frames.items():
            samples[k].append(f())
    return {k: statistics.median(v) for k, v in samples.items()}


def _timer(renderer: OffscreenRenderer, setup: dict) -> Callable[[], float]:
    """A frame function: apply ``setup`` (lighting fields) to the renderer's scene, time a frame."""

    def frame() -> float:
        for key, value in setup.items():
            setattr(renderer.scene.lighting, key, value)
        return renderer.time_frames(1)[0]

    return frame


def _mask(result) -> np.ndarray:
    return result.focus_mask & (result.focus_light < 0.5)


# -- Table 5.1 analogue ------------------------------------------------------------------------
def _quality_rows(name, volume, scene, size, repeats, analytic=None) -> tuple[list, list]:
    scene = scene.copy()
    lighting = scene.lighting
    lighting.shadows, lighting.shadow_step = True, SHADOW_STEP
    rows, transition_rows = [], []
    with OffscreenRenderer(volume, scene, size) as r:
        lighting.shadow_step, lighting.shadow_quality = SHADOW_STEP / 8, 0.0
        lighting.shadow_jitter = False
        reference = _mask(r.render())
        lighting.shadow_step = SHADOW_STEP
        configs = {"shadows off": {"shadows": False}}
        for jitter in (False, True):
            for q in QUALITIES:
                configs[f"q {q:g}, jitter {'on' if jitter else 'off'}"] = {
                    "shadows": True,
                    "shadow_quality": q,
                    "shadow_jitter": jitter,
                }
        times = _interleaved({k: _timer(r, v) for k, v in configs.items()}, repeats)
        for label, setup in list(configs.items())[1:]:
            for key, value in setup.items():
                setattr(lighting, key, value)
            result = r.render()
            row = {
                "dataset": name,
                "quality": setup["shadow_quality"],
                "jitter": setup["shadow_jitter"],
                "median frame (s)": times[label],
                "× shadows off": times[label] / times["shadows off"],
                "IoU vs ×8 reference": iou(_mask(result), reference),
            }
            if analytic is not None:
                slab = analytic.slab_points(result.focus_points)
                row["IoU vs analytic"] = iou(
                    slab & _mask(result), slab & analytic.analytic_shadow(result.focus_points)
                )
            rows.append(row)
        lighting.shadow_quality, lighting.shadow_jitter = 0.05, True
        configs = {f"N {n}": {"shadows": True, "shadow_transition": n} for n in TRANSITIONS}
        configs["shadows off"] = {"shadows": False, "shadow_transition": 1}
        times = _interleaved({k: _timer(r, v) for k, v in configs.items()}, repeats)
        for n in TRANSITIONS:
            transition_rows.append(
                {
                    "dataset": name,
                    "transition range N": n,
                    "median frame (s)": times[f"N {n}"],
                    "× shadows off": times[f"N {n}"] / times["shadows off"],
                }
            )
    return rows, transition_rows


# -- Table 5.3 analogue ------------------------------------------------------------------------
def _cost_rows(size, repeats) -> list[dict]:
    rows = []
    for name in DATASETS:
        loaded = _load(name)
        if loaded is None:
            continue
        volume, scene = loaded
        with OffscreenRenderer(volume, scene, size) as r:
            configs = {
                "Phong two-level": {"shadows": False, "ao": False},
                "shadows": {"shadows": True, "ao": False},
                "AO": {"shadows": False, "ao": True},
                "shadows + AO": {"shadows": True, "ao": True},
            }
            frames = {k: _timer(r, v) for k, v in configs.items()}
            shaded = vtk_shaded(volume, scene, size)
            frames["VTK per-sample Phong context"] = shaded.frame
            times = _interleaved(frames, repeats)
            shaded.close()
        base = times["Phong two-level"]
        row = {"dataset": name, "voxels": "×".join(map(str, volume.dimensions))}
        row["Phong two-level (s)"] = base
        for k in ("shadows", "AO", "shadows + AO", "VTK per-sample Phong context"):
            row[f"{k} ×"] = times[k] / base
        row["shadows + AO / VTK per-sample Phong"] = (
            times["shadows + AO"] / times["VTK per-sample Phong context"]
        )
        rows.append(row)
    return rows


# -- against VTK's volumetric shadows ------------------------------------------------------------
def _vtk_shadow_rows(size, repeats) -> list[dict]:
    cases = []
    scenario = sphere_over_slab()
    cases.append(("sphere over slab", scenario.volume, scenario.scene, scenario))
    loaded = _load("ct-abdomen")
    if loaded is not None:
        volume, scene = loaded
        scene.lighting.shadows = True
        scene.context.opacity_points = ((-1000.0, 0.0), (3000.0, 0.0))  # the bone alone
        cases.append(("ct-abdomen bone", volume, scene, None))
    rows = []
    for name, volume, scene, analytic in cases:
        scene = scene.copy()
        scene.lighting.shadows = True
        with OffscreenRenderer(volume, scene, size) as r:
            ours = r.render()
            scene.lighting.shadow_step = 1.0 / 8
            scene.lighting.shadow_quality = 0.0
            reference = _mask(r.render())
            scene.lighting.shadow_step, scene.lighting.shadow_quality = 1.0, 0.05
            vtk_on = vtk_surface_shadows(volume, scene, size, shadows=True)
            vtk_off = vtk_surface_shadows(volume, scene, size, shadows=False)
            lit_img = vtk_off.render()[..., :3].astype(float).mean(-1)
            shadow_img = vtk_on.render()[..., :3].astype(float).mean(-1)
            times = _interleaved(
                {
                    "ours": _timer(r, {}),
                    "VTK shadows": vtk_on.frame,
                    "VTK unshadowed": vtk_off.frame,
                },
                repeats,
            )
            vtk_on.close()
            vtk_off.close()
        hit = ours.focus_mask
        with np.errstate(divide="ignore", invalid="ignore"):
            vtk_mask = hit & (shadow_img < 0.5 * lit_img)
        if analytic is not None:
            slab = analytic.slab_points(ours.focus_points)
            truth = slab & analytic.analytic_shadow(ours.focus_points)
            ours_iou, vtk_iou = iou(slab & _mask(ours), truth), iou(slab & vtk_mask, truth)
            against = "analytic"
        else:
            ours_iou, vtk_iou = iou(_mask(ours), reference), iou(vtk_mask, reference)
            against = "our ×8 reference"
        rows.append(
            {
                "dataset": name,
                "IoU against": against,
                "ours IoU": ours_iou,
                "VTK IoU": vtk_iou,
                "ours (s)": times["ours"],
                "VTK shadows (s)": times["VTK shadows"],
                "VTK unshadowed (s)": times["VTK unshadowed"],
                "ours / VTK shadows": times["ours"] / times["VTK shadows"],
            }
        )
    return rows


# -- ambient occlusion ---------------------------------------------------------------------------
def _effect(with_ao: np.ndarray, without: np.ndarray) -> np.ndarray:
    """What an occlusion method changed in an image: the RGB difference (H, W, 3)."""
    return with_ao[..., :3].astype(float) - without[..., :3].astype(float)


def _ao_rows(size, repeats) -> list[dict]:
    rows = []
    for name in ("ct-abdomen", "engine"):
        loaded = _load(name)
        if loaded is None:
            continue
        volume, scene = loaded
        scene.focus.enabled = False  # the context alone: what every method occludes
        scene.lighting.ao_darkening, scene.lighting.ao_opacity = 1.0, 0.0
        configs = {
            "none": {"ao": False},
            "6 neighbours": {"ao": True, "ao_neighbours": 6},
            "26 neighbours (reference)": {"ao": True, "ao_neighbours": 26},
        }
        with OffscreenRenderer(volume, scene, size) as r:
            images = {}
            for k, v in configs.items():
                for key, value in v.items():
                    setattr(scene.lighting, key, value)
                images[k] = r.render(layers=False).rgba
            frames = {k: _timer(r, v) for k, v in configs.items()}
            shaded = vtk_shaded(volume, scene, size)
            diagonal = float(np.linalg.norm(np.ptp(np.asarray(volume.corners), axis=0)))
            ssao = vtk_ssao(volume, scene, size, scene_mm=diagonal)
            images["VTK shaded composite"] = shaded.render()
            images["VTK shaded + vtkSSAOPass"] = ssao.render()
            frames["VTK shaded composite"] = shaded.frame
            frames["VTK shaded + vtkSSAOPass"] = ssao.frame
            times = _interleaved(frames, repeats)
            shaded.close()
            ssao.close()
        reference = _effect(images["26 neighbours (reference)"], images["none"])
        scale = float(np.sqrt(np.mean(reference**2)))
        for k, base in (
            ("6 neighbours", "none"),
            ("26 neighbours (reference)", "none"),
            ("VTK shaded + vtkSSAOPass", "VTK shaded composite"),
        ):
            effect = _effect(images[k], images[base])
            error = float(np.sqrt(np.mean((effect - reference) ** 2)))
            rows.append(
                {
                    "dataset": name,
                    "method": k,
                    "median frame (s)": times[k],
                    "× without it": times[k] / times[base],
                    "effect RMS (0-255)": float(np.sqrt(np.mean(effect**2))),
                    "effect error vs reference": error,
                    "relative error": error / scale if scale else 0.0,
                    "correlation with reference": float(
                        np.corrcoef(effect.ravel(), reference.ravel())[0, 1]
                    ),
                }
            )
    return rows


def run(quick: bool = False) -> SuiteResult:
    size = (192, 192) if quick else (320, 320)
    repeats = 2 if quick else 4
    load_before = os.getloadavg()
    scenario = sphere_over_slab()
    quality_rows, transition_rows = _quality_rows(
        "sphere over slab", scenario.volume, scenario.scene, size, repeats, analytic=scenario
    )
    loaded = _load("ct-abdomen")
    if loaded is not None:
        volume, scene = loaded
        more, more_transitions = _quality_rows("ct-abdomen bone", volume, scene, size, repeats)
        quality_rows += more
        transition_rows += more_transitions
    cost = _cost_rows(size, repeats)
    vtk_rows = _vtk_shadow_rows(size, repeats)
    ao_rows = _ao_rows(size, repeats)
    load_after = os.getloadavg()
    both = [r["shadows + AO ×"] for r in cost]
    shadows_only = [r["shadows ×"] for r in cost]
    vs_phong = [r["shadows + AO / VTK per-sample Phong"] for r in cost]
    vs_vtk = [r["ours / VTK shadows"] for r in vtk_rows]
    summary = (
        f"Viewport {size[0]}×{size[1]}, median of {repeats} frames, configurations taking turns "
        f"frame by frame; load average {load_before[0]:.1f} before, {load_after[0]:.1f} after "
        f"(2 cores shared with other users: ratios, not absolute times). Shadows + AO against "
        f"the Phong-only two-level render: {', '.join(f'{x:.2f}' for x in both)}× "
        f"(goal ≤ {COST_GOAL}×; shadows alone {', '.join(f'{x:.2f}' for x in shadows_only)}×); "
        f"against a per-sample Phong context, the thesis's baseline, whose gradient fetches its AO "
        f"reused: {', '.join(f'{x:.2f}' for x in vs_phong)}×. "
        f"Against VTK's volumetric shadows at their IoU: ours takes "
        f"{', '.join(f'{x:.2f}' for x in vs_vtk)}× VTK's time (goal ≤ {VTK_GOAL}×)."
    )
    return SuiteResult(
        suite="lighting",
        summary=summary,
        tables=[
            Table.of_rows(
                "Adaptive shadow-ray sampling and jitter (Table 5.1 analogue)",
                quality_rows,
                note=f"Shadow step {SHADOW_STEP} voxels, ×1/8 within the quality band (a "
                "fraction of the data range) of the isovalue. IoU of the shadowed focus pixels "
                "(light fraction < 0.5) against a reference at a uniform 8× finer step; on the "
                "analytic scene also against the exact shadow on the slab.",
            ),
            Table.of_rows(
                "Smooth shadow transitions (Table 5.2 analogue)",
                transition_rows,
                note="Quality 0.05, jitter on; N entries into the focus surface give a full "
                "shadow (1: hard shadows).",
            ),
            Table.of_rows(
                "Cost of the lighting on shared datasets (Table 5.3 analogue)",
                cost,
                note="Each dataset with the scene fcvr open picks for it; shadows at the default "
                "step 1, quality 0.05; AO 6 neighbours. The thesis's baseline was a per-sample "
                "Phong context, whose 6 gradient fetches its AO reused; our Phong-only two-level "
                "render has an unshaded context, so its AO pays those fetches itself: the VTK "
                "column shows what a per-sample Phong context costs here.",
            ),
            Table.of_rows(
                "Against VTK's volumetric shadows",
                vtk_rows,
                note="VTK: composite with an opacity step at the isovalue (the focus as an "
                "opaque shaded layer), Shade on, SetVolumetricScatteringBlending(2), "
                "GlobalIlluminationReach 1, the same light; its shadow mask is where its image "
                "is below half of its unshadowed image. Ours: shadow step 1, quality 0.05.",
            ),
            Table.of_rows(
                "Ambient occlusion against a reference",
                ao_rows,
                note="Context only (focus off), darkening 1, opacity weight 0. A method's "
                "effect is the RGB change it makes to its image without it; the reference is "
                "our 26-neighbour occlusion's. vtkSSAOPass (radius 0.1 and bias 0.001 of the "
                "volume's diagonal as 3D Slicer sets them, 128 samples, blur, opacity threshold "
                "0.1) "
                "occludes in screen space from the volume's depth and needs VTK's per-sample "
                "shading: it is timed and compared against VTK's shaded composite.",
            ),
        ],
    )

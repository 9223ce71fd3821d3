"""Benchmark ``npr``: the image-space filters, the styled frame, and where styles put saliency.

- each filter at 512² and 1024² (one thread pool, numba), ms per call, against the same
  computation in scikit-image (Kuwahara: a vectorised numpy summed-area table, scikit-image has
  none) — goal ≤ 1.0×;
- numba's compile cost: a fresh process with no cache, with the on-disk cache, and warm;
- Canny with and without hysteresis: time and F1 against ``skimage.feature.canny``;
- the styled frame: an unstyled frame against styled ones at 1024² in one offscreen window
  (the design of :mod:`fcvr_vtk.render.style_pass`; goal ≤ 1.3×), with the wall time of the
  image-space part (read-backs, filters, compositing) and the CPU time of its chain; the
  heaviest style's chain on its own (goal ≤ 30 ms at 1024²), wall and CPU time;
- saliency (§3.4.1): the share of an Itti–Koch saliency map that falls on the focus, per style,
  on two CTs.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

import numpy as np

from ..npr import (
    canny,
    difference_of_gaussians,
    kuwahara,
    luminance,
    sobel_magnitude,
    vary_saturation,
)
from ..npr.chain import StyleChain
from .result import SuiteResult, Table

FRAME_GOAL = 1.3
CHAIN_GOAL_MS = 30.0
FILTER_GOAL = 1.0
HEAVIEST = "DoG / Suggestive contours / Kuwahara"
FRAME_STYLES = ("No style", "Sobel", "Canny", HEAVIEST, "Kuwahara", "Saturation variation")


def _median_ms(fn: Callable[[], object], repeats: int) -> float:
    return _median_wall_cpu_ms(fn, repeats)[0]


def _median_wall_cpu_ms(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall and CPU milliseconds of ``fn`` after a warm-up call (the CPU time of every
    thread of the process: on a shared machine the wall time also counts waiting for a core)."""
    fn()  # warm: compiled, caches filled
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return 1000.0 * statistics.median(wall), 1000.0 * statistics.median(cpu)


def _inputs(size: int) -> tuple[np.ndarray, np.ndarray]:
    from skimage import data
    from skimage.transform import resize

    grey = resize(data.camera(), (size, size), order=1).astype(np.float32)
    colour = resize(data.astronaut(), (size, size), order=1).astype(np.float32)
    return grey, colour


def _kuwahara_numpy(img: np.ndarray, r: int) -> np.ndarray:
    """The reference: Kuwahara with numpy summed-area tables (vectorised, one thread)."""
    h, w, c = img.shape
    p = np.pad(img.astype(np.float64), ((r, r), (r, r), (0, 0)), mode="edge")
    sq = (p[..., :3] ** 2).sum(axis=2, keepdims=True)
    sat = np.zeros((p.shape[0] + 1, p.shape[1] + 1, c + 1))
    sat[1:, 1:] = np.concatenate([p, sq], axis=2).cumsum(0).cumsum(1)
    n = (r + 1) ** 2
    means, variances = [], []
    for dy, dx in ((0, 0), (0, r), (r, 0), (r, r)):
        y0, x0 = dy, dx
        s = (
            sat[y0 + r + 1 : y0 + r + 1 + h, x0 + r + 1 : x0 + r + 1 + w]
            - sat[y0 : y0 + h, x0 + r + 1 : x0 + r + 1 + w]
            - sat[y0 + r + 1 : y0 + r + 1 + h, x0 : x0 + w]
            + sat[y0 : y0 + h, x0 : x0 + w]
        ) / n
        means.append(s[..., :c])
        variances.append(s[..., c] - (s[..., :3] ** 2).sum(axis=2))
    best = np.argmin(np.stack(variances), axis=0)
    return np.take_along_axis(np.stack(means), best[None, ..., None], axis=0)[0]


def _saturation_skimage(img: np.ndarray, factor: float) -> np.ndarray:
    from skimage.color import hsv2rgb, rgb2hsv

    hsv = rgb2hsv(img)
    hsv[..., 1] *= factor
    return hsv2rgb(hsv)


def _filter_rows(sizes: tuple[int, ...], repeats: int) -> list[dict]:
    from skimage import feature, filters

    rows = []
    for size in sizes:
        grey, colour = _inputs(size)
        cases = [
            ("Sobel", lambda: sobel_magnitude(grey), lambda: filters.sobel(grey), "filters.sobel"),
            ("DoG σ=1", lambda: difference_of_gaussians(grey, 1.0),
             lambda: filters.gaussian(grey, 1.0) - filters.gaussian(grey, 1.6), "2 × filters.gaussian"),
            ("Canny σ=1.4", lambda: canny(grey, 1.4, 0.1, 0.2),
             lambda: feature.canny(grey, 1.4, 0.1, 0.2), "feature.canny"),
            ("Kuwahara r=3", lambda: kuwahara(colour, 3), lambda: _kuwahara_numpy(colour, 3),
             "numpy summed-area table"),
            ("Saturation ×0.25", lambda: vary_saturation(colour, 0.25),
             lambda: _saturation_skimage(colour, 0.25), "color.rgb2hsv/hsv2rgb"),
        ]  # fmt: skip
        for name, ours, theirs, ref in cases:
            a = _median_ms(ours, repeats)
            b = _median_ms(theirs, repeats)
            rows.append({"filter": name, "size": f"{size}²", "ours (ms)": a,
                         "reference": ref, "reference (ms)": b, "ratio": a / b,
                         "goal": f"≤ {FILTER_GOAL:.1f}×"})  # fmt: skip
    return rows


_COLD = (
    "import time, numpy as np; t = time.perf_counter(); "
    "from fcvr_vtk.npr import canny, kuwahara, dog_edges, sobel_edges, vary_saturation; "
    "g = np.random.rand(64, 64).astype(np.float32); c = np.random.rand(64, 64, 4); "
    "canny(g); kuwahara(c, 2); dog_edges(g); sobel_edges(g); vary_saturation(c, 0.5); "
    "t1 = time.perf_counter(); canny(g); kuwahara(c, 2); dog_edges(g); sobel_edges(g); "
    "print(t1 - t, time.perf_counter() - t1)"
)


def _compile_rows() -> list[dict]:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        out = []
        for label in ("no cache (first run after install)", "from the on-disk cache"):
            r = subprocess.run(
                [sys.executable, "-c", _COLD], env=env, capture_output=True, text=True, check=True
            )
            first, warm = (float(x) for x in r.stdout.split())
            out.append({"process": label, "import + first calls (s)": first,
                        "same calls again (ms)": 1000 * warm})  # fmt: skip
    return out


def _f1(a: np.ndarray, b: np.ndarray) -> float:
    return float(2.0 * np.sum(a & b) / max(a.sum() + b.sum(), 1))


def _hysteresis_rows(size: int, repeats: int) -> list[dict]:
    from skimage import feature

    grey, _ = _inputs(size)
    reference = feature.canny(grey, 1.4, 0.1, 0.2)
    rows = []
    for on in (True, False):
        ms = _median_ms(lambda on=on: canny(grey, 1.4, 0.1, 0.2, hysteresis=on), repeats)
        edges = canny(grey, 1.4, 0.1, 0.2, hysteresis=on)
        rows.append({"Canny": "with hysteresis" if on else "without (thesis)",
                     "size": f"{size}²", "ms": ms, "F1 vs skimage": _f1(edges, reference),
                     "edge pixels": int(edges.sum())})  # fmt: skip
    return rows


def _head():
    from ..io import load
    from .load_suite import shared_data

    path = shared_data() / "ct-head-64-dicom"
    return load(path) if path.is_dir() else None


def _frame_rows(size: int, rounds: int) -> tuple[list[dict], list[dict]]:
    """Unstyled against styled frames in one window (the image-space part of each: wall time,
    and the CPU time of its chain), and the heaviest style's chain on its own."""
    from .. import initial_scene
    from ..render import OffscreenRenderer
    from ..render.scene_lines import scene_lines
    from ..styles import apply_style

    volume = _head()
    if volume is None:
        return [], []
    rows, chain = [], []
    with OffscreenRenderer(volume, initial_scene(volume), (size, size)) as r:
        # rounds through every style, so that a drift of the machine's speed (other users, a
        # frame's time varies by ±15 % here) falls on all styles alike, not on the one measured
        # while it lasted; after each switch a frame untimed (a style may rebuild the shader)
        frames, wall, cpu = ({name: [] for name in FRAME_STYLES} for _ in range(3))
        passes = {}
        for _ in range(rounds):
            for name in FRAME_STYLES:
                apply_style(r.scene, name)
                r.set_lines(None)
                passes[name] = 1 + int(r.scene.style.edges != "none")
                r.time_frames(1)
                for _ in range(2):
                    frames[name] += r.time_frames(1)
                    styled = r.style_pass.active
                    wall[name].append(r.style_pass.filter_s if styled else 0.0)
                    cpu[name].append(r.style_pass.chain_cpu_s if styled else 0.0)
        base = statistics.median(frames[FRAME_STYLES[0]])
        for name in FRAME_STYLES:
            t = statistics.median(frames[name])
            rows.append({"style": name, "size": f"{size}²", "frame (s)": t, "× unstyled": t / base,
                         "image-space wall (ms)": 1000 * statistics.median(wall[name]),
                         "chain CPU (ms)": 1000 * statistics.median(cpu[name]),
                         "volume passes": passes[name]})  # fmt: skip
        # the heaviest style's image-space chain on its own layers (no read-backs)
        apply_style(r.scene, HEAVIEST)
        layers = r.render(layers=True)
        final = r.render(layers=False)
        lines = scene_lines(volume, r.scene)
        mask = layers.focus_mask
        chain_of_frames = StyleChain()  # as the window's style pass runs it: buffers reused
        ms, cpu_ms = _median_wall_cpu_ms(
            lambda: chain_of_frames(r.scene.style, final.rgba, mask, layers.focus_diffuse, mask),
            7,
        )
        t0 = time.perf_counter()
        scene_lines(volume, r.scene)
        chain.append({"style": HEAVIEST, "size": f"{size}²", "DoG + Kuwahara + compositing, wall (ms)": ms,
                      "CPU, all threads (ms)": cpu_ms, "goal (ms)": CHAIN_GOAL_MS,
                      "suggestive contours extraction (ms, object space)":
                          1000 * (time.perf_counter() - t0),
                      "line vertices": int(lines.GetNumberOfPoints()) if lines else 0})  # fmt: skip
    return rows, chain


def _saliency_rows(size: int) -> list[dict]:
    from .. import initial_scene
    from ..io import load
    from ..render import OffscreenRenderer
    from ..render.scene_lines import scene_lines
    from ..samples import sample_path
    from ..styles import apply_style, style_names
    from .saliency import focus_share

    datasets = [("ct-abdomen (sample)", load(sample_path("ct-abdomen")), "ct-abdomen")]
    head = _head()
    if head is not None:
        datasets.insert(0, ("ct-head", head, None))
    shares: dict[str, dict[str, float]] = {}
    areas = {}
    for label, volume, sample in datasets:
        with OffscreenRenderer(volume, initial_scene(volume, sample=sample), (size, size)) as r:
            cache: dict = {}
            for name in style_names():
                apply_style(r.scene, name)
                key = (r.scene.lines.contours, r.scene.lines.suggestive)
                if key not in cache:
                    cache[key] = scene_lines(volume, r.scene)
                r.set_lines(cache[key])
                result = r.render(layers=True)
                image = result.image((1.0, 1.0, 1.0))
                shares.setdefault(name, {})[label] = focus_share(image, result.focus_mask)
                areas[label] = float(result.focus_mask.mean())
    rows = []
    for name, by_set in shares.items():
        row = {"style": name}
        for label in by_set:
            row[f"{label}: saliency on focus"] = by_set[label]
        rows.append(row)
    rows.append({"style": "(focus area share)", **{f"{k}: saliency on focus": v
                                                   for k, v in areas.items()}})  # fmt: skip
    return rows


def _load() -> str:
    return ", ".join(f"{x:.1f}" for x in os.getloadavg())


def run(quick: bool = False) -> SuiteResult:
    sizes = (512,) if quick else (512, 1024)
    repeats = 3 if quick else 7
    frame_size = 512 if quick else 1024
    load_before = _load()
    filters = _filter_rows(sizes, repeats)
    compile_rows = _compile_rows()
    hysteresis = _hysteresis_rows(sizes[-1], repeats)
    rounds = 2 if quick else 4
    frames, chain = _frame_rows(frame_size, rounds)
    saliency = _saliency_rows(256)
    load_after = _load()
    worst = max(filters, key=lambda row: row["ratio"])
    heaviest = next((r for r in frames if r["style"] == HEAVIEST), None)
    summary = (
        f"Machine load (1/5/15-min averages) {load_before} before and {load_after} after: "
        "timings are ratios within this run. "
        f"Filters against their references: worst ratio {worst['ratio']:.2f} "
        f"({worst['filter']} at {worst['size']}; goal ≤ {FILTER_GOAL:.1f}×). "
    )
    if heaviest is not None and chain:
        summary += (
            f"Heaviest style ({HEAVIEST}) at {frame_size}²: frame {heaviest['× unstyled']:.2f}× "
            f"the unstyled one (goal {FRAME_GOAL}×), image-space chain "
            f"{chain[0]['DoG + Kuwahara + compositing, wall (ms)']:.0f} ms "
            f"({chain[0]['CPU, all threads (ms)']:.0f} ms CPU; goal {CHAIN_GOAL_MS:.0f} ms)."
        )
    tables = [
        Table("Filters against scikit-image", list(filters[0]), filters,
              "Median of the calls after a warm-up; ours: numba kernels on the machine's threads."),
        Table("numba compile cost", list(compile_rows[0]), compile_rows,
              "All five filters on a 64² image in a fresh process; cache=True keeps the machine "
              "code on disk, so only the first run after an install compiles."),
        Table("Canny with and without hysteresis", list(hysteresis[0]), hysteresis,
              "Without hysteresis (the thesis's GPU version) every suppressed maximum at or above "
              "the high threshold is an edge."),
    ]  # fmt: skip
    if frames:
        tables.append(Table(
            "Styled frames (CT head)", list(frames[0]), frames,
            "One offscreen window; edge styles redraw the shared vtkVolume once more as the "
            "focus-diffuse layer over the final pass's depth (style_pass.py). Frame: the median "
            f"of 2 frames per style in each of {rounds} rounds through all the styles (a frame "
            "untimed after each switch), so that a drift of the machine's speed falls on every style "
            "alike; × unstyled: against the No-style median. Image-space wall: "
            "the wall-clock time of the read-backs, the chain and the write-back inside the "
            "frame (perf_counter); chain CPU: the process CPU time (process_time, numba's "
            "threads summed) of the chain alone (the read-backs wait for llvmpipe's threads, "
            "whose CPU time would count too)."))  # fmt: skip
        tables.append(Table("Heaviest style's chain", list(chain[0]), chain,
                            "On the frame's own layers, without the read-backs, through one "
                            "StyleChain as in the window (buffers reused; median of 7 calls): "
                            "wall time (perf_counter) and CPU time (process_time, numba's "
                            "threads summed: on a loaded machine the wall time also counts "
                            "waiting for a core)."))
    tables.append(Table(
        "Saliency on the focus per style", list(saliency[0]), saliency,
        "Itti–Koch saliency (bench/saliency.py) of each style's 256² image over white; the "
        "last row is the focus's share of the image area (a saliency share above it draws the "
        "eye to the focus)."))  # fmt: skip
    return SuiteResult("npr", summary, tables)

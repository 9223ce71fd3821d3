"""Child-process measurements of the ``lines`` benchmark: numba compile time, and the first
lines after a scan is loaded with their peak memory.

All need a fresh process: compile time because numba compiles a kernel once per process (cold:
an empty on-disk cache, ``NUMBA_CACHE_DIR`` pointed at a new folder; warm: the same folder again,
machine code loaded from it); the first lines because a user's first isovalue meets a process
that has built no surface yet (every large array is new memory, first touched then: the
benchmark's own process, which has built the other scans', is not that); and peak memory
because the kernel's peak-RSS mark (``VmHWM``, reset through ``/proc/self/clear_refs``) counts
every allocation, numba's and VTK's included, which ``tracemalloc`` does not see.

Run as ``python -m fcvr_vtk.bench.lines_process compile`` or ``… first PATH ISO``; prints one
JSON line.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from typing import Any

from .load_suite import _peak_rss, _reset_peak_rss, _rss

__all__ = ["compile_seconds", "first_lines", "on_worker"]


def _child(args: list[str], env: dict[str, str] | None = None) -> dict[str, Any]:
    run = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk.bench.lines_process", *args],
        capture_output=True,
        text=True,
        timeout=1800,
        env={**os.environ, **(env or {})},
    )
    if run.returncode != 0:
        raise RuntimeError(f"lines benchmark worker failed: {run.stderr.strip()[-500:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def compile_seconds(cache_dir: str) -> tuple[float, float]:
    """Seconds of :func:`fcvr_vtk.lines.warmup.warm_up` in a new process with an empty numba cache
    in ``cache_dir`` (cold), then in another one with that cache filled (warm)."""
    env = {"NUMBA_CACHE_DIR": cache_dir}
    cold = _child(["compile"], env)["seconds"]
    warm = _child(["compile"], env)["seconds"]
    return cold, warm


def first_lines(path: str, iso: float) -> dict[str, Any]:
    """The first lines on the scan at ``path`` at ``iso`` in a new process, as the window gets
    them (:class:`app.line_follow.LineFollower`: the kernels warmed up at start-up, the scan
    loaded, then the view-independent stage on one worker thread and the first full-mode view,
    both kinds, on another): ``stage_s`` and ``stage_cpu_s`` (wall and process CPU of the
    stage), ``first_lines_s`` and ``first_lines_cpu_s`` (both stages), ``phases`` (the stage's,
    :attr:`~fcvr_vtk.lines.surface.IsoSurface.phases`), ``peak_bytes`` (peak resident memory
    beyond the loaded volume and the compiled kernels) and ``volume_bytes``."""
    return _child(["first", path, str(iso)])


def _compile() -> dict[str, Any]:
    t0 = time.perf_counter()
    from fcvr_vtk.lines.warmup import warm_up

    warm_up()
    return {"seconds": time.perf_counter() - t0}


def _first(path: str, iso: float) -> dict[str, Any]:
    from fcvr_vtk.camera import Camera
    from fcvr_vtk.io import load
    from fcvr_vtk.lines import LineExtractor
    from fcvr_vtk.lines.warmup import warm_up

    warm_up()
    volume = load(path)
    _reset_peak_rss()
    base = _rss()
    extractor = LineExtractor(volume, iso)
    t0, c0 = time.perf_counter(), time.process_time()
    on_worker(lambda: extractor.surface)
    stage_s, stage_cpu_s = time.perf_counter() - t0, time.process_time() - c0
    on_worker(lambda: extractor.extract(Camera(azimuth=30, elevation=20)))
    return {
        "stage_s": stage_s,
        "stage_cpu_s": stage_cpu_s,
        "first_lines_s": time.perf_counter() - t0,
        "first_lines_cpu_s": time.process_time() - c0,
        "phases": extractor.surface.phases,
        "peak_bytes": _peak_rss() - base,
        "volume_bytes": volume.nbytes,
    }


def on_worker(work) -> None:
    """``work()`` on a thread of its own, as the window runs both stages."""
    worker = threading.Thread(target=work)
    worker.start()
    worker.join()


if __name__ == "__main__":
    mode = sys.argv[1]
    result = _compile() if mode == "compile" else _first(sys.argv[2], float(sys.argv[3]))
    print(json.dumps(result))

"""Child-process measurements of the ``lines`` benchmark: numba compile time and peak memory.

Both need a fresh process: compile time because numba compiles a kernel once per process (cold:
an empty on-disk cache, ``NUMBA_CACHE_DIR`` pointed at a new folder; warm: the same folder again,
machine code loaded from it), and peak memory because the kernel's peak-RSS mark (``VmHWM``,
reset through ``/proc/self/clear_refs``) counts every allocation, numba's and VTK's included,
which ``tracemalloc`` does not see.

Run as ``python -m fcvr_vtk.bench.lines_process compile`` or ``… memory PATH ISO``; prints one
JSON line.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from typing import Any

from .load_suite import _peak_rss, _reset_peak_rss, _rss

__all__ = ["compile_seconds", "peak_memory"]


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


def peak_memory(path: str, iso: float) -> dict[str, Any]:
    """Peak resident memory (bytes) of both stages (one full view, both kinds) on the scan at
    ``path``, beyond the loaded volume and the compiled kernels, and the volume's size."""
    return _child(["memory", path, str(iso)])


def _compile() -> dict[str, Any]:
    t0 = time.perf_counter()
    from fcvr_vtk.lines.warmup import warm_up

    warm_up()
    return {"seconds": time.perf_counter() - t0}


def _memory(path: str, iso: float) -> dict[str, Any]:
    from fcvr_vtk.camera import Camera
    from fcvr_vtk.io import load
    from fcvr_vtk.lines import LineExtractor
    from fcvr_vtk.lines.warmup import warm_up

    warm_up()
    volume = load(path)
    _reset_peak_rss()
    base = _rss()
    LineExtractor(volume, iso).extract(Camera(azimuth=30, elevation=20))
    return {"peak_bytes": _peak_rss() - base, "volume_bytes": volume.nbytes}


if __name__ == "__main__":
    mode = sys.argv[1]
    result = _compile() if mode == "compile" else _memory(sys.argv[2], float(sys.argv[3]))
    print(json.dumps(result))

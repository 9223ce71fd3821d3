"""Compiling the line extractor's kernels (:mod:`fcvr_vtk.jit`) ahead of the first lines.

Compiling every kernel costs seconds on a cold cache (BENCHMARKS.md reports it); :func:`warm_up`
does it on a tiny surface, which the window runs on a worker thread at start-up so that the
first lines never wait for the compiler on the GUI thread.
"""

from __future__ import annotations

import threading
import time

__all__ = ["warm_up"]

#: voxel types of the scans the loaders return (CT int16, MR uint16/float32, classic uint8, ...),
#: besides the float32 torus
SCAN_DTYPES = ("int16", "uint16", "uint8", "int32", "float64")
_WARM = threading.Lock()
_warm_seconds: list[float] = []


def warm_up() -> float:
    """Compile (or load from the on-disk cache) every line kernel, once per process; return the
    seconds the first call took (later calls, and calls made while another thread compiles,
    wait for it and return the same).

    Runs a whole extraction, both kinds and both modes, on a small torus.
    """
    with _WARM:
        if not _warm_seconds:
            _warm_seconds.append(_compile_all())
    return _warm_seconds[0]


def _compile_all() -> float:
    import numpy as np

    from ..camera import Camera
    from ..volume import Volume
    from .extract import LineExtractor

    t0 = time.perf_counter()
    axis = np.arange(20, dtype=np.float32) - 9.5
    x, y, z = np.meshgrid(axis, axis, axis, indexing="ij")
    field = 3.0 - np.hypot(np.hypot(x, y) - 5.0, z)
    volume = Volume.from_array(field.astype(np.float32), order="xyz")
    ex = LineExtractor(volume, 0.0, threads=1)
    ex.extract(Camera(azimuth=30, elevation=20))
    ex.extract(Camera(azimuth=32, elevation=20), mode="interactive")
    ex.extract(Camera(azimuth=32, elevation=20, parallel=True))
    # the kernels that read the voxels themselves (noise level, smoothing) are compiled per
    # voxel type: the types scans come in
    for dtype in SCAN_DTYPES:
        scaled = np.clip(40 * field + 100, 0, 250).astype(dtype)
        LineExtractor(Volume.from_array(scaled, order="xyz"), 100.0, threads=1).surface  # noqa: B018 (builds the stage)
    return time.perf_counter() - t0

"""Compiling the image filters' kernels (:mod:`fcvr_vtk.jit`) ahead of the first styled frame."""

from __future__ import annotations

import threading
import time

__all__ = ["warm_up"]

_WARM = threading.Lock()
_warm_seconds: list[float] = []


def warm_up() -> float:
    """Compile (or load from the disk cache) every filter kernel once per process, on tiny
    images; returns the seconds the first call took. The window runs it on a worker thread at
    start-up, so that choosing a style never waits for the compiler."""
    with _WARM:
        if not _warm_seconds:
            import numpy as np

            from .abstraction import kuwahara, vary_saturation
            from .edges import canny, dog_edges, sobel_edges

            t0 = time.perf_counter()
            grey = np.zeros((8, 8), np.float32)
            colour = np.zeros((8, 8, 4), np.uint8)
            canny(grey)
            dog_edges(grey)
            sobel_edges(grey)
            kuwahara(colour, 1)
            vary_saturation(colour, 0.5)
            _warm_seconds.append(time.perf_counter() - t0)
    return _warm_seconds[0]

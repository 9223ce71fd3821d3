"""Compiling the image filters' kernels (:mod:`fcvr_vtk.jit`) ahead of the first styled frame."""

from __future__ import annotations

import dataclasses
import threading
import time

__all__ = ["warm_up"]

_WARM = threading.Lock()
_warm_seconds: list[float] = []


def warm_up() -> float:
    """Compile (or load from the disk cache) every kernel a styled frame runs, once per process,
    on tiny layers of the frame's own types; returns the seconds the first call took. The window
    runs it on a worker thread at start-up, so that choosing a style never waits for the
    compiler (``tests/test_npr_chain.py`` checks that no style compiles anything after it)."""
    with _WARM:
        if not _warm_seconds:
            import numpy as np

            from ..scene import Style
            from .chain import stylise

            t0 = time.perf_counter()
            layer = np.zeros((8, 8, 4), np.uint8)
            mask = np.zeros((8, 8), bool)
            for edges in ("none", "sobel", "dog", "canny"):
                for order in ("lines-last", "lines-under-context"):
                    for hysteresis, radius in ((True, 1), (False, 16)):  # int32 / int64 sums
                        style = dataclasses.replace(
                            Style(), edges=edges, order=order, canny_hysteresis=hysteresis,
                            kuwahara_radius=radius, saturation=0.5,
                        )  # fmt: skip
                        stylise(style, layer, mask, layer, mask, layer)
            _warm_seconds.append(time.perf_counter() - t0)
    return _warm_seconds[0]

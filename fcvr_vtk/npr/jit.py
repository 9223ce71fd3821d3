"""The one place numba is configured for the image filters.

The project's numba convention (as for the line extractor): kernels are compiled with
``cache=True`` (the machine code is kept in ``__pycache__``, so only the first run after an
install compiles: the ``npr`` benchmark reports cold and warm times), ``nogil=True`` and
``error_model="numpy"``, no ``fastmath``. The per-pixel kernels run their rows in parallel
with ``prange`` (each row's result is independent of the schedule, so they are deterministic).

OpenMP's workers spin while they wait by default; on a machine shared with other work that
spinning takes the cores the other workers need (measured: Kuwahara at 256² 180 ms spinning,
25 ms passive, on a loaded 2-core machine), so the wait policy is passive unless the user set
one.
"""

from __future__ import annotations

import os
import threading
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba  # noqa: E402 (after the wait policy)

__all__ = ["kernel", "parallel_kernel", "prange", "warm_up"]

prange = numba.prange

_OPTIONS = {"cache": True, "nogil": True, "error_model": "numpy"}


def kernel(fn):
    """A serial compiled kernel (e.g. a flood fill, which has no parallel form)."""
    return numba.njit(**_OPTIONS)(fn)


def parallel_kernel(fn):
    """A compiled kernel whose ``prange`` loops run on numba's threads."""
    return numba.njit(parallel=True, **_OPTIONS)(fn)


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

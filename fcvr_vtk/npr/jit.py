"""The one place numba is configured for the image filters.

Every kernel is compiled with ``cache=True`` (the machine code is kept next to the module in
``__pycache__``, so only the first run after an install pays the compile: see the ``npr``
benchmark's cold/warm column) and ``nogil=True``; the per-pixel kernels run their rows in
parallel on numba's thread pool (``parallel=True`` with ``prange``).
"""

from __future__ import annotations

import numba

__all__ = ["kernel", "parallel_kernel", "prange"]

prange = numba.prange


def kernel(fn):
    """A serial compiled kernel (e.g. a flood fill that has no parallel form)."""
    return numba.njit(cache=True, nogil=True)(fn)


def parallel_kernel(fn):
    """A compiled kernel whose ``prange`` loops run on all of numba's threads."""
    return numba.njit(cache=True, nogil=True, parallel=True)(fn)

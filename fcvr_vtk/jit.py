"""The project's one numba convention for compiled kernels (line extractor and image filters).

Every kernel is compiled with ``cache=True`` (a later process loads the machine code from
``__pycache__`` instead of compiling it again; the ``lines`` and ``npr`` benchmarks report cold
and warm times), ``nogil=True`` (the line extractor's own thread pool runs kernels truly in
parallel) and ``error_model="numpy"``. No ``fastmath``: a reassociated sum could differ between
two calls and break bitwise determinism.

Pitfalls:

- the line extractor uses :func:`kernel` and :func:`inline`, never ``prange``: numba's threads
  would be a second pool next to the extractor's and make the result's order depend on their
  scheduling. The image filters' per-pixel kernels (:func:`parallel_kernel`) run their rows with
  ``prange``; each row's result is independent of the schedule, so they are deterministic too.
- LLVM does not inline a helper of a helper across numba's compilation units (such a call then
  costs ~100 ns): small helpers are :func:`inline`, which numba inlines itself. But an inlined
  helper that takes arrays and sits inside a branch of a hot loop (or holds one) can make that
  loop 5–10× slower (measured on the line kernels): keep such branches outside the loop, or
  spell the array writes out in the loop, and time the kernel after every change.
- numba wraps a negative index around: ``a[i]`` with a signed ``i`` the compiler cannot prove
  ≥ 0 (an index read from an int32 array, a loop over ``range(lo, hi)``) costs a compare and a
  select per access, and keeps a loop over consecutive elements scalar. Index with unsigned
  integers (an int32 index array viewed as uint32, ``a.view(np.uint32)``: no wraparound) or loop
  from 0 over slices (``x = a[lo:hi]``, ``range(hi - lo)``). Same bits; on the chest CT this took
  the line extractor's tile pass from 55 to 39 ms (its per-vertex loops vectorised, and ~10
  indices a face in its face loop; :func:`.lines.crossings.tile_segments`).
- big arrays (a few MB and more) are allocated by numpy and passed into the kernels, never
  allocated inside them. numpy asks the kernel for transparent huge pages on its allocations of
  4 MB and more (``madvise(MADV_HUGEPAGE)``, before any page is touched); numba's allocator
  (``malloc``) does not, and where THP is ``madvise`` (the Debian / Ubuntu default) such an
  array lives on 4 KiB pages: 512 times the page faults when it is first written and a TLB
  miss every few random reads after (chest CT, when the surface's faces, suggestive candidates
  and tiles' foreign vertices came from kernels: 100 k page faults in the view-independent
  stage instead of 73 k, 72 % of its big arrays on huge pages instead of 90 %, and views a
  quarter slower until the kernel's khugepaged collapsed the pages, minutes later). Where THP
  is ``always`` or ``never`` the advice changes nothing. A kernel whose output size is known
  only at its end fills a buffer sized for the worst case and returns the count; the caller
  keeps a view of the part it filled (the pages beyond are never touched: they cost no memory).
- OpenMP's workers spin while they wait by default; on a machine shared with other work that
  spinning takes the cores the other workers need (measured: Kuwahara at 256² 180 ms spinning,
  25 ms passive, on a loaded 2-core machine), so the wait policy is passive unless the user set
  one. It must be set before numba is imported, which is why every kernel module imports numba
  through this one.

Compiling costs seconds on a cold cache; each package's ``warm_up()`` (:mod:`.lines.warmup`,
:mod:`.npr.warmup`) does it once on tiny inputs, on a worker thread of the window.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba  # noqa: E402 (after the wait policy)
import numba.extending  # noqa: E402

__all__ = ["kernel", "inline", "parallel_kernel", "prange", "overload", "get_num_threads", "types"]

prange = numba.prange
#: numba's thread count (callable in a kernel: e.g. one band of rows per thread)
get_num_threads = numba.get_num_threads
#: numba's types, for the type checks of :func:`overload` implementations
types = numba.types

_OPTIONS = {"cache": True, "nogil": True, "error_model": "numpy"}

#: a top-level serial kernel (e.g. a flood fill, which has no parallel form)
kernel = numba.njit(**_OPTIONS)
#: a small helper, inlined into its callers by numba itself
inline = numba.njit(inline="always", **_OPTIONS)
#: a kernel whose ``prange`` loops run on numba's threads
parallel_kernel = numba.njit(parallel=True, **_OPTIONS)


def overload(func):
    """Register compiled implementations of the pure-Python ``func``, chosen by the argument
    types at compile time (numba's ``overload``: e.g. one helper for a packed uint32 pixel row
    and another for a float (W, 4) row, inlined into one kernel)."""
    return numba.extending.overload(func, jit_options=_OPTIONS)

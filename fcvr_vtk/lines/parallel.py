"""Work packets run on a thread pool, results in packet order.

The thesis (§3.3.4.2, Listing 3.1) hands blocks of neighbouring cells to a fixed set of threads
that pull the next packet from a shared counter. Here a packet is a contiguous range of an array
already sorted by spatial block, the shared counter is the executor's queue, and the threads run
truly in parallel because the compiled kernels (:mod:`fcvr_vtk.jit`) and VTK release the GIL. Results are
returned in packet order, so the output does not depend on the number of threads.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

__all__ = ["resolve_threads", "packets", "map_ordered", "aside"]

_POOLS: dict[int, ThreadPoolExecutor] = {}
#: packets per thread of the view-independent stage (the per-view stage uses one: its packets
#: are small enough already, and each costs the same Python calls whatever its size)
PER_THREAD = 2


def resolve_threads(threads: int | None) -> int:
    """``None`` → every CPU; otherwise at least 1."""
    return max(1, os.cpu_count() or 1) if threads is None else max(1, int(threads))


def packets(
    n: int, threads: int, min_size: int = 32768, per_thread: int = PER_THREAD
) -> list[tuple[int, int]]:
    """Split ``range(n)`` into contiguous packets: ``per_thread`` per thread, none below
    ``min_size``.

    Several packets per thread balance the load (blocks differ in cost, and on a shared machine
    a thread may be held up); the floor keeps each packet worth handing to a thread.
    """
    if n <= 0:
        return []
    count = max(1, min(per_thread * threads, n // min_size)) if threads > 1 else 1
    edges = [round(i * n / count) for i in range(count + 1)]
    return [(a, b) for a, b in zip(edges[:-1], edges[1:]) if b > a]


def map_ordered(fn: Callable[[T], R], items: Sequence[T], threads: int) -> list[R]:
    """``[fn(x) for x in items]``, computed by ``threads`` threads."""
    if threads <= 1 or len(items) <= 1:
        return [fn(x) for x in items]
    return list(_pool(threads).map(fn, items))


def aside(fn: Callable[[], R], threads: int) -> Callable[[], R]:
    """Start ``fn`` on one of the pool's threads and return a callable that waits for its
    result; the caller meanwhile runs other packets on the same pool (a sequential pass hidden
    behind parallel work). ``fn`` must not use the pool itself. With one thread ``fn`` runs
    when its result is asked for."""
    if threads <= 1:
        return fn
    return _pool(threads).submit(fn).result


def _pool(threads: int) -> ThreadPoolExecutor:
    pool = _POOLS.get(threads)
    if pool is None:
        pool = _POOLS[threads] = ThreadPoolExecutor(threads, thread_name_prefix="fcvr-lines")
    return pool

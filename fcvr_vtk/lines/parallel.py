"""Work packets run on a thread pool, results in packet order.

The thesis (§3.3.4.2, Listing 3.1) hands blocks of neighbouring cells to a fixed set of threads
that pull the next packet from a shared counter. Here a packet is a contiguous range of an array
already sorted by spatial block, the shared counter is the executor's queue, and the threads run
truly in parallel because the compiled kernels (:mod:`fcvr_vtk.jit`) and VTK release the GIL. Results are
returned in packet order, so the output does not depend on the number of threads.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

__all__ = ["resolve_threads", "packets", "map_ordered", "run_all", "aside", "Graph"]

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


def run_all(fns: Sequence[Callable[[], object]], threads: int) -> None:
    """Run every ``fn``, one at a time on the calling thread and ``threads − 1`` of the pool's
    (:func:`map_ordered` runs them all on the pool's, the caller waiting: for a step of well
    under a millisecond its two hand-overs cost what a second thread saves)."""
    graph = Graph()
    for fn in fns:
        graph.add(fn)
    graph.run(threads)


def aside(fn: Callable[[], R], threads: int) -> Callable[[], R]:
    """Start ``fn`` on one of the pool's threads and return a callable that waits for its
    result; the caller meanwhile runs other packets on the same pool (a sequential pass hidden
    behind parallel work). ``fn`` must not use the pool itself. With one thread ``fn`` runs
    when its result is asked for."""
    if threads <= 1:
        return fn
    return _pool(threads).submit(fn).result


class Graph:
    """Tasks that wait for one another, run by the calling thread and ``threads − 1`` of the
    pool's: each thread takes, whenever it is free, the ready task of highest rank (all those it
    waits for done). Barriers between steps (:func:`map_ordered` after :func:`map_ordered`)
    leave a thread idle whenever the steps' packets differ in cost; here a thread that is done
    early starts a later step's task whose inputs are ready. Each task writes its own outputs,
    so the results do not depend on the schedule; with one thread the tasks run in the order
    they were added (which must list every task after those it waits for)."""

    def __init__(self) -> None:
        self._tasks: list[tuple[Callable[[], object], tuple[int, ...], float]] = []

    def add(self, fn: Callable[[], object], after: Iterable[int] = (), rank: float = 0) -> int:
        """Add ``fn``, to run after the tasks ``after`` (ids returned by earlier calls); among
        ready tasks the highest ``rank`` runs first. Returns the task's id."""
        after = tuple(after)
        if any(not 0 <= a < len(self._tasks) for a in after):
            raise ValueError("a task can only wait for tasks added before it")
        self._tasks.append((fn, after, rank))
        return len(self._tasks) - 1

    def run(self, threads: int) -> None:
        """Run every task; the first exception a task raises is raised here (the tasks not yet
        started are then not run)."""
        if threads <= 1 or len(self._tasks) <= 1:
            for fn, _, _ in self._tasks:
                fn()
            return
        state = _GraphRun(self._tasks)
        helpers = [_pool(threads).submit(state.work) for _ in range(threads - 1)]
        state.work()
        for helper in helpers:
            helper.result()
        if state.error is not None:
            raise state.error


class _GraphRun:
    """One run of a :class:`Graph`: what is done, what is left, under one condition."""

    def __init__(self, tasks) -> None:
        self.tasks = tasks
        self.waiting = [len(after) for _, after, _ in tasks]
        self.then: list[list[int]] = [[] for _ in tasks]
        for i, (_, after, _) in enumerate(tasks):
            for a in after:
                self.then[a].append(i)
        self.ready = [i for i, n in enumerate(self.waiting) if n == 0]
        self.left = len(tasks)
        self.error: BaseException | None = None
        self.changed = threading.Condition()

    def work(self) -> None:
        """Take ready tasks until none is left (or one failed)."""
        with self.changed:
            while True:
                while not self.ready and self.left > 0 and self.error is None:
                    self.changed.wait()
                if not self.ready or self.error is not None:
                    return
                task = max(self.ready, key=lambda i: (self.tasks[i][2], -i))
                self.ready.remove(task)
                self.changed.release()
                try:
                    self.tasks[task][0]()
                except BaseException as error:  # noqa: BLE001 (raised again by Graph.run)
                    failed = error
                else:
                    failed = None
                finally:
                    self.changed.acquire()
                self.left -= 1
                if failed is not None and self.error is None:
                    self.error = failed
                for then in self.then[task]:
                    self.waiting[then] -= 1
                    if self.waiting[then] == 0:
                        self.ready.append(then)
                self.changed.notify_all()


def _pool(threads: int) -> ThreadPoolExecutor:
    pool = _POOLS.get(threads)
    if pool is None:
        pool = _POOLS[threads] = ThreadPoolExecutor(threads, thread_name_prefix="fcvr-lines")
    return pool

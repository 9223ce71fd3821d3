"""How fast the machine's memory answers right now, to report beside times that depend on it.

On the project's shared 2-CPU VMs the memory system runs at changing speeds while arithmetic does
not: in 30 rounds over about 10 s (session 6) a compute loop took 89–96 ms, a 200 MB stream
15–23 ms and 5 M random reads 46–89 ms. The line extractor's kernels are bound by memory latency,
so a per-view time means little without the state the memory was in when it was measured.
"""

from __future__ import annotations

import statistics
import threading
import time

import numpy as np

#: float32 entries of the probe's table: 128 MB, four times the L3 cache of these machines
TABLE = 1 << 25
#: random reads per probe (70–95 ms here: 17–22 ns a read)
READS = 1 << 22

_probe: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None


def _arrays() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The probe's table, read positions and output buffer, made once per process (the same
    reads every call, into a buffer kept from call to call: the first touch of fresh memory
    costs more than the reads on these VMs)."""
    global _probe
    if _probe is None:
        rng = np.random.default_rng(0)
        where = rng.integers(0, TABLE, READS).astype(np.intp)
        _probe = np.ones(TABLE, np.float32), where, np.ones(READS, np.float32)
    return _probe


def random_read_ns() -> float:
    """Nanoseconds per read of a float32 at a random place in a table far larger than the
    caches (numpy's compiled gather)."""
    table, where, out = _arrays()
    t0 = time.perf_counter()
    np.take(table, where, out=out)
    return 1e9 * (time.perf_counter() - t0) / READS


def two_thread_read_speedup(rounds: int = 3) -> float:
    """How much faster the probe's reads go on two threads (half each, side by side; numpy's
    gather releases the GIL) than on one (both halves in turn): the machine's own 1 → 2 thread
    scaling for memory-latency-bound work, the kind of work a view is, at this moment (on the
    2-CPU VMs: 1.8–1.9 when the second CPU is free, less when another tenant shares it). The
    median of ``rounds`` alternated pairs."""
    table, where, out = _arrays()
    half = len(where) // 2
    parts = [(where[:half], out[:half]), (where[half:], out[half:])]

    def serial() -> float:
        t0 = time.perf_counter()
        for w, o in parts:
            np.take(table, w, out=o)
        return time.perf_counter() - t0

    def side_by_side() -> float:
        t0 = time.perf_counter()
        (w0, o0), (w1, o1) = parts
        other = threading.Thread(target=np.take, args=(table, w1), kwargs={"out": o1})
        other.start()
        np.take(table, w0, out=o0)
        other.join()
        return time.perf_counter() - t0

    return statistics.median(serial() / side_by_side() for _ in range(rounds))

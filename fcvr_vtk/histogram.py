"""The histogram of a scan's values, in data units, for the isovalue and transfer-function
editors.

Every finite voxel counts (no sub-sampling: a thin structure, a few thousand voxels of bone or
contrast, must show); the array is read in slabs so that a large scan needs no full-size
temporary. Integer data with fewer distinct values than bins gets one bin per value, centred on
it (an 8-bit scan's 256 values are 256 bins), so no bin mixes two values.
"""

from __future__ import annotations

import dataclasses
import threading
import weakref

import numpy as np

from .volume import Volume

__all__ = ["Histogram", "value_histogram", "histogram_of", "DEFAULT_BINS"]

DEFAULT_BINS = 256
#: voxels per slab read at once
_CHUNK = 1 << 22


@dataclasses.dataclass(frozen=True)
class Histogram:
    """Counts of voxel values: ``counts[i]`` values in ``[edges[i], edges[i + 1])`` (the last
    bin includes its upper edge)."""

    edges: np.ndarray  # float64 (bins + 1,), data units
    counts: np.ndarray  # int64 (bins,)

    @property
    def centers(self) -> np.ndarray:
        return 0.5 * (self.edges[:-1] + self.edges[1:])

    @property
    def log_counts(self) -> np.ndarray:
        """``log10(1 + counts)``: air and soft tissue fill millions of voxels, bone thousands;
        on a log scale both show."""
        return np.log10(1.0 + self.counts)

    @property
    def total(self) -> int:
        return int(self.counts.sum())


#: integer data spanning at most this many values is counted per value, then binned
_PER_VALUE_SPAN = 1 << 20


def value_histogram(volume: Volume, bins: int = DEFAULT_BINS) -> Histogram:
    """The histogram of ``volume``'s finite values over its value range (see the module doc).

    Integer data is counted per value with ``bincount`` and the values then put in their bins
    (``searchsorted`` on the edges, as numpy bins); float data takes numpy's uniform-bin path (an
    index computed per voxel). Passing numpy an array of edges would sort every slab instead,
    ten times slower on a CT.
    """
    if bins < 1:
        raise ValueError(f"bins must be >= 1, got {bins}")
    low, high = (float(v) for v in volume.value_range)
    if not (np.isfinite(low) and np.isfinite(high)):  # no finite voxel: one empty bin
        return Histogram(edges=np.array([0.0, 1.0]), counts=np.zeros(1, np.int64))
    integers = volume.dtype.kind in "iub"
    if integers and high - low + 1 <= bins:
        edges = np.arange(low - 0.5, high + 1.0, 1.0)
    elif high <= low:
        edges = np.array([low - 0.5, low + 0.5])
    else:
        edges = np.linspace(low, high, bins + 1)
    n = len(edges) - 1
    flat = volume.array.reshape(-1)
    chunks = (flat[start : start + _CHUNK] for start in range(0, flat.size, _CHUNK))
    if integers and high - low < _PER_VALUE_SPAN:
        span = int(high - low) + 1
        per_value = np.zeros(span, np.int64)
        for chunk in chunks:
            per_value += np.bincount(chunk.astype(np.int64) - int(low), minlength=span)
        values = low + np.arange(span, dtype=np.float64)
        index = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, n - 1)
        counts = np.zeros(n, np.int64)
        np.add.at(counts, index, per_value)
        return Histogram(edges=edges, counts=counts)
    counts = np.zeros(n, np.int64)
    for chunk in chunks:
        if chunk.dtype.kind == "f":
            chunk = chunk[np.isfinite(chunk)]
        counts += np.histogram(chunk, bins=n, range=(edges[0], edges[-1]))[0]
    return Histogram(edges=edges, counts=counts)


#: volume -> its histogram (DEFAULT_BINS), kept while the volume lives
_COUNTED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_COUNTED_LOCK = threading.Lock()


def histogram_of(volume: Volume) -> Histogram:
    """``volume``'s histogram (:data:`DEFAULT_BINS`), counted once and kept while the volume
    lives; thread-safe (the first caller counts, e.g. a loading worker, later ones look up)."""
    with _COUNTED_LOCK:
        found = _COUNTED.get(volume)
    if found is None:
        found = value_histogram(volume)
        with _COUNTED_LOCK:
            found = _COUNTED.setdefault(volume, found)
    return found

"""Shared fixtures: the shared real datasets and small analytic volumes."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pytest

from fcvr_vtk import Volume

ROOT = Path(__file__).resolve().parents[1]
SHARED_DATA = Path(os.environ.get("FCVR_SHARED_DATA", ROOT.parent / "shared" / "data"))


@pytest.fixture(scope="session", autouse=True)
def line_kernels_compiled() -> None:
    """Compile the line extractor's numba kernels once, before the first test (on a fresh clone
    that takes a minute or more; later runs load them from the on-disk cache), so that no
    test's timeout measures the compiler. BENCHMARKS.md reports the compile time."""
    from fcvr_vtk.lines.warmup import warm_up

    warm_up()


#: the worker threads on which a window compiles numba kernels (app/window.py,
#: app/line_follow.py)
COMPILE_THREADS = ("npr-warm-up", "fcvr-line-kernels")


@pytest.fixture(autouse=True)
def background_compiles_finished():
    """After each test, wait for the compiles a window started on its worker threads. numba
    compiles under ``warnings.catch_warnings``, which swaps the process's warning handlers; a
    compile running on into a later test swaps out that test's ``pytest.warns`` recorder (seen
    as "DID NOT WARN" in tests/test_io_grid.py, the image filters compiling from an empty cache
    behind it)."""
    yield
    for thread in threading.enumerate():
        if thread.name in COMPILE_THREADS:
            thread.join(timeout=600)


@pytest.fixture(scope="session", autouse=True)
def app_settings_isolated(tmp_path_factory) -> None:
    """The window's saved layout and recent files go to a folder of this run, not the user's."""
    try:
        from PySide6 import QtCore
    except ImportError:
        return
    folder = str(tmp_path_factory.mktemp("qsettings"))
    for fmt in (QtCore.QSettings.Format.NativeFormat, QtCore.QSettings.Format.IniFormat):
        QtCore.QSettings.setPath(fmt, QtCore.QSettings.Scope.UserScope, folder)


@pytest.fixture(scope="session")
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"shared datasets not found at {SHARED_DATA}")
    return SHARED_DATA


def sphere_distance(n: int = 48, radius: float = 16.0, spacing=(1.0, 1.0, 1.0)) -> Volume:
    """A signed distance field (positive inside) of a sphere centred in an n³ mm box.

    The isovalue 0 is the sphere of ``radius`` mm; the field is linear along every ray from the
    centre, so the analytic hit point and normal are known everywhere.
    """
    spacing = np.asarray(spacing, float)
    extent = (n - 1) * 1.0
    shape = [int(round(extent / s)) + 1 for s in spacing]  # same physical box for every spacing
    axes = [np.arange(m) * s - extent / 2 for m, s in zip(shape, spacing)]
    x, y, z = np.meshgrid(*axes, indexing="ij")
    field = (radius - np.sqrt(x * x + y * y + z * z)).astype(np.float32)
    return Volume.from_array(field, spacing=spacing, origin=[a[0] for a in axes], order="xyz")


@pytest.fixture
def sphere() -> Volume:
    return sphere_distance()

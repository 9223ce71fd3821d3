"""The view-independent stage: the warm-up compiles what a scan needs, the phase clock, and the
parallel edge table against an independent reference, for any number of threads."""

from __future__ import annotations

import numpy as np
from lines_fixtures import torus_distance

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera
from fcvr_vtk.lines import LineExtractor, derivatives, mesh, noise, surface, tiles
from fcvr_vtk.lines.warmup import warm_up


def _signatures() -> dict[str, int]:
    kernels = {}
    for module in (derivatives, mesh, noise, surface, tiles):
        for name, value in vars(module).items():
            if hasattr(value, "signatures") and hasattr(value, "py_func"):
                kernels[f"{module.__name__}.{name}"] = len(value.signatures)
    return kernels


def test_warm_up_compiles_the_kernels_a_read_only_scan_uses():
    """Scans loaded through SimpleITK are read-only arrays, a different numba type from the
    warm-up's writable ones: the first isovalue on a real scan compiled three voxel kernels
    (seconds) until the stage handed every kernel read-only voxels."""
    warm_up()
    before = _signatures()
    torus = torus_distance(24, 7.0, 3.0)
    field = np.clip(40 * torus.array + 100, 0, 250).astype(np.int16)
    field.flags.writeable = False
    ex = LineExtractor(Volume(field, torus.spacing, torus.origin), 100.0, threads=2)
    ex.extract(Camera(azimuth=30, elevation=20))
    grown = {k: n - before.get(k, 0) for k, n in _signatures().items() if n != before.get(k, 0)}
    assert grown == {}


def test_phases_cover_the_stage():
    ex = LineExtractor(torus_distance(32, 9.0, 4.0), 0.0)
    phases = ex.surface.phases
    assert list(phases)[:2] == ["checks", "flying edges"]
    wall = sum(w for w, _ in phases.values())
    assert 0 < wall <= ex.surface.seconds
    assert all(w >= 0 and c >= 0 for w, c in phases.values())

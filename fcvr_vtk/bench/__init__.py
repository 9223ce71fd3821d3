"""Benchmark suites, run only through ``fcvr bench``.

A suite is a module in this package with ``run(quick: bool) -> SuiteResult``; register it in
:data:`SUITES`. Results are written as ``benchmarks/<suite>.json``; ``BENCHMARKS.md`` and the PNG
plots are regenerated from every JSON file present, so running one suite keeps the others' figures.
"""

from __future__ import annotations

from .result import Image, Plot, Series, SuiteResult, Table

#: suite name -> module (relative to this package) that defines ``run(quick)``
SUITES: dict[str, str] = {
    "load": "load_suite",
    "render": "render_suite",
    "lines": "lines_suite",
    "speed": "speed_suite",
    "lighting": "lighting_suite",
    "speed-correction": "speed_correction_suite",
    "npr": "npr_suite",
}

__all__ = ["SUITES", "Image", "Plot", "Series", "SuiteResult", "Table"]

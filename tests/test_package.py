"""The package's shape: no Qt in the library, unique import names, a working console script."""

from __future__ import annotations

import json
import subprocess
import sys

import fcvr_vtk


def _run(*code: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", ";".join(code)], capture_output=True, text=True, cwd=cwd
    )


def test_library_imports_no_qt():
    r = _run("import sys, fcvr_vtk, fcvr_vtk.cli", "print('PySide6' in sys.modules)")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False"


def test_installed_import_names_are_unique(tmp_path):
    # outside the checkout, so that only what is installed is importable
    r = _run("import importlib.util as u", "print(u.find_spec('app') is None)", cwd=tmp_path)
    assert r.stdout.strip() == "True", "a top-level 'app' package must not be importable"
    import fcvr_app
    import fcvr_glsl
    import fcvr_resources

    assert fcvr_app.__name__ == "fcvr_app" and fcvr_glsl and fcvr_resources


def test_version_and_help():
    r = subprocess.run([sys.executable, "-m", "fcvr_vtk", "--version"], capture_output=True, text=True)
    assert r.stdout.strip() == f"fcvr-vtk {fcvr_vtk.__version__}"
    r = subprocess.run([sys.executable, "-m", "fcvr_vtk", "--help"], capture_output=True, text=True)
    for cmd in ("open", "info", "render", "lines", "bench", "samples"):
        assert cmd in r.stdout


def test_samples_listed_with_licences():
    from fcvr_vtk.samples import samples

    listed = samples()
    assert listed[0].name == "ct-abdomen"
    for s in listed:
        assert s.path.is_file()
        folder = s.path.parent
        assert (folder / "PROVENANCE.txt").is_file() and (folder / "ATTRIBUTION.txt").is_file()
    r = subprocess.run([sys.executable, "-m", "fcvr_vtk", "samples"], capture_output=True, text=True)
    assert [line.split("\t")[0] for line in r.stdout.splitlines()] == [s.name for s in listed]


def test_bench_report_round_trip(tmp_path):
    from fcvr_vtk.bench import Image, Plot, Series, SuiteResult, Table
    from fcvr_vtk.bench.report import regenerate, write

    png = b"\x89PNG\r\n\x1a\n" + bytes(2000)
    result = SuiteResult(
        suite="load",
        summary="s",
        tables=[Table("t", ["a", "b"], [{"a": 1, "b": 0.5}])],
        plots=[Plot("p", "T", "x", "y", [Series("s", [1, 2], [3, 4])])],
        images=[Image("picture", "before and after", png)],
        machine={"cpu_count": 2},
    )
    md = write(result, tmp_path)
    text = md.read_text()
    assert "| 1 | 0.5 |" in text and "benchmarks/load_p.png" in text
    assert (tmp_path / "benchmarks" / "load_p.png").stat().st_size > 1000
    assert "![before and after](benchmarks/load_picture.png)" in text
    assert (tmp_path / "benchmarks" / "load_picture.png").read_bytes() == png
    assert json.loads((tmp_path / "benchmarks" / "load.json").read_text())["suite"] == "load"
    assert regenerate(tmp_path).read_text() == text


def test_public_names_resolve():
    for name in fcvr_vtk.__all__:
        assert getattr(fcvr_vtk, name) is not None, name


def test_closed_pipe_ends_quietly():
    """`fcvr samples | head -0`: the reader leaves before fcvr writes; no error text at all."""
    p = subprocess.Popen(
        [sys.executable, "-m", "fcvr_vtk", "samples"], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 141
    assert err == ""


def test_initial_scene_is_the_function_even_after_its_module_is_imported():
    import importlib

    module = importlib.import_module("fcvr_vtk.initial_scene")
    assert callable(fcvr_vtk.initial_scene) and fcvr_vtk.initial_scene is module.initial_scene

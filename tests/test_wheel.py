"""The package that installs clean: ``python -m build`` makes an sdist and a wheel (built from the
sdist) holding every GLSL snippet and resource, and the wheel installed into a fresh virtual
environment renders ``fcvr render --sample`` from there, away from the checkout.

How the fresh environment gets its dependencies (decided for CI's time and network; see
``packaging/README.md``): by default the wheel is installed ``--no-index --no-deps`` into a new
venv that sees the development venv's site-packages *after* its own, through a ``.pth`` path
line — so ``fcvr_vtk``, ``fcvr_glsl``, ``fcvr_resources`` and the ``fcvr`` script can only come
from the wheel (the editable install's hooks are ``.pth`` files there, which a path line does not
run), the dependencies are the ones CI's ``make`` install already fetched, and ``pip check``
verifies the wheel's declared requirements against them. Nothing is downloaded. With
``FCVR_WHEEL_TEST_FULL=1`` the wheel is installed with its dependencies resolved by pip from the
configured indexes instead (what a user's ``pip install`` does; network and minutes).
"""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import tarfile
import venv
import zipfile
from pathlib import Path

import imageio.v3 as iio
import pytest

ROOT = Path(__file__).resolve().parents[1]
FULL = os.environ.get("FCVR_WHEEL_TEST_FULL") == "1"

pytest.importorskip("build")

pytestmark = [pytest.mark.wheel, pytest.mark.render]


def _shipped_files() -> set[str]:
    """What the wheel must hold beside the code: package path -> from the source folders."""
    out = set()
    for folder, package in (("glsl_replacements", "fcvr_glsl"), ("resources", "fcvr_resources")):
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                out.add(f"{package}/{path.relative_to(ROOT / folder).as_posix()}")
    return out


def _run(cmd, **kwargs) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    return subprocess.run(cmd, capture_output=True, text=True, env=env, **kwargs)


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, Path]:
    out = tmp_path_factory.mktemp("dist")
    r = _run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(ROOT)], timeout=600)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    (wheel,) = out.glob("*.whl")
    (sdist,) = out.glob("*.tar.gz")
    return sdist, wheel


def test_sdist_and_wheel_hold_the_glsl_snippets_and_resources(built):
    sdist, wheel = built
    shipped = _shipped_files()
    assert len([f for f in shipped if f.endswith(".glsl")]) > 30
    assert any(f.startswith("fcvr_resources/samples/ct-abdomen/") for f in shipped)
    names = set(zipfile.ZipFile(wheel).namelist())
    assert not shipped - names, f"missing from the wheel: {sorted(shipped - names)[:10]}"
    assert not [n for n in names if n.startswith(("app/", "tests/", "resources/"))]
    with tarfile.open(sdist) as tar:
        members = {m.name.split("/", 1)[1] for m in tar.getmembers() if "/" in m.name}
    for folder in ("glsl_replacements", "resources"):
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                assert path.relative_to(ROOT).as_posix() in members


def _fresh_venv(where: Path, wheel: Path) -> Path:
    target = where / "venv"
    if FULL:
        venv.create(target, with_pip=True)
        r = _run([str(target / "bin" / "python"), "-m", "pip", "install", "-q", str(wheel)], timeout=1800)
    else:
        venv.create(target, with_pip=False)
        purelib = _run(
            [str(target / "bin" / "python"), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]
        ).stdout.strip()
        # the development venv's packages, after the fresh venv's own (a path line: its .pth
        # files, among them the editable install's, are not run)
        Path(purelib, "zz_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
        r = _run(
            [sys.executable, "-m", "pip", "--python", str(target / "bin" / "python"), "install",
             "-q", "--no-index", "--no-deps", str(wheel)],
            timeout=600,
        )  # fmt: skip
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return target


def test_wheel_installed_in_a_fresh_venv_renders_a_sample(built, tmp_path):
    _, wheel = built
    env_dir = _fresh_venv(tmp_path, wheel)
    python = env_dir / "bin" / "python"
    check = _run([sys.executable, "-m", "pip", "--python", str(python), "check"], timeout=300)
    assert check.returncode == 0, check.stdout + check.stderr
    where = _run(
        [str(python), "-c",
         "import fcvr_vtk, fcvr_glsl, fcvr_resources, fcvr_app; "
         "print(fcvr_vtk.__file__, fcvr_glsl.__file__, fcvr_resources.__file__, fcvr_app.__file__)"],
        cwd=tmp_path,
    )  # fmt: skip
    assert where.returncode == 0, where.stderr
    for path in where.stdout.split():
        assert Path(path).is_relative_to(env_dir), f"{path} is not from the installed wheel"
    sample = _run([str(env_dir / "bin" / "fcvr"), "samples"], cwd=tmp_path).stdout.split("\t")[0]
    out = tmp_path / "sample.png"
    r = _run(
        [str(env_dir / "bin" / "fcvr"), "render", "--sample", sample, "-o", str(out), "--size", "96", "96"],
        cwd=tmp_path, timeout=600,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    image = iio.imread(out)
    assert image.shape[:2] == (96, 96) and image.std() > 10

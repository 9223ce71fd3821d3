"""DICOM folders are walked without recursion: nesting deeper than Python's recursion limit
loads; symbolic-link loops end; unlistable folders are named, not fatal."""

from __future__ import annotations

import os
import shutil
import sys

import pytest

from fcvr_vtk.io import load, scan_dicom
from fcvr_vtk.io.walk import files_below


@pytest.fixture
def deep_folder(tmp_path):
    """``tmp_path/d/d/.../d`` nested deeper than the recursion limit, built and removed without
    recursion (``Path.mkdir(parents=True)`` and ``shutil.rmtree`` recurse too)."""
    chain = [tmp_path]
    for _ in range(sys.getrecursionlimit() + 200):
        chain.append(chain[-1] / "d")
        os.mkdir(chain[-1])
    yield chain[-1]
    for folder in reversed(chain[1:]):
        for entry in os.scandir(folder):
            if entry.is_dir(follow_symlinks=False):
                if entry.name != "d":
                    shutil.rmtree(entry.path)
            else:
                os.unlink(entry.path)
        os.rmdir(folder)


def test_a_series_nested_deeper_than_the_recursion_limit(tmp_path, deep_folder, shared_data):
    shutil.copytree(shared_data / "ct-head-64-dicom", deep_folder / "series")
    (deep_folder / "loop").symlink_to(tmp_path, target_is_directory=True)  # a link loop
    (tmp_path / "d" / "up").symlink_to("..", target_is_directory=True)
    scan = scan_dicom(tmp_path)
    assert [s.dims for s in scan] == [(64, 64, 93)] and scan.files_seen == 95  # + 2 .txt
    assert load(scan).dimensions == (64, 64, 93)


def test_files_below_lists_like_a_recursive_glob(tmp_path):
    for name in ("b/x", "a/c/y", "z", "a/w"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("")
    (tmp_path / "a" / "link-to-z").symlink_to(tmp_path / "z")
    (tmp_path / "b" / "link-to-a").symlink_to(tmp_path / "a", target_is_directory=True)
    os.mkfifo(tmp_path / "pipe")
    files, unlisted = files_below(tmp_path)
    expected = sorted(p for p in tmp_path.rglob("*") if p.is_file())  # the old walk, shallow here
    assert files == expected and unlisted == []
    assert [p.relative_to(tmp_path).as_posix() for p in files] == ["a/c/y", "a/link-to-z", "a/w", "b/x", "z"]


def test_an_unlistable_folder_is_reported(tmp_path):
    (tmp_path / "locked").mkdir()
    (tmp_path / "locked" / "f").write_text("")
    os.chmod(tmp_path / "locked", 0)
    try:
        files, unlisted = files_below(tmp_path)
        if os.access(tmp_path / "locked", os.R_OK):  # root reads anyway
            assert [p.name for p in files] == ["f"]
        else:
            assert files == [] and unlisted == [(tmp_path / "locked", "cannot list the folder: Permission denied")]
    finally:
        os.chmod(tmp_path / "locked", 0o755)

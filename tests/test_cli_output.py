"""Outputs of the command line: bad names refused before any work, a full device or disk is a
one-line error, a failed write leaves nothing half-written under the requested name, and reports
name their input without its path unless asked (``--report-paths``)."""

from __future__ import annotations

import errno
import json
import subprocess
import sys

import numpy as np
import pytest
import SimpleITK as sitk

from fcvr_vtk.cli import main
from fcvr_vtk.cli.output import write_output
from fcvr_vtk.errors import FcvrError


def _run(capsys, *args: str) -> tuple[int, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


@pytest.fixture
def patient_scan(tmp_path):
    """A 24³ sphere in a folder named after a patient, as hospital exports do."""
    folder = tmp_path / "DOE^JANE_0042"
    folder.mkdir()
    z, y, x = np.mgrid[:24, :24, :24]
    values = (100 - 6 * np.sqrt((x - 12) ** 2 + (y - 12) ** 2 + (z - 12) ** 2)).astype(np.float32)
    sitk.WriteImage(sitk.GetImageFromArray(values), str(folder / "DOE_JANE.mha"))
    return folder / "DOE_JANE.mha"


@pytest.mark.parametrize(
    "command, name, message",
    [
        ("render", "afile/x.png", "cannot write {tmp}/afile/x.png: {tmp}/afile is a file, not a folder"),
        ("lines", "afile/x.vtp", "cannot write {tmp}/afile/x.vtp: {tmp}/afile is a file, not a folder"),
        ("lines", "nofolder/x.vtp", "cannot write {tmp}/nofolder/x.vtp: there is no folder {tmp}/nofolder"),
        ("render", "image", "give -o a name ending in .png, got {tmp}/image"),
        ("render", "image.tiff", "give -o a name ending in .png, got {tmp}/image.tiff"),
        ("lines", "lines", "give -o a name ending in .vtp, got {tmp}/lines"),
        ("lines", "lines.obj", "give -o a name ending in .vtp, got {tmp}/lines.obj"),
    ],
)
def test_bad_output_names_fail_before_loading(tmp_path, capsys, monkeypatch, command, name, message):
    (tmp_path / "afile").write_text("")
    monkeypatch.setattr(
        f"fcvr_vtk.cli.{command}_cmd.load_source", lambda *a: pytest.fail("loaded before the check")
    )
    code, err = _run(capsys, command, "--sample", "ct-abdomen", "-o", str(tmp_path / name))
    assert code == 2
    assert err == f"fcvr {command}: error: {message.format(tmp=tmp_path)}\n"


def test_open_checks_its_png_name(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    code, err = _run(capsys, "open", "--sample", "ct-abdomen", "--png", str(tmp_path / "x.jpg"))
    assert code == 2 and err == f"fcvr open: error: give --png a name ending in .png, got {tmp_path}/x.jpg\n"


@pytest.mark.parametrize("command, suffix", [("render", ".png"), ("lines", ".vtp")])
def test_a_full_device_is_a_one_line_error(tmp_path, capsys, patient_scan, command, suffix):
    full = tmp_path / f"full{suffix}"
    full.symlink_to("/dev/full")
    extra = ["--size", "32", "32"] if command == "render" else ["--iso", "50"]
    code, err = _run(capsys, command, str(patient_scan), *extra, "-o", str(full))
    assert code == 2
    assert err.splitlines()[-1] == f"fcvr {command}: error: cannot write {full}: No space left on device"
    assert full.is_symlink()  # the device is written in place, never replaced
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DOE^JANE_0042", full.name]


def test_info_to_a_full_stdout():
    with open("/dev/full", "w") as full:
        run = subprocess.run(
            [sys.executable, "-m", "fcvr_vtk", "info", "--sample", "ct-abdomen"],
            stdout=full, stderr=subprocess.PIPE, text=True, timeout=120,
        )
    assert run.returncode == 1
    assert run.stderr == "fcvr info: error: cannot write the output: No space left on device\n"


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.png"
    target.write_bytes(b"old")

    def fails_half_way(path):
        path.write_bytes(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(FcvrError, match=f"cannot write {target}: No space left on device"):
        write_output(target, fails_half_way)
    assert target.read_bytes() == b"old" and [p.name for p in tmp_path.iterdir()] == ["out.png"]

    seen = []
    write_output(target, lambda p: (seen.append(p), p.write_bytes(b"new")))
    assert target.read_bytes() == b"new" and [p.name for p in tmp_path.iterdir()] == ["out.png"]
    assert seen[0].parent == tmp_path and seen[0].suffix == ".png" and seen[0] != target


@pytest.mark.parametrize("command, suffix", [("render", ".png"), ("lines", ".vtp")])
def test_reports_name_the_input_by_content_not_path(tmp_path, capsys, patient_scan, command, suffix):
    extra = ["--size", "32", "32"] if command == "render" else ["--iso", "50"]
    out, report = tmp_path / f"out{suffix}", tmp_path / "r.json"
    args = [command, str(patient_scan), *extra, "-o", str(out), "--report", str(report)]
    assert main(args) == 0
    text = report.read_text()
    assert "DOE" not in text and str(tmp_path) not in text
    volume_hash = json.loads(text)["input"]
    import hashlib

    array = sitk.GetArrayFromImage(sitk.ReadImage(str(patient_scan)))
    expected = hashlib.sha256(b"<f4 (24, 24, 24)\n" + array.tobytes()).hexdigest()
    assert volume_hash == {"format": "MetaImage", "dimensions": [24, 24, 24], "voxels_sha256": expected}

    assert main([*args, "--report-paths"]) == 0
    data = json.loads(report.read_text())
    assert data["input"]["path"] == str(patient_scan) and data["output"] == str(out)
    capsys.readouterr()


def test_an_unexpected_exception_is_still_one_line(capsys, monkeypatch):
    def broken(args):
        raise ValueError("first line\nsecond line")

    monkeypatch.setattr("fcvr_vtk.cli.samples_cmd.run", broken)
    monkeypatch.setattr("fcvr_vtk.cli.COMMANDS", {"samples": "samples_cmd"})
    assert main(["samples"]) == 1
    assert capsys.readouterr().err == (
        "fcvr samples: internal error: ValueError: first line (run with -v for the traceback)\n"
    )

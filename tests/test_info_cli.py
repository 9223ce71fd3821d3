"""``fcvr info``: the report, its JSON form, its errors, and that no patient identifier leaks."""

from __future__ import annotations

import io
import json
import subprocess
import sys

import pytest
import SimpleITK as sitk

from fcvr_vtk.cli import main
from fcvr_vtk.cli.progress import terminal_progress


def _info(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["info", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_acceptance_ct_head_json(shared_data):
    """The issue's acceptance line, through the installed console script."""
    run = subprocess.run(
        [sys.executable, "-m", "fcvr_vtk", "info", "--json", str(shared_data / "ct-head-64-dicom")],
        capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["dims"] == [64, 64, 93]
    assert report["spacing"] == [3.2, 3.2, 1.5]
    assert report["files"] == 93 and report["dtype"] == "int16" and report["modality"] == "CT"
    assert report["value_range"] == [0.0, 3926.0]
    assert len(report["series"]) == 1 and report["series"][0]["slices"] == 93
    assert {u["file"] for u in report["unreadable"]} == {"License.txt", "PROVENANCE.txt"}


def _identifiers(dicom_file) -> list[str]:
    reader = sitk.ImageFileReader()
    reader.SetFileName(str(dicom_file))
    reader.ReadImageInformation()
    tags = ("0010|0010", "0010|0020", "0010|0030", "0008|0050")
    return [reader.GetMetaData(t).strip() for t in tags if reader.HasMetaDataKey(t)]


@pytest.mark.parametrize("folder, first", [
    ("ct-head-64-dicom", "CTHead1.dcm"),
    ("mr-brain-multiseries-dicom", None),
])
@pytest.mark.parametrize("as_json", [True, False])
def test_no_patient_identifier_in_output(capsys, shared_data, folder, first, as_json):
    path = shared_data / folder
    dicom = path / first if first else next(p for p in sorted(path.iterdir()) if p.name.isdigit())
    ids = _identifiers(dicom)
    assert any(len(i) >= 3 for i in ids)  # the files do carry identifiers (CT head: all four)
    code, out, err = _info(capsys, *(["--json"] if as_json else []), str(path))
    assert code == 0
    text = out + err
    for value in ids:
        if len(value) >= 3:
            assert value not in text
    if as_json:  # short ones (the CT head's accession number is "1") must not be a value either
        values: list[str] = []
        json.loads(out, object_hook=lambda d: values.extend(str(v) for v in d.values()) or d)
        assert not {i for i in ids if i} & set(values)


def test_identity_is_kept_apart(shared_data):
    from fcvr_vtk.io import load

    v = load(shared_data / "ct-head-64-dicom")
    assert v.identity.patient_id == "8775070" and v.identity.birth_date == "20060101"
    assert "8775070" not in repr(v.identity) and "8775070" not in repr(v.metadata)


def test_text_report_lists_series_and_warnings(capsys, shared_data):
    code, out, _ = _info(capsys, str(shared_data / "mr-brain-multiseries-dicom"))
    assert code == 0
    assert "dimensions:  384 x 512 x 56" in out and "series (4):" in out
    assert (
        "grid:        resampled onto a regular grid (uneven slice spacing) from 384 x 512 x 55 "
        "stored voxels; shear 0°, slice spacing varies 98.2 %"
    ) in out
    assert " *  3" in out  # the selected one
    assert "mocoMEMPRAGE_220FOV RMS" in out and "175 slices" in out
    assert "warning: uneven slice spacing: gaps from 2.5 to 5 mm" in out
    assert "mesh.stl: not a DICOM file" in out


def test_series_option(capsys, shared_data):
    code, out, _ = _info(capsys, "--json", "--series", "2", str(shared_data / "mr-brain-multiseries-dicom"))
    assert code == 0 and json.loads(out)["dims"] == [192, 192, 176]
    code, out, _ = _info(capsys, "--raw-grid", "--series", "2", str(shared_data / "mr-brain-multiseries-dicom"))
    assert code == 0 and "dimensions:  192 x 192 x 175" in out
    assert "grid:        as stored although uneven slice spacing (raw grid); shear 0°" in out


def test_a_negative_series_is_an_index_out_of_range(capsys, shared_data):
    code, _, err = _info(capsys, "--series", "-1", str(shared_data / "ct-head-64-dicom"))
    assert code == 2 and err.endswith("no series -1: the folder holds 1 (0..0)\n")


def test_sample(capsys):
    code, out, _ = _info(capsys, "--json", "--sample", "ct-abdomen")
    assert code == 0 and json.loads(out)["dims"] == [122, 101, 112]


@pytest.mark.parametrize("target, reason", [
    ("dicom-robustness/MR_small.dcm", "a volume needs at least 2 slices"),
    ("dicom-robustness/SC_rgb_jpeg.dcm", "colour image"),
    ("classic", "no DICOM image found"),
    ("does-not-exist", "no such file or folder"),
])
def test_errors_are_one_line(capsys, shared_data, target, reason):
    code, out, err = _info(capsys, str(shared_data / target))
    assert code != 0 and out == ""
    assert err.count("\n") == 1 and reason in err and "Traceback" not in err
    assert err.startswith("fcvr info: error: ")


def test_progress_bar_only_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    assert terminal_progress(io.StringIO()) is None
    stream = Tty()
    bar = terminal_progress(stream)
    for done in range(0, 11):
        bar(done, 10, "read")
    text = stream.getvalue()
    assert text.endswith("read [" + "#" * 30 + "] 10/10\n") and text.count("\r") == 11


def test_progress_bar_on_stderr_survives_the_readers_silenced_descriptor(monkeypatch):
    """While an image library reads, descriptor 2 points at the null device (its codec noise is
    dropped); the bar, drawn through a duplicate of stderr, still reaches the terminal."""
    import os

    from fcvr_vtk.io.image import quiet_native_stderr

    master, terminal = os.openpty()
    saved = os.dup(2)
    os.dup2(terminal, 2)
    try:
        monkeypatch.setattr(sys, "stderr", open(2, "w", closefd=False))
        bar = terminal_progress()
        with quiet_native_stderr():
            bar(5, 10, "read")
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(terminal)
    assert b"read [" + b"#" * 15 in os.read(master, 4096)
    os.close(master)


def test_codec_noise_while_decoding_is_not_printed(capfd, shared_data):
    """GDCM decodes a 12-bit JPEG after its 8-bit codec printed 'Unsupported JPEG data
    precision 12' several times; none of it reaches stderr, progress still runs."""
    from fcvr_vtk.io.dicom_header import open_header
    from fcvr_vtk.io.dicom_read import _execute
    from fcvr_vtk.io.dicom_scan import series_of_file

    path = shared_data / "dicom-robustness/JPGExtended.dcm"
    calls = []
    capfd.readouterr()
    image, _ = _execute(series_of_file(path), lambda *a: calls.append(a), path.parent, open_header(path))
    assert image.GetSize()[:2] == (256, 1024) and calls
    assert capfd.readouterr().err == ""

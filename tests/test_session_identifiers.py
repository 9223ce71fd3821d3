"""Patient identifiers and the scan's location in a session file: found in the path whatever
the case and separators, the location then left out unless asked for; a scan inside the
session's folder is written relative to it (the study folder can move)."""

from __future__ import annotations

import json

from fcvr_vtk.scene import Scene
from fcvr_vtk.session import Session, identifiers_in_path, read_session, stored_path, write_session
from fcvr_vtk.volume import PatientIdentity

JANE = PatientIdentity(name="DOE^JANE^Q", patient_id="8775123", birth_date="19610704", accession_number="A-55")


def test_identifiers_are_found_whatever_the_case_and_the_separators():
    assert identifiers_in_path("/scans/doe_jane/ct", JANE) == ["patient name"]
    assert identifiers_in_path("/scans/JaneDoe", JANE) == ["patient name"]
    assert identifiers_in_path("/pacs/8775-123/1961.07.04", JANE) == ["patient ID", "birth date"]
    assert identifiers_in_path("/scans/head/ct", JANE) == []  # the initial Q and "A-55" are too short
    assert identifiers_in_path("/scans/doe", PatientIdentity()) == []  # nothing to look for


def test_a_location_with_identifiers_is_left_out_unless_asked_for(tmp_path):
    scan = tmp_path / "Doe_Jane-8775123" / "ct"
    scan.mkdir(parents=True)
    session = Session(scene=Scene(), data_path=scan, series_uid="1.2.3")
    path = tmp_path / "elsewhere" / "plan.fcvr.json"
    path.parent.mkdir()
    assert write_session(path, session, JANE) == ["patient name", "patient ID"]
    text = path.read_text().lower()
    assert "doe" not in text and "jane" not in text and "8775123" not in text
    data = json.loads(text)
    assert data["data"] == {"path": None, "series_uid": "1.2.3"}
    assert read_session(path).data_path is None
    assert write_session(path, session, JANE, keep_location=True) == ["patient name", "patient ID"]
    assert read_session(path).data_path == scan.resolve()  # the user asked: written as it is


def test_a_scan_inside_the_session_folder_is_written_relative_and_moves_with_it(tmp_path):
    study = tmp_path / "study"
    (study / "series" / "ct").mkdir(parents=True)
    path = study / "plan.fcvr.json"
    write_session(path, Session(scene=Scene(), data_path=study / "series" / "ct"))
    assert json.loads(path.read_text())["data"]["path"] == "series/ct"
    moved = tmp_path / "moved"
    study.rename(moved)
    assert read_session(moved / "plan.fcvr.json").data_path == (moved / "series" / "ct").resolve()
    assert stored_path(tmp_path / "a.nii", study / "s.json") == (tmp_path / "a.nii").resolve()

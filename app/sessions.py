"""File → Save session… / Open session…: the scan, the scene, the camera and the dock layout
(:mod:`fcvr_vtk.session` is the file format).

Opening a session checks the whole file first and loads its scan on a worker; only when both
succeeded does the window change — a corrupt, newer or unreadable session, or a scan that no
longer opens, is an error in the banner and the window stays as it was.

Patient identifiers: when the scan's location holds one of its patient's identifiers (a DICOM
folder named after the patient), saving asks whether to write it, leaving it out by default
(:func:`fcvr_vtk.session.write_session`). A session without a location opens on the scan shown
when its series UID is that one's, else it asks where the scan is.
"""

from __future__ import annotations

from pathlib import Path

from collections.abc import Callable

from PySide6 import QtWidgets

from fcvr_vtk.errors import FcvrError
from fcvr_vtk.camera import to_vtk_camera
from fcvr_vtk.session import Session, identifiers_in_path, read_session, view_of, write_session
from fcvr_vtk.volume import Volume

FILTER = "fcvr-vtk sessions (*.fcvr.json *.json)"


def capture(window) -> Session:
    """The window's state as a session; FcvrError when its scan came from no file."""
    if window.source is None:
        raise FcvrError("this scan was not opened from a file: a session could not find it again")
    return Session(
        scene=window.scene.copy(),
        data_path=Path(window.source).resolve(),
        series_uid=window.volume.metadata.get("series_uid"),
        preset=window.preset_name,
        view=view_of(window.view.renderer.GetActiveCamera()),
        layout=window.layout_state(),
    )


def ask_keep_location(window, kinds: list[str]) -> bool:
    """Ask whether the session may name the scan's location, which holds the patient's
    ``kinds`` of identifier; No (leave it out) is the default."""
    buttons = QtWidgets.QMessageBox.StandardButton
    answer = QtWidgets.QMessageBox.question(
        window,
        "Save session",
        f"The scan's location contains the {' and the '.join(kinds)}. Leave it out of the "
        "session file? (Opening the session will then ask where the scan is.)\n\n"
        "Yes: leave it out.  No: write the location into the session.",
        buttons.Yes | buttons.No,
        buttons.Yes,
    )
    return answer == buttons.No


def save(window, path: Path, keep_location: bool | None = None) -> bool:
    """Write the window's session to ``path``. When the scan's location holds a patient
    identifier, ``keep_location`` says whether to write it (None: ask, leaving it out by
    default)."""
    try:
        session = capture(window)
        found = identifiers_in_path(session.data_path, window.volume.identity)
        if found and keep_location is None:
            keep_location = ask_keep_location(window, found)
        write_session(path, session, window.volume.identity, keep_location=bool(keep_location))
    except FcvrError as exc:
        window.show_error(f"Could not save the session: {exc}")
        return False
    left_out = " (without the scan's location)" if found and not keep_location else ""
    window.statusBar().showMessage(f"Session saved to {path.name}{left_out}", 5000)
    return True


def ask_scan_location(window) -> Path | None:
    """Where is the scan of a session that does not say? A folder (DICOM) or a file."""
    name = QtWidgets.QFileDialog.getExistingDirectory(
        window, "The session does not name its scan: choose the scan's DICOM folder (Cancel: a file)"
    )
    if not name:
        name, _ = QtWidgets.QFileDialog.getOpenFileName(window, "Choose the session's scan file")
    return Path(name) if name else None


def open_session(window, path: Path, locate: Callable[[], Path | None] | None = None) -> None:
    """Read ``path``, then load its scan (unless it is the one shown) and apply it. A session
    without the scan's location opens on the scan shown when the series UID says it is that
    one, else on the scan ``locate()`` names (default: ask the user)."""
    try:
        session = read_session(path)
    except FcvrError as exc:
        window.show_error(f"Could not open the session: {exc}")
        return
    shown_uid = window.volume.metadata.get("series_uid")
    if session.data_path is None:
        if session.series_uid is not None and shown_uid == session.series_uid and window.source is not None:
            session.data_path = Path(window.source).resolve()
        else:
            chosen = (locate or (lambda: ask_scan_location(window)))()
            if chosen is None:
                window.show_error(f"Could not open the session: {path.name} names no scan and none was chosen")
                return
            session.data_path = Path(chosen).resolve()
    same_scan = (
        window.source is not None
        and Path(window.source).resolve() == session.data_path
        and shown_uid == session.series_uid
    )
    if same_scan:
        apply(window, session, window.volume, Path(window.source))
    else:
        window.opener.open_path(
            session.data_path, session.series_uid, loaded=lambda volume, p: apply(window, session, volume, p)
        )


def apply(window, session: Session, volume: Volume, path: Path) -> None:
    """Show ``volume`` as ``session`` left it."""
    window.show_volume(volume, session.scene, session.preset, source=path, fit_camera=False)
    restore_view(window, session)


def restore_view(window, session: Session) -> None:
    """The renderer camera and the dock layout of ``session`` (its scene is already shown)."""
    if session.view is not None:
        to_vtk_camera(session.view, window.view.renderer.GetActiveCamera())
        window.view.renderer.ResetCameraClippingRange()
        window.lines.refresh(render=False)
    if session.layout:
        window.restore_layout_state(session.layout)
    window.view.render()


def ask_save(window) -> None:
    name, _ = QtWidgets.QFileDialog.getSaveFileName(window, "Save session", "session.fcvr.json", FILTER)
    if name:
        save(window, Path(name))


def ask_open(window) -> None:
    name, _ = QtWidgets.QFileDialog.getOpenFileName(window, "Open session", "", FILTER)
    if name:
        open_session(window, Path(name))

"""File → Save session… / Open session…: the scan, the scene, the camera and the dock layout
(:mod:`fcvr_vtk.session` is the file format).

Opening a session checks the whole file first and loads its scan on a worker; only when both
succeeded does the window change — a corrupt, newer or unreadable session, or a scan that no
longer opens, is an error in the banner and the window stays as it was.
"""

from __future__ import annotations

from pathlib import Path

from PySide6 import QtWidgets

from fcvr_vtk.errors import FcvrError
from fcvr_vtk.camera import to_vtk_camera
from fcvr_vtk.session import Session, read_session, view_of, write_session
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


def save(window, path: Path) -> bool:
    try:
        write_session(path, capture(window))
    except FcvrError as exc:
        window.show_error(f"Could not save the session: {exc}")
        return False
    window.statusBar().showMessage(f"Session saved to {path.name}", 5000)
    return True


def open_session(window, path: Path) -> None:
    """Read ``path``, then load its scan (unless it is the one shown) and apply it."""
    try:
        session = read_session(path)
        if session.data_path is None:
            raise FcvrError(f"{path}: the session names no scan")
    except FcvrError as exc:
        window.show_error(f"Could not open the session: {exc}")
        return
    same_scan = (
        window.source is not None
        and Path(window.source).resolve() == session.data_path
        and window.volume.metadata.get("series_uid") == session.series_uid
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

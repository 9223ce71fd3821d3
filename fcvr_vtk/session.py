"""Session files: what the desktop window needs to come back to the same picture.

A session is versioned JSON (:data:`SESSION_VERSION`)::

    {"fcvr_session": 1,
     "data": {"path": "/scans/head", "series_uid": "1.2.3..." or null},
     "preset": "ct-bone",
     "scene": {... a Scene ...},
     "view": {"position": [x, y, z], "focal_point": [...], "view_up": [...],
              "view_angle": 30.0, "parallel_scale": 120.0, "parallel": false},
     "layout": "<the window's dock layout, base64>" or null}

``view`` is the renderer's camera as the user left it (the scene's camera holds it too, written
back when the mouse lets go). The scan is named by its path and series UID. The path is written
relative to the session's folder when the scan lies inside it (a study folder moved or copied
with its session still opens), else absolute.

Patient identifiers: a DICOM folder or file is often named after the patient. Before the path
is written, :func:`identifiers_in_path` looks for the scan's own identifiers in it (the name's
parts, the patient ID, the birth date, the accession number; case and separators ignored); if
one is there the location is left out (``"path": null``, the series UID kept) unless the caller
says ``keep_location=True`` — the desktop app asks the user, with leaving it out the default.
Opening such a session asks where the scan is. A scan without identifiers in its file (NIfTI,
NRRD) cannot be checked: its path is written as the user named it.
:func:`read_session` reads defensively (:mod:`fcvr_vtk.json_file`) and checks every field
before anything is returned, so a corrupt or newer file is one :class:`~fcvr_vtk.errors.FcvrError`
and the caller changes nothing; :func:`write_session` writes a temporary file and renames it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from .camera import ViewGeometry
from .errors import FcvrError, SceneError
from .json_file import read_json_file
from .scene import Scene
from .volume import PatientIdentity

__all__ = [
    "SESSION_VERSION", "Session", "view_of", "identifiers_in_path", "stored_path", "read_session",
    "write_session",
]

SESSION_VERSION = 1
#: largest session file read (a scene is at most 4 MiB, the layout a few KiB)
MAX_SESSION_BYTES = 5 << 20
MAX_LAYOUT_CHARS = 1 << 16
_KEYS = {"fcvr_session", "data", "preset", "scene", "view", "layout"}
_BASE64 = re.compile(r"[A-Za-z0-9+/=]*")


def view_of(vtk_camera) -> ViewGeometry:
    """A renderer camera's state (a ``vtkCamera``, world mm), to apply with
    :func:`fcvr_vtk.camera.to_vtk_camera`."""
    return ViewGeometry(
        position=np.array(vtk_camera.GetPosition()),
        focal_point=np.array(vtk_camera.GetFocalPoint()),
        view_up=np.array(vtk_camera.GetViewUp()),
        view_angle=float(vtk_camera.GetViewAngle()),
        parallel_scale=float(vtk_camera.GetParallelScale()),
        parallel=bool(vtk_camera.GetParallelProjection()),
    )


_VIEW_FIELDS = {f.name for f in dataclasses.fields(ViewGeometry)}


def _view_to_dict(view: ViewGeometry) -> dict[str, Any]:
    return {
        name: value.tolist() if isinstance(value, np.ndarray) else value
        for name, value in ((f, getattr(view, f)) for f in sorted(_VIEW_FIELDS))
    }


def _view_from_dict(data: Any) -> ViewGeometry:
    if not isinstance(data, dict) or set(data) != _VIEW_FIELDS:
        raise FcvrError(f"view must hold exactly {', '.join(sorted(_VIEW_FIELDS))}")
    vectors = {k: np.array(_vector(f"view.{k}", data[k])) for k in ("position", "focal_point", "view_up")}
    if np.array_equal(vectors["position"], vectors["focal_point"]) or not vectors["view_up"].any():
        raise FcvrError("view: the position must differ from the focal point, view_up must not be 0")
    angle = _number("view.view_angle", data["view_angle"])
    scale = _number("view.parallel_scale", data["parallel_scale"])
    if not (0 < angle < 180 and scale > 0):
        raise FcvrError("view: view_angle must lie in (0, 180) and parallel_scale be positive")
    if not isinstance(data["parallel"], bool):
        raise FcvrError("view.parallel must be true or false")
    return ViewGeometry(**vectors, view_angle=angle, parallel_scale=scale, parallel=data["parallel"])


#: identifier parts shorter than this are not looked for (initials match everywhere)
_MIN_PART = 3
_SEPARATORS = re.compile(r"[^0-9a-z]+")


def identifiers_in_path(path: str | Path, identity: PatientIdentity) -> list[str]:
    """Which of the patient's identifiers appear in ``path`` (the kinds — "patient name",
    "patient ID", "birth date", "accession number" — never the values): each name part
    (``^``/space separated) of at least three characters, and each other identifier, compared
    without case and with every run of separators (``_``, ``-``, ``.``, ``/``, spaces...)
    ignored, so ``DOE^JANE`` is found in ``/scans/doe_jane/`` and in ``/scans/JaneDoe``."""
    flat = _SEPARATORS.sub("", str(path).lower())
    found = []
    parts = [p for p in re.split(r"[\^\s,]+", identity.name.lower()) if len(p) >= _MIN_PART]
    if any(_SEPARATORS.sub("", p) in flat for p in parts):
        found.append("patient name")
    for kind, value in (
        ("patient ID", identity.patient_id),
        ("birth date", identity.birth_date),
        ("accession number", identity.accession_number),
    ):
        key = _SEPARATORS.sub("", value.lower())
        if len(key) >= _MIN_PART and key in flat:
            found.append(kind)
    return found


def stored_path(data_path: Path, session_path: Path) -> Path:
    """``data_path`` as a session at ``session_path`` writes it: relative to the session's
    folder when the scan lies inside it, else absolute."""
    data, folder = Path(data_path).resolve(), Path(session_path).resolve().parent
    return data.relative_to(folder) if data.is_relative_to(folder) else data


@dataclasses.dataclass
class Session:
    scene: Scene
    data_path: Path | None = None
    series_uid: str | None = None
    preset: str = ""
    view: ViewGeometry | None = None
    layout: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "fcvr_session": SESSION_VERSION,
            "data": {
                "path": None if self.data_path is None else str(self.data_path),
                "series_uid": self.series_uid,
            },
            "preset": self.preset,
            "scene": self.scene.to_dict(),
            "view": None if self.view is None else _view_to_dict(self.view),
            "layout": self.layout,
        }

    @classmethod
    def from_dict(cls, data: Any) -> Session:
        if not isinstance(data, dict) or "fcvr_session" not in data:
            raise FcvrError("not an fcvr-vtk session (no \"fcvr_session\" version)")
        version = data["fcvr_session"]
        if not isinstance(version, int) or isinstance(version, bool) or version < 1:
            raise FcvrError(f"session version {version!r} is not a version number")
        if version > SESSION_VERSION:
            raise FcvrError(
                f"session version {version} is newer than this fcvr-vtk reads (up to {SESSION_VERSION})"
            )
        unknown = sorted(set(data) - _KEYS)
        if unknown or "scene" not in data:
            raise FcvrError(f"unknown session field(s) {', '.join(unknown)}" if unknown else "no scene")
        source = data.get("data") or {}
        if not isinstance(source, dict) or set(source) - {"path", "series_uid"}:
            raise FcvrError("data must hold path and series_uid")
        path, uid = source.get("path"), source.get("series_uid")
        for name, value in (("data.path", path), ("data.series_uid", uid), ("preset", data.get("preset", ""))):
            if value is not None and not isinstance(value, str):
                raise FcvrError(f"{name} must be text or null")
        layout = data.get("layout")
        if layout is not None and not (
            isinstance(layout, str) and len(layout) <= MAX_LAYOUT_CHARS and _BASE64.fullmatch(layout)
        ):
            raise FcvrError("layout must be base64 text of the window's dock layout")
        try:
            scene = Scene.from_dict(data["scene"])
        except SceneError as exc:
            raise FcvrError(f"scene: {exc}") from None
        view = data.get("view")
        return cls(
            scene=scene,
            data_path=None if path is None else Path(path),
            series_uid=uid,
            preset=data.get("preset") or "",
            view=None if view is None else _view_from_dict(view),
            layout=layout,
        )


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FcvrError(f"{name} must be a finite number, got {json.dumps(value)[:40]}")
    return float(value)


def _vector(name: str, value: Any) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise FcvrError(f"{name} must be 3 numbers")
    x, y, z = (_number(name, v) for v in value)
    return (x, y, z)


def read_session(path: str | Path) -> Session:
    """The session in ``path`` (a relative scan path taken from the session's folder);
    :class:`FcvrError` naming the file says what is wrong."""
    data = read_json_file(path, MAX_SESSION_BYTES)
    try:
        session = Session.from_dict(data)
    except FcvrError as exc:
        raise FcvrError(f"{path}: {exc}") from None
    if session.data_path is not None and not session.data_path.is_absolute():
        session.data_path = Path(path).resolve().parent / session.data_path
    return session


def write_session(
    path: str | Path,
    session: Session,
    identity: PatientIdentity | None = None,
    keep_location: bool = False,
) -> list[str]:
    """Write ``session`` to ``path`` atomically (a temporary file renamed onto it), its scan
    path relative to the session's folder when inside it (:func:`stored_path`).

    ``identity`` is the scan's: when its identifiers appear in the path written
    (:func:`identifiers_in_path`) the location is left out unless ``keep_location``. Returns
    the kinds of identifier found (empty: the path holds none the scan names).
    """
    from .cli.output import write_output

    out = dataclasses.replace(session)
    found: list[str] = []
    if out.data_path is not None:
        out.data_path = stored_path(out.data_path, Path(path))
        found = identifiers_in_path(Path(session.data_path).resolve(), identity or PatientIdentity())
        if found and not keep_location:
            out.data_path = None
    text = json.dumps(out.to_dict(), indent=1)
    write_output(Path(path), lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return found

"""The scene camera: a few anatomical numbers turned into a concrete view.

The same :class:`Camera` drives offscreen renders, the desktop window's initial view and the
object-space line extractor, so :func:`view_geometry` is pure numpy and the VTK conversion is a
separate, tiny function.

The anatomical default view (azimuth 0, elevation 0) looks at the patient from the front
(anterior, the camera on the −Y side in LPS coordinates) with the head (+Z, superior) up, as a
surgeon facing the patient sees it. Positive azimuth moves the camera towards the patient's left
(+X); positive elevation moves it towards the head.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

__all__ = [
    "Camera", "ViewGeometry", "view_geometry", "volume_view", "camera_of_view", "to_vtk_camera",
    "from_vtk_camera",
]

VIEW_ANGLE_DEG = 30.0


@dataclasses.dataclass
class Camera:
    """Where the scene is seen from, relative to the anatomical default view.

    Attributes
    ----------
    azimuth : float
        Degrees about the patient's superior axis; 90 looks from the patient's left.
    elevation : float
        Degrees towards the head; 90 looks down from above the head.
    zoom : float
        Magnification (> 0); 1 fits the whole volume in the view.
    parallel : bool
        Parallel (orthographic) projection instead of perspective.
    frame : () or (x, y, z, radius)
        The sphere (centre in world mm, radius in mm) the view frames at zoom 1; empty frames
        the volume's box (:func:`volume_view`). The desktop window sets it to the visible
        content (:func:`fcvr_vtk.framing.content_frame`).
    roll : float
        Degrees the picture turns about the view direction (as ``vtkCamera.Roll``); 0 keeps the
        patient's superior axis up in the picture. A mouse rotation leaves one
        (:func:`camera_of_view`).

    Examples
    --------
    >>> Camera(azimuth=90).azimuth        # seen from the patient's left
    90.0
    """

    azimuth: float = 0.0
    elevation: float = 0.0
    zoom: float = 1.0
    parallel: bool = False
    frame: tuple = ()
    roll: float = 0.0

    def __post_init__(self) -> None:
        for name in ("azimuth", "elevation", "zoom", "roll"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ValueError(f"camera.{name} must be finite, got {value}")
            setattr(self, name, value)
        if self.zoom <= 0:
            raise ValueError(f"camera.zoom must be positive, got {self.zoom}")
        self.parallel = bool(self.parallel)
        self.frame = check_frame(self.frame)

    @classmethod
    def of(cls, camera) -> Camera:
        """A copy of any object with a camera's fields (such as ``scene.camera``); the fields it
        lacks take their defaults."""
        return cls(**{f.name: getattr(camera, f.name, f.default) for f in dataclasses.fields(cls)})


def check_frame(frame) -> tuple:
    """``()`` or four finite numbers (x, y, z, radius > 0), as a tuple; ValueError otherwise."""
    values = tuple(float(v) for v in frame)
    if values and (
        len(values) != 4 or not all(math.isfinite(v) for v in values) or values[3] <= 0
    ):
        raise ValueError(
            f"camera.frame must be empty or (x, y, z, radius) with radius > 0, got {list(values)}"
        )
    return values


@dataclasses.dataclass(frozen=True)
class ViewGeometry:
    """A concrete view in world (LPS, mm) coordinates."""

    position: np.ndarray
    focal_point: np.ndarray
    view_up: np.ndarray
    view_angle: float  # degrees, perspective only
    parallel_scale: float  # half the view height in mm, parallel only
    parallel: bool

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from the eye towards the focal point."""
        d = self.focal_point - self.position
        return d / np.linalg.norm(d)

    def view_vectors(self, points: np.ndarray) -> np.ndarray:
        """Unit vectors from each point towards the eye, shape (n, 3).

        For a parallel projection they are all the reversed view direction.
        """
        points = np.asarray(points, dtype=float)
        if self.parallel:
            return np.broadcast_to(-self.direction, points.shape).copy()
        v = self.position - points
        return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b of two 3-vectors, the products np.cross takes, without its array handling (five
    of its calls were 0.3 ms of every view's line extraction, on its serial path)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _rotate(v: np.ndarray, axis: np.ndarray, degrees: float) -> np.ndarray:
    """Rodrigues rotation of ``v`` about the unit ``axis``."""
    t = math.radians(degrees)
    return v * math.cos(t) + _cross(axis, v) * math.sin(t) + axis * (axis @ v) * (1 - math.cos(t))


def view_geometry(camera: Camera, center: np.ndarray, radius: float) -> ViewGeometry:
    """The view of a bounding sphere (``center``, ``radius`` in mm) that ``camera`` describes."""
    center = np.asarray(center, dtype=float)
    radius = max(float(radius), 1e-6)
    toward_eye = np.array([0.0, -1.0, 0.0])  # anterior
    up = np.array([0.0, 0.0, 1.0])  # superior
    toward_eye = _rotate(toward_eye, up, camera.azimuth)
    right = _cross(up, toward_eye)  # image right: the patient's left in the default view
    right /= np.linalg.norm(right)
    toward_eye = _rotate(toward_eye, right, -camera.elevation)
    up = _rotate(up, right, -camera.elevation)
    up = _rotate(up, -toward_eye, getattr(camera, "roll", 0.0))  # about the view direction
    distance = radius / math.sin(math.radians(VIEW_ANGLE_DEG / 2))
    return ViewGeometry(
        position=center + distance * toward_eye,
        focal_point=center,
        view_up=up,
        view_angle=VIEW_ANGLE_DEG / camera.zoom,
        parallel_scale=radius / camera.zoom,
        parallel=camera.parallel,
    )


def camera_of_view(view: ViewGeometry, parallel_scale: bool = True) -> Camera:
    """The :class:`Camera` whose :func:`view_geometry` is ``view`` (any view: the inverse of
    :func:`view_geometry`), e.g. the desktop view as the mouse left it.

    The frame's centre is the focal point and its radius the one that puts the eye at the
    view's distance (a dolly moves the frame, it is no zoom); the zoom is the view angle's
    (perspective) or the parallel scale's (parallel projection) ratio to the zoom-1 view's;
    azimuth, elevation and roll come from the view direction and the view-up (its part
    across the direction). Straight above or below the head the azimuth is 0 and the roll
    holds the turn. ``parallel_scale=False`` takes the zoom from the view angle also for a
    parallel view.
    """
    offset = np.asarray(view.position, float) - np.asarray(view.focal_point, float)
    distance = float(np.linalg.norm(offset))
    if not (np.isfinite(distance) and distance > 0):
        raise ValueError("the view's position and focal point must be distinct finite points")
    toward_eye = offset / distance
    elevation = math.degrees(math.asin(min(max(toward_eye[2], -1.0), 1.0)))
    horizontal = math.hypot(toward_eye[0], toward_eye[1])
    azimuth = math.degrees(math.atan2(toward_eye[0], -toward_eye[1])) if horizontal > 1e-9 else 0.0
    radius = distance * math.sin(math.radians(VIEW_ANGLE_DEG / 2))
    center = np.asarray(view.focal_point, float)
    upright = view_geometry(Camera(azimuth, elevation), center, radius)
    up = np.asarray(view.view_up, float)
    up = up - (up @ toward_eye) * toward_eye
    if not np.linalg.norm(up) > 0:
        raise ValueError("the view's up direction must not lie along its view direction")
    up /= np.linalg.norm(up)
    along = -toward_eye  # the view direction: roll turns the up vector about it
    roll = math.degrees(math.atan2(np.cross(upright.view_up, up) @ along, upright.view_up @ up))
    if view.parallel and parallel_scale:
        zoom = radius / float(view.parallel_scale)
    else:
        zoom = VIEW_ANGLE_DEG / float(view.view_angle)
    return Camera(
        azimuth=azimuth, elevation=elevation, zoom=zoom, parallel=bool(view.parallel),
        frame=(*center.tolist(), radius), roll=roll,
    )


def volume_view(camera: Camera, volume) -> ViewGeometry:
    """The view ``camera`` gives of ``volume``, as the renderer frames it (so lines extracted
    for this view match the image): the sphere of ``camera.frame``, else the box's centre and
    half diagonal."""
    frame = getattr(camera, "frame", ())
    if frame:
        return view_geometry(camera, np.asarray(frame[:3]), frame[3])
    corners = np.asarray(volume.corners)
    return view_geometry(camera, volume.center, float(np.linalg.norm(np.ptp(corners, axis=0)) / 2))


def to_vtk_camera(geometry: ViewGeometry, vtk_camera=None):
    """Set (or create) a ``vtkCamera`` to ``geometry`` and return it."""
    if vtk_camera is None:
        from vtkmodules.vtkRenderingCore import vtkCamera

        vtk_camera = vtkCamera()
    vtk_camera.SetFocalPoint(*geometry.focal_point)
    vtk_camera.SetPosition(*geometry.position)
    vtk_camera.SetViewUp(*geometry.view_up)
    vtk_camera.SetViewAngle(geometry.view_angle)
    vtk_camera.SetParallelScale(geometry.parallel_scale)
    vtk_camera.SetParallelProjection(geometry.parallel)
    return vtk_camera


def from_vtk_camera(vtk_camera) -> ViewGeometry:
    """The :class:`ViewGeometry` of a ``vtkCamera`` (the inverse of :func:`to_vtk_camera`):
    the desktop view as the mouse left it, for an export."""
    return ViewGeometry(
        position=np.array(vtk_camera.GetPosition(), float),
        focal_point=np.array(vtk_camera.GetFocalPoint(), float),
        view_up=np.array(vtk_camera.GetViewUp(), float),
        view_angle=float(vtk_camera.GetViewAngle()),
        parallel_scale=float(vtk_camera.GetParallelScale()),
        parallel=bool(vtk_camera.GetParallelProjection()),
    )

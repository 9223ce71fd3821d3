"""View menu: reset the view, the six anatomical views, parallel projection.

Each sets the scene's camera as a whole (one change, one frame) with its ``frame`` fitted to
what is visible (:mod:`fcvr_vtk.framing`), so a head in a wide box of air, a thin slab or an
oblique series fills the view. The directions are the patient's: the scan's direction matrix
has placed its grid in LPS patient space, so *Anterior* looks at the patient's face whatever
the acquisition's orientation or tilt, with the head up (superior and inferior views: the
patient's front up).
"""

from __future__ import annotations

from PySide6 import QtGui

from fcvr_vtk.camera import Camera
from fcvr_vtk.framing import content_corners, content_frame
from fcvr_vtk.scene import SceneCamera

#: (name, azimuth, elevation, shortcut)
ANATOMICAL_VIEWS = (
    ("Anterior", 0.0, 0.0, "Ctrl+1"),
    ("Posterior", 180.0, 0.0, "Ctrl+2"),
    ("Left", 90.0, 0.0, "Ctrl+3"),
    ("Right", -90.0, 0.0, "Ctrl+4"),
    ("Superior", 0.0, 90.0, "Ctrl+5"),
    ("Inferior", 0.0, -90.0, "Ctrl+6"),
)


def fitted_camera(
    volume, scene, azimuth: float, elevation: float, parallel: bool, aspect: float = 1.0,
    roll: float = 0.0,
) -> SceneCamera:
    """A zoom-1 camera looking from ``azimuth``/``elevation`` (turned by ``roll``) framed on the
    visible content, for a view ``aspect`` times as wide as high (or wider)."""
    center, radius = content_frame(
        content_corners(volume, scene), Camera(azimuth, elevation, 1.0, parallel), aspect
    )
    return SceneCamera(
        azimuth=azimuth, elevation=elevation, zoom=1.0, parallel=parallel, frame=(*center, radius),
        roll=roll,
    )


def install(window) -> QtGui.QAction:
    """Add the entries to ``window``'s View menu; returns the parallel-projection toggle."""
    menu = window.menu("View")
    menu.addSeparator()
    window._action("View", "&Reset view", lambda: window.fit_view(), "Ctrl+0")
    views = menu.addMenu("&Anatomical views")
    for name, azimuth, elevation, key in ANATOMICAL_VIEWS:
        action = views.addAction(name, lambda a=azimuth, e=elevation: window.fit_view(a, e))
        action.setShortcut(key)
        window.addAction(action)  # shortcuts work with the menu closed
    parallel = window._action("View", "&Parallel projection", window.set_parallel, "Ctrl+Shift+P")
    parallel.setCheckable(True)
    parallel.setChecked(window.scene.camera.parallel)
    return parallel

"""Small windows for the GUI tests (a 32³ CT-like ball: quick to upload and draw)."""

from __future__ import annotations

import numpy as np
import pytest


def ball_volume(n: int = 32, spacing=(1.0, 1.0, 1.0)):
    from fcvr_vtk import Volume

    g = np.mgrid[:n, :n, :n].astype(np.float32) - (n - 1) / 2
    return Volume((1000 - 60 * np.sqrt((g**2).sum(0))).astype(np.float32), spacing=spacing, modality="CT")


def view_frame(window) -> np.ndarray:
    """The 3-D view drawn now, as a float RGB(A) array."""
    window.view.render()
    return window.view.screenshot(return_img=True).astype(float)


def shown_window(qtbot, volume=None, size=(800, 600)):
    """A :class:`~fcvr_app.window.MainWindow` on ``volume`` (default: the ball), shown."""
    from fcvr_app.window import MainWindow
    from fcvr_vtk.initial_scene import initial_scene

    volume = ball_volume() if volume is None else volume
    w = MainWindow(volume, initial_scene(volume))
    w.resize(*size)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


@pytest.fixture
def window(qtbot):
    """The ball in a shown 800 × 600 window (import this fixture into a test module)."""
    return shown_window(qtbot)

"""The lines & styles panel: the named styles (``resources/styles.json``), every parameter of
the image-space filters and the object-space styles, and the line drawings.

Choosing a style applies it whole (:func:`fcvr_vtk.styles.apply_style`: the style section and
the switches styles set are reset first); each parameter below can then be changed, and the
rows follow the scene, so they show what the style set. Edge thresholds, Kuwahara radius and
saturation are image-space filter parameters (no shader rebuild); ridges and volumetric
contours are shader features (a rebuild when switched).
"""

from __future__ import annotations

from PySide6 import QtCore, QtWidgets

from fcvr_vtk.scene import EDGE_FILTERS, LINE_MODES, LINE_ORDERS, Scene
from fcvr_vtk.styles import apply_style, describe_style, style_names

from .controls import DragHooks, combo
from .scene_form import Field, SceneForm

__all__ = ["StylesPanel", "STYLE_FIELDS", "LINE_FIELDS"]

STYLE_FIELDS = (
    Field("style", "edges", "Edge detector", "choice", choices=EDGE_FILTERS),
    Field("style", "edge_color", "Edge colour", "color"),
    Field("style", "sobel_threshold", "Sobel threshold", "slider", 0.0, 4.0, shown_when=("edges", "sobel")),
    Field("style", "dog_sigma", "DoG sigma", "slider", 0.3, 8.0, 1, "px", shown_when=("edges", "dog")),
    Field("style", "dog_threshold", "DoG threshold", "slider", 0.0, 0.2, 3, shown_when=("edges", "dog")),
    Field("style", "canny_sigma", "Canny sigma", "slider", 0.3, 8.0, 1, "px", shown_when=("edges", "canny")),
    Field("style", "canny_low", "Canny low", "slider", 0.0, 1.0, shown_when=("edges", "canny")),
    Field("style", "canny_high", "Canny high", "slider", 0.0, 1.0, shown_when=("edges", "canny")),
    Field("style", "canny_hysteresis", "Canny hysteresis", "check", shown_when=("edges", "canny")),
    Field(
        "style", "kuwahara_radius", "Kuwahara radius", "int", 0, 16, unit="px",
        tip="abstraction of the context; 0 is off",
    ),
    Field("style", "saturation", "Context saturation", "slider", 0.0, 1.0, tip="1 is off"),
    Field("style", "order", "Compositing", "choice", choices=LINE_ORDERS),
    Field("style", "ridges", "Ridge and valley lines", "check"),
    Field("style", "ridge_threshold", "Ridge threshold", "slider", 0.0, 2.0, unit="1/mm", enabled_by="ridges"),
    Field("style", "valley_threshold", "Valley threshold", "slider", 0.0, 2.0, unit="1/mm", enabled_by="ridges"),
    Field("style", "ridge_color", "Ridge colour", "color", enabled_by="ridges"),
    Field("style", "valley_color", "Valley colour", "color", enabled_by="ridges"),
    Field("style", "volumetric_contours", "Volumetric contours (context)", "check"),
    Field("style", "contour_a", "Contour a", "slider", 0.0, 500.0, 0, enabled_by="volumetric_contours"),
    Field("style", "contour_b", "Contour b", "slider", 0.0, 2000.0, 0, enabled_by="volumetric_contours"),
    Field("style", "contour_c", "Contour c", "slider", 0.0, 16.0, 1, enabled_by="volumetric_contours"),
)

LINE_FIELDS = (
    Field("lines", "contours", "Contours", "check"),
    Field("lines", "suggestive", "Suggestive contours", "check"),
    Field("lines", "min_angle_deg", "Suggestive angle", "slider", 0.0, 45.0, 1, "°"),
    Field("lines", "min_strength", "Suggestive strength", "slider", 0.0, 20.0, 1),
    Field("lines", "mode", "Extraction", "choice", choices=LINE_MODES),
    Field("lines", "color", "Line colour", "color"),
    Field("lines", "width", "Line width", "slider", 0.5, 10.0, 1, "px"),
    Field("lines", "depth_tolerance", "Depth tolerance", "slider", 0.0, 16.0, 1, "voxels"),
)


class StylesPanel(QtWidgets.QWidget):
    """The style chooser over the style and line parameters of ``scene``."""

    def __init__(self, scene: Scene, parent=None, *, drags: DragHooks | None = None) -> None:
        super().__init__(parent)
        self.scene = scene
        self.style = combo(style_names(), self._set_style)
        for i, name in enumerate(style_names()):
            self.style.setItemData(i, describe_style(name), QtCore.Qt.ItemDataRole.ToolTipRole)
        self.form = SceneForm(scene, STYLE_FIELDS + LINE_FIELDS, drags=drags)
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        top = QtWidgets.QFormLayout()
        top.addRow("Style", self.style)
        layout.addLayout(top)
        layout.addWidget(self.form)
        layout.addStretch(1)
        self.follow()
        self._unobserve = scene.observe(self._scene_changed)

    def _set_style(self, name: str) -> None:
        apply_style(self.scene, name)

    def _scene_changed(self, path: str) -> None:
        if path in ("", "style", "style.name"):
            self.follow()

    def follow(self) -> None:
        with QtCore.QSignalBlocker(self.style):
            self.style.setCurrentText(self.scene.style.name)

    def close_panel(self) -> None:
        self._unobserve()
        self.form.close_form()

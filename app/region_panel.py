"""The region panel: the focus region (sphere, box, mask, lens) and the cropping box and clip
planes, each with its 3-D widget in the view.

- A sphere widget (drag to move, right-drag to resize) or a box widget (faces and centre
  handles, no rotation: the box stays along the LPS axes) for a sphere or box region; a lens
  follows the mouse over the view; a mask is read from a file chosen with a dialog.
- A box widget for the cropping box and an implicit-plane widget per clip plane.
- Reset puts the region on the volume's centre, the cropping box on the volume's bounds and
  removes the planes.

Like the other panels, the widgets only write to ``scene.region`` / ``scene.clip`` and follow
them (a loaded session or the console moves the 3-D widgets too); everything they set is in
the scene, hence in its JSON.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6 import QtCore, QtWidgets

from fcvr_vtk.errors import FcvrError
from fcvr_vtk.region import load_mask
from fcvr_vtk.scene import MAX_CLIP_PLANES, REGION_KINDS, Region, Scene
from fcvr_vtk.volume import Volume

from .controls import ValueSlider, check, combo

__all__ = ["RegionPanel"]


def _bounds(center, size) -> list[float]:
    c, h = np.asarray(center, float), np.asarray(size, float) / 2
    return [c[0] - h[0], c[0] + h[0], c[1] - h[1], c[1] + h[1], c[2] - h[2], c[2] + h[2]]


def _center_size(bounds) -> tuple[tuple, tuple]:
    b = np.asarray(bounds, float).reshape(3, 2)
    return tuple(b.mean(axis=1)), tuple(np.maximum(b[:, 1] - b[:, 0], 1e-3))


class _BoxWidget:
    """An axis-aligned VTK box widget; ``on_change(bounds)`` after each interaction."""

    def __init__(self, interactor, on_change, color) -> None:
        from vtkmodules.vtkCommonDataModel import vtkPolyData
        from vtkmodules.vtkInteractionWidgets import vtkBoxRepresentation, vtkBoxWidget2

        self.rep = vtkBoxRepresentation()
        self.rep.SetPlaceFactor(1.0)
        self.rep.GetOutlineProperty().SetColor(*color)
        self.widget = vtkBoxWidget2()
        self.widget.SetInteractor(interactor)
        self.widget.SetRepresentation(self.rep)
        self.widget.RotationEnabledOff()
        self._poly = vtkPolyData()
        self.widget.AddObserver("InteractionEvent", lambda *_: on_change(self.bounds()))

    def bounds(self) -> tuple:
        self.rep.GetPolyData(self._poly)
        return self._poly.GetBounds()

    def place(self, bounds) -> None:
        self.rep.PlaceWidget(list(bounds))

    def show(self, on: bool) -> None:
        self.widget.SetEnabled(int(on))


class RegionPanel(QtWidgets.QWidget):
    """Region and clip controls for ``scene`` on ``volume``, with 3-D widgets in ``plotter``
    (a pyvistaqt ``QtInteractor``)."""

    def __init__(self, scene: Scene, volume: Volume, plotter, parent=None) -> None:
        super().__init__(parent)
        from vtkmodules.vtkInteractionWidgets import vtkSphereWidget

        self.scene, self.volume, self.plotter = scene, volume, plotter
        self._interactor = interactor = plotter.iren.interactor
        self._following = False
        self._lens_tag = None

        # -- region -------------------------------------------------------------------
        self.kind = combo(list(REGION_KINDS), self._set_kind)
        self.mask_button = QtWidgets.QPushButton("Mask file…")
        self.mask_button.clicked.connect(self._choose_mask)
        self.mask_label = QtWidgets.QLabel()
        self.mask_label.setWordWrap(True)
        size = float(np.max(np.ptp(volume.corners, axis=0)))
        self.falloff = ValueSlider(0.0, max(size / 4, 1.0), "mm", decimals=1)
        self.falloff.valueChanged.connect(lambda v: setattr(self.scene.region, "falloff", v))
        self.see_through = ValueSlider(0.0, 1.0, "", decimals=2)
        self.see_through.valueChanged.connect(
            lambda v: setattr(self.scene.region, "context_opacity", v)
        )
        self.importance = check(
            "Important for adaptive sampling", scene.region.importance,
            lambda on: setattr(self.scene.region, "importance", on),
        )
        self.sphere = vtkSphereWidget()
        self.sphere.SetInteractor(interactor)
        self.sphere.SetRepresentationToWireframe()
        self.sphere.GetSphereProperty().SetColor(1.0, 0.8, 0.2)
        self.sphere.TranslationOn()
        self.sphere.ScaleOn()
        self.sphere.AddObserver("InteractionEvent", self._sphere_moved)
        self.region_box = _BoxWidget(interactor, self._region_box_moved, (1.0, 0.8, 0.2))

        # -- clip ---------------------------------------------------------------------
        self.crop = check("Crop box", scene.clip.crop, lambda on: setattr(self.scene.clip, "crop", on))
        self.crop_box = _BoxWidget(interactor, self._crop_box_moved, (0.3, 0.8, 1.0))
        self.add_plane = QtWidgets.QPushButton("Add clip plane")
        self.add_plane.clicked.connect(self._add_plane)
        self.remove_planes = QtWidgets.QPushButton("Remove planes")
        self.remove_planes.clicked.connect(lambda: setattr(self.scene.clip, "planes", ()))
        self.reset = QtWidgets.QPushButton("Reset region and clipping")
        self.reset.clicked.connect(self.reset_all)
        self.planes: list = []  # (widget, representation) per clip plane

        form = QtWidgets.QFormLayout(self)
        form.setContentsMargins(0, 0, 0, 0)
        form.addRow("Focus region", self.kind)
        form.addRow(self.mask_button, self.mask_label)
        form.addRow("Smooth border", self.falloff)
        form.addRow("Context inside", self.see_through)
        form.addRow("", self.importance)
        form.addRow("", self.crop)
        buttons = QtWidgets.QHBoxLayout()
        buttons.addWidget(self.add_plane)
        buttons.addWidget(self.remove_planes)
        form.addRow(buttons)
        form.addRow(self.reset)
        self.follow()
        self._unobserve = scene.observe(self._scene_changed)

    # -- widgets -> scene ------------------------------------------------------------------
    def _set_kind(self, kind: str) -> None:
        if not self._following:
            self.scene.region.kind = kind

    def _choose_mask(self) -> None:
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self, "Label mask on the scan's grid")
        if path:
            self.set_mask(path)

    def set_mask(self, path: str | Path) -> None:
        """Make the label mask at ``path`` the region (an unusable one is shown, not set)."""
        trial = Region.from_dict({**self.scene.region.to_dict(), "mask": str(path)})
        try:
            mask = load_mask(trial, self.volume)
        except FcvrError as exc:
            self.mask_label.setText(str(exc))
            return
        self.scene.region.mask = str(path)
        self.scene.region.kind = "mask"
        self.mask_label.setText(f"{int(mask.inside.sum())} voxels")

    def _sphere_moved(self, *_) -> None:
        center, radius = tuple(self.sphere.GetCenter()), float(self.sphere.GetRadius())
        self.scene.region.center = center  # (the panel follows: the widget is set back)
        self.scene.region.radius = max(radius, 1e-3)

    def _region_box_moved(self, bounds) -> None:
        center, size = _center_size(bounds)
        self.scene.region.center, self.scene.region.size = center, size

    def _crop_box_moved(self, bounds) -> None:
        center, size = _center_size(bounds)
        self.scene.clip.crop_center, self.scene.clip.crop_size = center, size

    def _add_plane(self) -> None:
        planes = self.scene.clip.planes
        if len(planes) >= MAX_CLIP_PLANES:
            return
        # through the volume's centre, keeping the far side of the default anterior view
        self.scene.clip.planes = (*planes, (*self.volume.center, 0.0, 1.0, 0.0))

    def _plane_moved(self, index: int, rep) -> None:
        planes = list(self.scene.clip.planes)
        planes[index] = (*rep.GetOrigin(), *rep.GetNormal())
        self.scene.clip.planes = planes

    def _lens_moved(self, *_) -> None:
        x, y = self._interactor.GetEventPosition()
        w, h = self.plotter.render_window.GetSize()
        if w > 0 and h > 0:
            fx, fy = min(max(x / w, 0.0), 1.0), min(max(1.0 - y / h, 0.0), 1.0)
            self.scene.region.lens_center = (fx, fy)

    def set_volume(self, volume: Volume) -> None:
        """Follow another scan (the window opened one): the reset and the mask use its grid."""
        self.volume = volume
        self.mask_label.clear()
        # the region and clip sections were followed (and drawn) as the scene took the new
        # scan's: this re-places the widgets without a second full frame of the new scan
        self.follow(render=False)

    def reset_all(self) -> None:
        """The region on the volume's centre at a quarter of its size, the crop box on its
        bounds (off), no clip planes."""
        b = np.asarray(self.volume.bounds, float).reshape(3, 2)
        center, size = tuple(b.mean(axis=1)), tuple(np.maximum(b[:, 1] - b[:, 0], 1e-3))
        quarter = float(np.min(size)) / 4
        self.scene.update({
            "region": {"center": center, "radius": quarter, "size": (2 * quarter,) * 3,
                       "falloff": 0.0, "context_opacity": 1.0},
            "clip": {"crop": False, "crop_center": center, "crop_size": size, "planes": ()},
        })

    # -- scene -> widgets ------------------------------------------------------------------
    def _scene_changed(self, path: str) -> None:
        if path == "" or path.startswith(("region", "clip")):
            self.follow()

    def follow(self, render: bool = True) -> None:
        """Show the scene's region and clip sections, in the panel and as 3-D widgets
        (``render``: draw the frame now)."""
        region, clip = self.scene.region, self.scene.clip
        self._following = True
        try:
            self.kind.setCurrentText(region.kind)
            self.falloff.set_value(region.falloff)
            self.see_through.set_value(region.context_opacity)
            for box, on in ((self.importance, region.importance), (self.crop, clip.crop)):
                with QtCore.QSignalBlocker(box):
                    box.setChecked(on)
            self.sphere.PlaceWidget(*_bounds(region.center, (2 * region.radius,) * 3))
            self.sphere.SetCenter(*region.center)
            self.sphere.SetRadius(region.radius)
            self.sphere.SetEnabled(int(region.kind == "sphere"))
            self.region_box.place(_bounds(region.center, region.size))
            self.region_box.show(region.kind == "box")
            self.crop_box.place(_bounds(clip.crop_center, clip.crop_size))
            self.crop_box.show(clip.crop)
            self._follow_planes(clip.planes)
            self._follow_lens(region.kind == "lens")
        finally:
            self._following = False
        if render and self.plotter.iren is not None:  # (not after the view closed)
            self.plotter.render()

    def _follow_planes(self, planes) -> None:
        from vtkmodules.vtkInteractionWidgets import (
            vtkImplicitPlaneRepresentation,
            vtkImplicitPlaneWidget2,
        )

        while len(self.planes) > len(planes):
            widget, _ = self.planes.pop()
            widget.Off()
        while len(self.planes) < len(planes):
            index = len(self.planes)
            rep = vtkImplicitPlaneRepresentation()
            rep.SetPlaceFactor(1.0)
            rep.PlaceWidget(list(self.volume.bounds))
            rep.OutlineTranslationOff()
            rep.SetDrawPlane(False)
            widget = vtkImplicitPlaneWidget2()
            widget.SetInteractor(self._interactor)
            widget.SetRepresentation(rep)
            widget.AddObserver("InteractionEvent", lambda *_, i=index, r=rep: self._plane_moved(i, r))
            widget.On()
            self.planes.append((widget, rep))
        for (_, rep), plane in zip(self.planes, planes):
            rep.SetOrigin(*plane[:3])
            rep.SetNormal(*plane[3:])

    def _follow_lens(self, on: bool) -> None:
        if on and self._lens_tag is None:
            self._lens_tag = self._interactor.AddObserver("MouseMoveEvent", self._lens_moved)
        elif not on and self._lens_tag is not None:
            self._interactor.RemoveObserver(self._lens_tag)
            self._lens_tag = None

    def close_panel(self) -> None:
        """Stop following the scene and remove the 3-D widgets."""
        self._unobserve()
        self._follow_lens(False)
        for widget in (self.sphere, self.region_box.widget, self.crop_box.widget):
            widget.Off()
        self._follow_planes(())

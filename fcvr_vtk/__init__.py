"""fcvr-vtk: focus + context direct volume rendering of medical scans on VTK.

The public surface is what this module lists in ``__all__``; everything else (submodules, names
with a leading underscore) is private by convention and may change between versions.

- loading: :func:`load` (DICOM folder or file, NRRD, NIfTI, MetaImage, .vti), :class:`Volume`,
  :func:`as_volume` (a ``pyvista.ImageData`` or numpy array, accepted wherever a Volume is),
  :func:`scan_dicom`, :func:`sample_path`;
- the scene: :class:`Scene` and its sections (:class:`Focus`, :class:`Context`,
  :class:`Sampling`, :class:`SceneCamera`, :class:`Lines`, :class:`TimeCritical`,
  :class:`Adaptive`, :class:`Lighting`, :class:`Style`, :class:`Region`, :class:`Clip`),
  :class:`Camera`,
  :func:`initial_scene`, presets (:func:`preset_names`, :func:`describe_preset`) and styles
  (:func:`style_names`, :func:`describe_style`, :func:`apply_style`);
- rendering: :func:`render_image` / :class:`OffscreenRenderer` (numpy images and layers),
  :func:`add_focus_context` (any PyVista plotter, Jupyter included);
- lines: :func:`extract_lines`, :class:`LineExtractor`;
- image-space NPR filters as VTK algorithms: :class:`CannyFilter`, :class:`SobelFilter`,
  :class:`DifferenceOfGaussiansFilter`, :class:`KuwaharaFilter`, :class:`SaturationFilter`.

Examples
--------
>>> import fcvr_vtk as fc
>>> volume = fc.load(fc.sample_path("ct-abdomen"))
>>> result = fc.render_image(volume, fc.Scene.from_preset("ct-bone"), size=(64, 64))
>>> result.rgba.shape
(64, 64, 4)

The library imports no Qt; the desktop application lives in ``fcvr_app``. The rendering and
line-drawing parts are imported on first use, so ``import fcvr_vtk`` (and ``fcvr --version``)
stays quick.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

from .camera import Camera
from .errors import FcvrError, MemoryBudgetError, SceneError, VolumeLoadError

# Imported eagerly: the function has its module's name, and a lazy attribute would be shadowed
# by the submodule as soon as anything imports ``fcvr_vtk.initial_scene``.
from .initial_scene import initial_scene
from .volume import PatientIdentity, Volume

#: public name -> module that defines it, imported on first access
_LAZY = {
    "load": "fcvr_vtk.io",
    "scan_dicom": "fcvr_vtk.io",
    "DicomScan": "fcvr_vtk.io",
    "SeriesInfo": "fcvr_vtk.io",
    "LoadWarning": "fcvr_vtk.io",
    "as_volume": "fcvr_vtk.volume_input",
    "Scene": "fcvr_vtk.scene",
    "Focus": "fcvr_vtk.scene",
    "Context": "fcvr_vtk.scene",
    "Sampling": "fcvr_vtk.scene",
    "SceneCamera": "fcvr_vtk.scene",
    "Lines": "fcvr_vtk.scene",
    "TimeCritical": "fcvr_vtk.scene",
    "Adaptive": "fcvr_vtk.scene",
    "Lighting": "fcvr_vtk.scene",
    "Style": "fcvr_vtk.scene",
    "Region": "fcvr_vtk.scene",
    "Clip": "fcvr_vtk.scene",
    "preset_names": "fcvr_vtk.presets",
    "describe_preset": "fcvr_vtk.presets",
    "style_names": "fcvr_vtk.styles",
    "describe_style": "fcvr_vtk.styles",
    "apply_style": "fcvr_vtk.styles",
    "sample_path": "fcvr_vtk.samples",
    "render_image": "fcvr_vtk.render",
    "add_focus_context": "fcvr_vtk.render",
    "FocusContextHandle": "fcvr_vtk.render",
    "FocusContextVolume": "fcvr_vtk.render",
    "OffscreenRenderer": "fcvr_vtk.render",
    "RenderResult": "fcvr_vtk.render",
    "ClientSideRenderingWarning": "fcvr_vtk.render",
    "extract_lines": "fcvr_vtk.lines",
    "LineExtractor": "fcvr_vtk.lines",
    "CannyFilter": "fcvr_vtk.npr",
    "SobelFilter": "fcvr_vtk.npr",
    "DifferenceOfGaussiansFilter": "fcvr_vtk.npr",
    "KuwaharaFilter": "fcvr_vtk.npr",
    "SaturationFilter": "fcvr_vtk.npr",
}

__all__ = [
    "__version__",
    "Camera",
    "initial_scene",
    "FcvrError",
    "MemoryBudgetError",
    "PatientIdentity",
    "SceneError",
    "Volume",
    "VolumeLoadError",
    *_LAZY,
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'fcvr_vtk' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)

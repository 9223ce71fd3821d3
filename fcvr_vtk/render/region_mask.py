"""A mask region's signed distance field as a 3-D texture beside the volume's.

:class:`MaskTexture` uploads the :class:`~fcvr_vtk.region.RegionMask` of a
:class:`~fcvr_vtk.render.mapper.FocusContextVolume` (when its scene's region is a mask) laid out
exactly like the volume's own texture — the same strides and the same right-handed twin
(:func:`~fcvr_vtk.render.upload.upload_volume`, :meth:`Volume.right_handed`) — so the shader
samples both at one texture coordinate. The distance is stored in 16 bits over
±:data:`~fcvr_vtk.region.MASK_RANGE_MM` (1/128 mm steps). Like the importance map
(:mod:`fcvr_vtk.render.adaptive`) it is bound from the renderer's ``StartEvent`` to its
``EndEvent`` and its unit reaches the shader as an int uniform turned into a ``sampler3D``.
"""

from __future__ import annotations

import numpy as np

from ..region import MASK_RANGE_MM, RegionMask
from ..volume import Volume
from .mapper import FocusContextVolume
from .upload import upload_volume

__all__ = ["MaskTexture", "mask_texture_layout"]


def mask_texture_layout(mask: RegionMask) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mask's distance field as the GPU holds it (uint16 [k, j, i], the volume texture's
    layout) and the texture-coordinate box (lo, hi) of its inside voxels."""
    v = mask.volume
    field = Volume(mask.sdf, v.spacing, v.origin, v.direction)
    uploaded, _ = upload_volume(field)
    sdf = uploaded.right_handed().array
    coded = (np.clip(sdf / MASK_RANGE_MM, -1.0, 1.0) * 0.5 + 0.5) * 65535.0
    k, j, i = np.nonzero(sdf < 0)
    n = np.array(sdf.shape[::-1], float)
    lo = np.array([i.min(), j.min(), k.min()]) / n
    hi = (np.array([i.max(), j.max(), k.max()]) + 1) / n
    return np.ascontiguousarray(np.rint(coded).astype(np.uint16)), lo, hi


class MaskTexture:
    """The mask region's texture for ``focus_context`` drawn by ``renderer`` in ``window``."""

    def __init__(self, focus_context: FocusContextVolume, window, renderer) -> None:
        from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

        self.focus_context = focus_context
        self.window, self.renderer = window, renderer
        self.texture = vtkTextureObject()
        self.texture.SetContext(window)
        self._uploaded: RegionMask | None = None
        self._bound = False
        self._tags = [
            renderer.AddObserver("StartEvent", self._bind),
            renderer.AddObserver("EndEvent", self._unbind),
        ]

    def _upload(self, mask: RegionMask) -> None:
        from vtkmodules.vtkCommonCore import VTK_UNSIGNED_SHORT
        from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

        data, lo, hi = mask_texture_layout(mask)
        nk, nj, ni = data.shape
        self.window.MakeCurrent()
        self.texture.Create3DFromRaw(ni, nj, nk, 1, VTK_UNSIGNED_SHORT, data)
        for set_filter in (self.texture.SetMinificationFilter, self.texture.SetMagnificationFilter):
            set_filter(vtkTextureObject.Linear)
        for wrap in (self.texture.SetWrapS, self.texture.SetWrapT, self.texture.SetWrapR):
            wrap(vtkTextureObject.ClampToEdge)
        self.focus_context.set_mask_box(tuple(lo), tuple(hi))
        self._uploaded = mask

    def _bind(self, *_) -> None:
        mask = self.focus_context.region_mask
        if mask is None:
            return
        if mask is not self._uploaded:
            self._upload(mask)
        self.texture.Activate()
        self._bound = True
        self.focus_context.set_mask_unit(self.texture.GetTextureUnit())

    def _unbind(self, *_) -> None:
        if self._bound:
            self.texture.Deactivate()
            self._bound = False

    def close(self) -> None:
        for tag in self._tags:
            self.renderer.RemoveObserver(tag)
        self.texture.ReleaseGraphicsResources(self.window)

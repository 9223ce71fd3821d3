"""The uniforms of the focus region and clipping snippets (``region_*.glsl``, ``clip_*.glsl``).

Only the uniforms of the features compiled in are set; the others are removed, so a disabled
region or clip leaves no trace in the shader (:data:`REGION_UNIFORMS` lists them all).
"""

from __future__ import annotations

import numpy as np

from ..region import MASK_RANGE_MM, clip_planes
from ..scene import MAX_CLIP_PLANES, Clip, Region
from .shader_assembly import ShaderFeatures

__all__ = ["MAX_PLANES", "REGION_UNIFORMS", "set_region_uniforms"]

#: the planes the shader holds: the cropping box's six and the clip planes
MAX_PLANES = 6 + MAX_CLIP_PLANES

REGION_UNIFORMS = (
    "fc_clipPlanes", "fc_clipCount", "fc_regionCenter", "fc_regionRadius", "fc_regionHalf",
    "fc_regionFalloff", "fc_regionContext", "fc_regionImportance", "fc_lensCenter",
    "fc_lensRadius", "fc_mask", "fc_maskMin", "fc_maskMax", "fc_maskRange",
)


def set_region_uniforms(
    custom_uniforms,
    features: ShaderFeatures,
    region: Region,
    clip: Clip,
    mask_unit: int = 0,
    mask_box=((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
) -> None:
    """Write the region and clip uniforms of ``features`` into a ``vtkUniforms``; remove the
    rest. ``mask_unit`` is the texture unit of a mask region's distance field, ``mask_box`` the
    texture-coordinate box (lo, hi) of its inside voxels."""
    names = set()
    if features.clip:
        planes = clip_planes(clip)
        packed = np.zeros(4 * MAX_PLANES)
        packed[: planes.size] = planes.ravel()
        custom_uniforms.SetUniform1fv("fc_clipPlanes", len(packed), packed.tolist())
        custom_uniforms.SetUniformi("fc_clipCount", len(planes))
        names |= {"fc_clipPlanes", "fc_clipCount"}
    kind = features.region
    if kind != "none":
        custom_uniforms.SetUniformf("fc_regionFalloff", float(region.falloff))
        custom_uniforms.SetUniformf("fc_regionContext", float(region.context_opacity))
        custom_uniforms.SetUniformi("fc_regionImportance", int(region.importance))
        names |= {"fc_regionFalloff", "fc_regionContext", "fc_regionImportance"}
    if kind in ("sphere", "box"):
        custom_uniforms.SetUniform3f("fc_regionCenter", tuple(region.center))
        names.add("fc_regionCenter")
    if kind == "sphere":
        custom_uniforms.SetUniformf("fc_regionRadius", float(region.radius))
        names.add("fc_regionRadius")
    elif kind == "box":
        custom_uniforms.SetUniform3f("fc_regionHalf", tuple(s / 2 for s in region.size))
        names.add("fc_regionHalf")
    elif kind == "lens":
        custom_uniforms.SetUniform2f("fc_lensCenter", tuple(region.lens_center))
        custom_uniforms.SetUniformf("fc_lensRadius", float(region.lens_radius))
        names |= {"fc_lensCenter", "fc_lensRadius"}
    elif kind == "mask":
        custom_uniforms.SetUniformi("fc_mask", int(mask_unit))
        custom_uniforms.SetUniform3f("fc_maskMin", tuple(mask_box[0]))
        custom_uniforms.SetUniform3f("fc_maskMax", tuple(mask_box[1]))
        custom_uniforms.SetUniformf("fc_maskRange", float(MASK_RANGE_MM))
        names |= {"fc_mask", "fc_maskMin", "fc_maskMax", "fc_maskRange"}
    for name in REGION_UNIFORMS:
        if name not in names:
            custom_uniforms.RemoveUniform(name)

"""VTK's own lighting, the peers of ours in the ``lighting`` benchmark: volumetric shadows
(``SetVolumetricScatteringBlending`` with Shade on) and the screen-space ambient occlusion pass
(``vtkSSAOPass``, which takes volumes since VTK 9.4: what 3D Slicer's "Shadows" view uses)."""

from __future__ import annotations

import numpy as np

from ..render.reference import VTKReference
from ..render.shadow_probes import world_to_eye
from ..scene import Scene
from ..volume import Volume

__all__ = ["vtk_surface_shadows", "vtk_shaded", "vtk_ssao"]


def _scene_light(reference: VTKReference, scene: Scene, volume: Volume) -> None:
    """A VTK scene light where ``scene.lighting`` puts ours (directional or point)."""
    from vtkmodules.vtkRenderingCore import vtkLight

    lighting = scene.lighting
    direction = world_to_eye(scene, volume).T @ np.asarray(lighting.direction, float)
    direction /= np.linalg.norm(direction)
    centre = np.asarray(volume.center, float)
    light = vtkLight()
    light.SetLightTypeToSceneLight()
    if lighting.light == "point":
        light.SetPositional(True)
        light.SetConeAngle(180.0)
        light.SetPosition(*(centre + lighting.distance * direction))
        light.SetFocalPoint(*centre)
    else:
        light.SetPositional(False)
        light.SetPosition(*(centre + direction))
        light.SetFocalPoint(*centre)
    reference.renderer.AutomaticLightCreationOff()
    reference.renderer.RemoveAllLights()
    reference.renderer.AddLight(light)


def vtk_surface_shadows(
    volume: Volume, scene: Scene, size: tuple[int, int], shadows: bool = True
) -> VTKReference:
    """VTK's composite ray caster drawing the focus isosurface as an opaque shaded layer (an
    opacity step at the isovalue, Phong with the focus's coefficients, the focus colour), lit by
    the scene's light; ``shadows`` switches on VTK's volumetric shadows (a shadow ray from every
    sample, over the whole volume: ``GlobalIlluminationReach`` 1, blending 2 = volumetric)."""
    flat = scene.copy()
    iso = scene.focus.iso
    span = max(float(np.ptp(volume.value_range)), 1e-6)
    flat.context.color_points = ((iso, *scene.focus.color), (iso + span, *scene.focus.color))
    flat.context.opacity_points = ((iso - 1e-3 * span, 0.0), (iso, 1.0), (iso + span, 1.0))
    flat.context.gradient_opacity = ()
    ref = VTKReference(volume, flat, size)
    prop = ref.property
    prop.ShadeOn()
    prop.SetAmbient(scene.focus.ambient)
    prop.SetDiffuse(scene.focus.diffuse)
    prop.SetSpecular(scene.focus.specular)
    prop.SetSpecularPower(scene.focus.shininess)
    if shadows:
        ref.mapper.SetVolumetricScatteringBlending(2.0)
        ref.mapper.SetGlobalIlluminationReach(1.0)
    _scene_light(ref, scene, volume)
    return ref


def vtk_shaded(volume: Volume, scene: Scene, size: tuple[int, int]) -> VTKReference:
    """VTK's composite of ``scene``'s context with its per-sample Phong shading (Shade on, a
    headlight): what a per-sample gradient costs, and what vtkSSAOPass needs."""
    ref = VTKReference(volume, scene, size)
    ref.property.ShadeOn()
    return ref


def vtk_ssao(
    volume: Volume, scene: Scene, size: tuple[int, int], scene_mm: float
) -> VTKReference:
    """:func:`vtk_shaded` drawn through a ``vtkSSAOPass`` that occludes with the volume's depth
    (the first sample where the ray's opacity passes the pass's threshold). Radius and bias as
    3D Slicer sets them for a scene ``scene_mm`` across (0.1 and 0.001 of it)."""
    from vtkmodules.vtkRenderingOpenGL2 import vtkRenderStepsPass, vtkSSAOPass, vtkTextureObject

    ref = vtk_shaded(volume, scene, size)
    ref.window.SetMultiSamples(0)
    steps = vtkRenderStepsPass()
    ssao = vtkSSAOPass()
    ssao.SetDelegatePass(steps)
    ssao.SetRadius(0.1 * scene_mm)
    ssao.SetBias(0.001 * scene_mm)
    ssao.SetKernelSize(128)
    ssao.BlurOn()
    # the volume mapper copies the depth texture only in this format (VTK's own SSAO volume test)
    ssao.SetDepthFormat(vtkTextureObject.Fixed32)
    ssao.SetVolumeOpacityThreshold(0.1)
    ref.renderer.SetPass(ssao)
    ref.ssao = ssao  # keep the pass alive with the window
    return ref

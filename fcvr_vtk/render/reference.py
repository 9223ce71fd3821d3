"""VTK's own rendering of a scene, with nothing of ours in the shader: the yardstick for the
plain-composite equality test and the benchmark's cost ratios."""

from __future__ import annotations

import time

import numpy as np

from .. import offscreen
from ..scene import Scene
from ..volume import Volume
from .layers import read_rgba
from .transfer import apply_context
from .view import apply_camera

__all__ = ["VTKReference"]


class VTKReference:
    """A plain ``vtkOpenGLGPUVolumeRayCastMapper`` window for ``scene``'s context and camera.

    ``blend="composite"`` composites the context transfer function; ``blend="isosurface"`` uses
    VTK's iso-surface blend mode at ``scene.focus.iso`` (no refinement, unshaded). ``renderer``,
    ``mapper`` and ``property`` are VTK's objects, for benchmarks that switch on VTK features.
    """

    def __init__(
        self, volume: Volume, scene: Scene, size: tuple[int, int], blend: str = "composite"
    ) -> None:
        from vtkmodules.vtkRenderingCore import vtkRenderer, vtkVolume, vtkVolumeProperty
        from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

        self.window = offscreen.render_window(size)
        self.window.SetAlphaBitPlanes(1)
        self.renderer = renderer = vtkRenderer()
        renderer.SetBackgroundAlpha(0.0)
        self.window.AddRenderer(renderer)
        self.mapper = mapper = vtkOpenGLGPUVolumeRayCastMapper()
        mapper.SetInputData(volume.to_vtk())
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetLockSampleDistanceToInputSpacing(0)
        mapper.SetSampleDistance(scene.sampling.step * min(volume.spacing))
        self.property = prop = vtkVolumeProperty()
        prop.SetInterpolationTypeToLinear()
        apply_context(prop, scene.context)
        if blend == "isosurface":
            mapper.SetBlendModeToIsoSurface()
            prop.GetIsoSurfaceValues().SetValue(0, scene.focus.iso)
        elif blend != "composite":
            raise ValueError(f"blend must be 'composite' or 'isosurface', got {blend!r}")
        actor = vtkVolume()
        actor.SetMapper(mapper)
        actor.SetProperty(prop)
        renderer.AddVolume(actor)
        apply_camera(renderer, volume, scene.camera)

    def render(self) -> np.ndarray:
        """Render once; the colour buffer as uint8 (H, W, 4), premultiplied, top row first."""
        self.window.Render()
        return read_rgba(self.window)

    def frame(self) -> float:
        """Seconds of one render (the first one compiles the shader)."""
        t0 = time.perf_counter()
        self.window.Render()
        return time.perf_counter() - t0

    def time_frames(self, n: int) -> list[float]:
        """Seconds of ``n`` renders after a warm-up (compiling) one."""
        self.frame()
        return [self.frame() for _ in range(n)]

    def close(self) -> None:
        self.window.Finalize()

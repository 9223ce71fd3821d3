"""Helpers for the renderer tests: the analytic sphere scene, viewport size, rotations, the
shader source."""

from __future__ import annotations

import numpy as np

from fcvr_vtk.scene import Scene

SIZE = (96, 96)


def sphere_scene(step: float = 1.0, bisection: int = 10) -> Scene:
    """Focus on the distance field's zero (the sphere), a faint context outside it."""
    scene = Scene()
    scene.focus.iso = 0.0
    scene.focus.bisection = bisection
    scene.sampling.step = step
    scene.context.color_points = ((-30.0, 0.2, 0.4, 1.0), (0.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((-30.0, 0.0), (-8.0, 0.0), (0.0, 0.02))
    return scene


def rotation(axis, degrees: float) -> np.ndarray:
    """The 3x3 rotation by ``degrees`` about ``axis`` (Rodrigues)."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    t = np.radians(degrees)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


def fragment_source(renderer) -> str:
    """The fragment shader source ``renderer`` (an OffscreenRenderer) draws with now."""
    import vtk

    sources: list[str] = []

    @vtk.calldata_type(vtk.VTK_OBJECT)
    def grab(_obj, _event, program) -> None:
        if program is not None:
            sources.append(program.GetFragmentShader().GetSource())

    tag = renderer.focus_context.mapper.AddObserver(vtk.vtkCommand.UpdateShaderEvent, grab)
    renderer.render(layers=False)
    renderer.render(layers=False)  # VTK skips the event on the frame it rebuilds the shader
    renderer.focus_context.mapper.RemoveObserver(tag)
    return sources[-1]

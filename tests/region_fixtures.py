"""Phantoms for the focus region and clipping tests: concentric spheres, a plate over a ball."""

from __future__ import annotations

import numpy as np

from fcvr_vtk import Volume
from fcvr_vtk.scene import Scene

N = 48
#: voxel sizes (mm): anisotropic, so texture and world coordinates differ per axis
SPACING = (1.0, 1.25, 0.8)
INNER_R, SHELL = 8.0, (17.0, 20.0)


def world_grid(n=N, spacing=SPACING, direction=np.eye(3)) -> tuple[np.ndarray, tuple]:
    """World positions [i, j, k, 3] of a grid of ``n``³ voxels centred on the world origin."""
    spacing = np.asarray(spacing, float)
    origin = -np.asarray(direction) @ (spacing * (n - 1) / 2)
    ijk = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1) * spacing
    return origin + ijk @ np.asarray(direction).T, (spacing, origin, np.asarray(direction))


def sphere_in_sphere(shell: bool = True, inner: bool = True) -> Volume:
    """A ball of radius INNER_R inside a spherical shell SHELL (mm), value 100, background 0."""
    world, (spacing, origin, direction) = world_grid()
    r = np.linalg.norm(world, axis=-1)
    values = np.zeros(r.shape, np.float32)
    if inner:
        values[r <= INNER_R] = 100.0
    if shell:
        values[(r >= SHELL[0]) & (r <= SHELL[1])] = 100.0
    return Volume.from_array(values, spacing, origin, direction, order="xyz")


def two_level_scene(context_alpha: float = 0.0) -> Scene:
    """Focus at 50; the context shows value-100 material faintly (``context_alpha`` per mm)."""
    scene = Scene()
    scene.focus.iso = 50.0
    scene.context.color_points = ((0.0, 1.0, 0.5, 0.2), (100.0, 1.0, 0.5, 0.2))
    scene.context.opacity_points = ((0.0, 0.0), (40.0, 0.0), (100.0, context_alpha))
    scene.camera.parallel = True
    return scene

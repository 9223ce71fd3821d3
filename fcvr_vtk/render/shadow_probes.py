"""Analytic shadow scenes and their exact shadows, for the lighting tests and benchmark.

Each scene is a signed-distance-like field (positive inside, the focus at 0) sampled on any grid
(mirrored, oblique, anisotropic) in world coordinates, so the shadow a world point receives can
be computed exactly and compared with the renderer's light-fraction layer
(:attr:`~fcvr_vtk.render.RenderResult.focus_light`) at the same point.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..camera import volume_view
from ..scene import Scene
from ..volume import Volume

__all__ = [
    "grid_volume",
    "world_to_eye",
    "SphereOverSlab",
    "sphere_over_slab",
    "fins_scene",
    "fins_layers",
    "iou",
]


def grid_volume(
    field,
    dims: tuple[int, int, int],
    spacing=(1.0, 1.0, 1.0),
    direction=None,
    centre=(0.0, 0.0, 0.0),
) -> Volume:
    """A float32 volume of ``dims`` (i, j, k) voxels whose box is centred on the world point
    ``centre``, its voxels holding ``field(points)`` of their world positions (n, 3)."""
    d = np.eye(3) if direction is None else np.asarray(direction, float)
    spacing = np.asarray(spacing, float)
    half = (np.asarray(dims) - 1) * spacing / 2.0
    origin = np.asarray(centre, float) - d @ half
    k, j, i = np.indices(dims[::-1], dtype=np.float64)
    ijk = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1) * spacing
    world = origin + ijk @ d.T
    values = field(world).reshape(dims[::-1]).astype(np.float32)
    return Volume(values, spacing=tuple(spacing), origin=tuple(origin), direction=d)


def world_to_eye(scene: Scene, volume: Volume) -> np.ndarray:
    """The rotation (3, 3) from world vectors to the eye coordinates of ``scene``'s camera
    (x right, y up, z towards the viewer), the frame of ``scene.lighting.direction``."""
    g = volume_view(scene.camera, volume)
    forward = g.direction
    up = g.view_up - (g.view_up @ forward) * forward
    up /= np.linalg.norm(up)
    return np.stack([np.cross(forward, up), up, -forward])


def _focus_scene() -> Scene:
    """The focus at 0 seen from above (parallel), an invisible context, shadows on."""
    scene = Scene()
    scene.focus.iso = 0.0
    scene.context.opacity_points = ((-1000.0, 0.0), (1000.0, 0.0))
    scene.camera.elevation = 90.0
    scene.camera.parallel = True
    scene.sampling.step = 0.5
    scene.lighting.shadows = True
    return scene


@dataclasses.dataclass
class SphereOverSlab:
    """A sphere floating above a horizontal slab (world z up), lit from above at an angle."""

    volume: Volume
    scene: Scene
    centre: np.ndarray
    radius: float
    slab_top: float

    def point_light(self, position: np.ndarray) -> None:
        """Make the scene's light a point light at the world ``position``."""
        offset = np.asarray(position, float) - self.volume.center
        lighting = self.scene.lighting
        lighting.light = "point"
        lighting.direction = tuple(world_to_eye(self.scene, self.volume) @ offset)
        lighting.distance = float(np.linalg.norm(offset))

    def directional_light(self, towards_light_world: np.ndarray) -> None:
        """Make the scene's light directional, shining from the world direction given."""
        self.scene.lighting.light = "directional"
        self.scene.lighting.direction = tuple(
            world_to_eye(self.scene, self.volume) @ np.asarray(towards_light_world, float)
        )

    def slab_points(self, points: np.ndarray) -> np.ndarray:
        """Which rendered focus points (H, W, 3; NaN off the focus) lie on the slab's top."""
        with np.errstate(invalid="ignore"):
            return np.abs(points[..., 2] - self.slab_top) < 0.25

    def analytic_shadow(self, points: np.ndarray) -> np.ndarray:
        """Whether the segment (or ray) from each world point (..., 3) to the scene's light
        meets the sphere."""
        lighting = self.scene.lighting
        eye_to_world = world_to_eye(self.scene, self.volume).T
        direction = eye_to_world @ np.asarray(lighting.direction, float)
        direction /= np.linalg.norm(direction)
        p = np.asarray(points, float)
        if lighting.light == "point":
            to_light = self.volume.center + lighting.distance * direction - p
            reach = np.linalg.norm(to_light, axis=-1)
            u = to_light / np.maximum(reach, 1e-12)[..., None]
        else:
            reach = np.full(p.shape[:-1], np.inf)
            u = np.broadcast_to(direction, p.shape)
        oc = p - self.centre
        b = np.sum(u * oc, axis=-1)
        disc = b * b - (np.sum(oc * oc, axis=-1) - self.radius**2)
        with np.errstate(invalid="ignore"):
            far = -b + np.sqrt(np.maximum(disc, 0.0))
            near = -b - np.sqrt(np.maximum(disc, 0.0))
            return (disc > 0) & (far > 0) & (near < reach)


def sphere_over_slab(
    spacing=(1.0, 1.0, 1.0), direction=None, dims=(80, 64, 48)
) -> SphereOverSlab:
    """A radius-8 sphere 14 mm above a slab, a directional light 45° off vertical from +x."""
    centre = np.array([10.0, 0.0, 8.0])
    radius, slab_top = 8.0, -6.0

    def field(p: np.ndarray) -> np.ndarray:
        return np.maximum(radius - np.linalg.norm(p - centre, axis=1), slab_top - p[:, 2])

    volume = grid_volume(field, dims, spacing, direction)
    out = SphereOverSlab(volume, _focus_scene(), centre, radius, slab_top)
    out.directional_light(np.array([1.0, 0.0, 1.0]) / np.sqrt(2.0))
    return out


#: the fins' x positions (mm) and the slab regions (x ranges) behind 1, 2 and 3 of them
_FINS = (0.0, 10.0, 20.0)
_FIN_REGIONS = {1: (11.5, 18.5), 2: (1.5, 8.5), 3: (-18.0, -1.5)}


def fins_scene() -> tuple[Volume, Scene]:
    """Three thin tall fins standing on a slab, a light 45° from +x: slab points behind 1, 2 or
    3 fins (:func:`fins_layers`) see the light through that many occluding layers."""
    slab_top, height, half_thickness = -16.0, 40.0, 1.0

    def field(p: np.ndarray) -> np.ndarray:
        f = slab_top - p[:, 2]
        for x in _FINS:
            fin = np.minimum(half_thickness - np.abs(p[:, 0] - x), slab_top + height - p[:, 2])
            f = np.maximum(f, fin)
        return f

    volume = grid_volume(field, (80, 40, 48))
    scene = _focus_scene()
    scene.lighting.direction = tuple(
        world_to_eye(scene, volume) @ (np.array([1.0, 0.0, 1.0]) / np.sqrt(2.0))
    )
    scene.lighting.shadow_step = 0.5
    return volume, scene


def fins_layers(points: np.ndarray) -> dict[int, np.ndarray]:
    """For :func:`fins_scene`: masks of the slab points behind 1, 2 and 3 fins."""
    with np.errstate(invalid="ignore"):
        on_slab = np.abs(points[..., 2] + 16.0) < 0.25
        x = points[..., 0]
        return {k: on_slab & (x > lo) & (x < hi) for k, (lo, hi) in _FIN_REGIONS.items()}


def iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two boolean masks (1 when both are empty)."""
    union = np.logical_or(a, b).sum()
    return 1.0 if union == 0 else float(np.logical_and(a, b).sum() / union)

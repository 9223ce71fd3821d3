"""One asymmetric world-space phantom stored on many grids: the 48 signed axis permutations of a
strongly non-cubic, anisotropic reference grid and a few oblique ones (one of them mirrored).

A signed permutation samples exactly the reference's voxel positions, in another index order
(spacing and sizes go with the axes), so its box is the reference's. An oblique grid is a box
turned by its direction, just holding the phantom; its reference is the identity grid on the
turned box's axis-aligned world bounds, which the renderer frames the view on, so that one scene
camera shows the same thing on both.
"""

from __future__ import annotations

import itertools

import numpy as np

from fcvr_vtk import Volume

#: the reference voxel size (mm) along x, y, z: strongly anisotropic
SPACING = np.array([0.8, 1.0, 1.25])
CENTER = np.array([5.0, -7.0, 3.0])
#: a tripod of spheres of different radii on legs of different lengths: chiral, so that no
#: rotation or mirror maps it onto itself ((offset from CENTER, radius) in mm)
SPHERES = (
    (np.array([-3.0, -2.5, -2.5]), 5.0),
    (np.array([9.0, -2.5, -2.5]), 4.0),
    (np.array([-3.0, 8.5, -2.5]), 3.0),
    (np.array([-3.0, -2.5, 8.0]), 2.5),
)
#: the field is clipped to ±CLIP mm; every box keeps MARGIN mm between the surface and its faces
CLIP, MARGIN = 6.0, 4.0


def phantom(world: np.ndarray) -> np.ndarray:
    """The signed distance (mm, positive inside) to the union of :data:`SPHERES`, clipped."""
    rel = np.asarray(world, float) - CENTER
    inside = [r - np.linalg.norm(rel - c, axis=-1) for c, r in SPHERES]
    return np.clip(np.max(inside, axis=0), -CLIP, CLIP).astype(np.float32)


def signed_permutations() -> list[np.ndarray]:
    """The 48 direction matrices whose columns are ± the world axes (24 of them mirrored)."""
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            d = np.zeros((3, 3))
            d[list(perm), range(3)] = signs
            out.append(d)
    return out


def _rotation(axis, degrees: float) -> np.ndarray:
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    t = np.radians(degrees)
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


#: oblique grids: a gantry-like tilt, a rotation about a diagonal, and a mirrored oblique one
OBLIQUE = {
    "tilt 20 about x": _rotation([1, 0, 0], 20),
    "25 about (1, 1, 0)": _rotation([1, 1, 0], 25),
    "mirrored, 15 about (1, -2, 3)": _rotation([1, -2, 3], 15) @ np.diag([1.0, -1.0, 1.0]),
}


def _volume(direction: np.ndarray, half: np.ndarray, spacing: np.ndarray) -> Volume:
    """The phantom on the grid along ``direction`` centred on :data:`CENTER`, with voxels of
    about ``spacing`` and at least ``half`` mm from the centre to each face."""
    dims = np.ceil(2 * half / spacing - 1e-6).astype(int) + 1
    spacing = 2 * half / (dims - 1)
    origin = CENTER - direction @ (spacing * (dims - 1) / 2)
    grid = Volume(np.zeros((1, 1, 1), np.float32), spacing, origin, direction)
    ijk = np.stack(np.meshgrid(*map(np.arange, dims), indexing="ij"), -1)
    values = phantom(grid.index_to_world(ijk))  # [i, j, k]
    return Volume.from_array(values, spacing, origin, direction, order="xyz")


def _half_extents(direction: np.ndarray) -> np.ndarray:
    """Half the size of the smallest box along ``direction`` holding the phantom with the margin,
    in whole reference voxels."""
    reach = np.max([np.abs(direction.T @ c) + r for c, r in SPHERES], axis=0) + MARGIN
    return np.ceil(2 * reach / SPACING) * SPACING / 2


def reference() -> Volume:
    """The phantom on the identity grid."""
    return _volume(np.eye(3), _half_extents(np.eye(3)), SPACING)


def signed_permutation_grid(direction: np.ndarray) -> Volume:
    """The reference's voxels in the index order of the signed permutation ``direction``."""
    world_axis = np.abs(direction).argmax(axis=0)  # the world axis of each index axis
    return _volume(direction, _half_extents(np.eye(3))[world_axis], SPACING[world_axis])


def oblique_grids(direction: np.ndarray) -> tuple[Volume, Volume]:
    """The phantom on the turned box along ``direction`` and on its identity-grid reference."""
    half = _half_extents(direction)
    turned = _volume(direction, half, SPACING)
    return turned, _volume(np.eye(3), np.abs(direction) @ half, SPACING)

"""What goes to the GPU: the volume's image (non-finite voxels replaced, fitted to the GPU's 3-D
texture size) and its memory cost.

NaN and infinite voxels would poison the trilinear samples, the gradient and the compositing
(a NaN sample turns a whole ray NaN, which the framebuffer shows as black). The uploaded copy
replaces them by :attr:`Volume.nonfinite_fill` (:meth:`Volume.to_vtk` does it), a value just
below the finite range, so they read as "nothing here": below any isovalue inside the data range
and, with the usual transfer functions that start transparent, invisible.

A 3-D texture has at most ``GL_MAX_3D_TEXTURE_SIZE`` texels along each axis (2048 on llvmpipe and
many GPUs, the least OpenGL 4.5 allows); VTK's mapper then draws nothing at all. A whole-body CT
at 0.5 mm easily has more slices than that, so along such an axis the GPU copy takes every k-th
sample (k the smallest factor that fits), with a warning: the samples it keeps are exact (no
blurring) and the geometry stays true (spacing × k). Line extraction and every measurement keep
using the full-resolution :class:`~fcvr_vtk.volume.Volume`, which is not changed.

A mirrored grid (determinant −1) goes up as its right-handed twin (:meth:`Volume.to_vtk` hands
VTK :meth:`Volume.right_handed`): VTK's ray caster culls the wrong faces of a left-handed box and
draws almost nothing. Volumes that need none of this are shared with VTK without a copy.
"""

from __future__ import annotations

import math

import numpy as np

from ..offscreen import gl_capabilities
from ..volume import Volume

__all__ = ["upload_image", "upload_volume", "texture_bytes", "max_3d_texture_size", "TABLE_BYTES"]

#: colour (RGB float) and opacity (float) lookup tables of 1024 entries each, as VTK uploads them
TABLE_BYTES = 1024 * (3 + 1) * 4


def max_3d_texture_size() -> int:
    """``GL_MAX_3D_TEXTURE_SIZE`` of this machine's OpenGL."""
    return gl_capabilities().max_3d_texture_size


def _strides(volume: Volume, limit: int) -> tuple[int, int, int]:
    """The smallest sample stride along i, j, k that fits ``limit`` texels."""
    return tuple(max(1, math.ceil((n - 1) / (limit - 1))) for n in volume.dimensions)


def upload_volume(volume: Volume, limit: int | None = None) -> tuple[Volume, list[str]]:
    """The volume as it goes to the GPU and the warnings that says (see the module docstring)."""
    limit = max_3d_texture_size() if limit is None else limit
    warnings = []
    nonfinite = volume.nonfinite_count
    strides = _strides(volume, limit)
    if strides != (1, 1, 1):
        si, sj, sk = strides
        axes = ", ".join(
            f"one sample in {s} of the {n} along {a} ({sp * s:g} mm apart)"
            for a, s, n, sp in zip("ijk", strides, volume.dimensions, volume.spacing)
            if s > 1
        )
        warnings.append(
            f"the volume is larger than the GPU's 3-D texture limit ({limit} per axis): "
            f"rendering {axes}; lines and measurements use the full data"
        )
        volume = Volume(
            np.ascontiguousarray(volume.array[::sk, ::sj, ::si]),
            spacing=np.multiply(volume.spacing, strides),
            origin=volume.origin,
            direction=volume.direction,
            modality=volume.modality,
        )
    if nonfinite:
        warnings.append(
            f"{nonfinite} non-finite (NaN/inf) voxel(s) are drawn as empty: the GPU copy holds "
            f"{volume.nonfinite_fill:g} there"
        )
    return volume, warnings


def upload_image(volume: Volume, limit: int | None = None):
    """``(vtkImageData, warnings)`` for the mapper (see the module docstring)."""
    uploaded, warnings = upload_volume(volume, limit)
    return uploaded.to_vtk(), warnings


def texture_bytes(volume: Volume, limit: int | None = None) -> int:
    """GPU memory for one volume: its 3-D texture (one channel at the voxel type's size, 32-bit
    integers as 32-bit floats) plus the two transfer-function tables. No gradient, normal or
    other derived volume is uploaded."""
    limit = max_3d_texture_size() if limit is None else limit
    itemsize = 4 if volume.dtype.itemsize >= 4 else volume.dtype.itemsize
    counts = [len(range(0, n, s)) for n, s in zip(volume.dimensions, _strides(volume, limit))]
    return math.prod(counts) * itemsize + TABLE_BYTES

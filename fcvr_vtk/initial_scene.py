"""The scene a scan opens with: a preset chosen by what the scan is, fitted to its values.

Order of choice: the preset the user names; the embedded sample's own preset; by modality (CT →
``ct-bone``, MR → ``mr-head``); a scan of unknown modality (NIfTI, MetaImage and NRRD carry none)
whose values hold air at −1000 is a CT in Hounsfield units (``ct-bone``); other 8-bit data gets
``engine``, a generic preset for unitless 8-bit scans; wider data (float, 16-bit) of unknown
modality is taken for an MR (``mr-head``, fitted as below).

CT presets are in Hounsfield units. Air tells how a CT's values are stored: at ≈ −1000 they are
HU and the preset is used as it is; a DICOM CT without negative values that holds air at ≈ 24 and
soft tissue at ≈ 1064 was stored as HU + 1024 without a rescale intercept (as the classic
"headsq" head is), and every data-unit value of a CT preset is shifted by 1024 (a crop of soft
tissue in HU, with nothing at 1064, is not). A value is held when :data:`TISSUE_SHARE` of the
voxels lie within :data:`HU_TOLERANCE` of it. Other presets are written for one
scanner's intensity scale (MR has no absolute unit), so when the scan's robust value range
(1st–99.5th percentile) does not fit the preset — its isovalue falls outside that range, the
range is more than :data:`SCALE_TOLERANCE` times wider or narrower than the preset's own span, or
its low end (the background) lies where the preset's context is no longer fully transparent —
every data-unit value in the preset (isovalue, transfer-function points) is mapped linearly from
the preset's span onto the scan's range. The span is the range of values the preset declares it
was written for (the generic ``engine``: 0–255), else the extent of its isovalue and points.
A label map or mask (integers from 0 with at most :data:`LABEL_VALUES` distinct values) has its
focus at 0.5 instead: the surface around everything labelled, where a fitted isovalue would
show the highest label only.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence

import numpy as np

from .presets import value_span
from .samples import sample_preset
from .scene import Scene
from .volume import Volume
from .volume_input import VolumeLike, as_volume

__all__ = ["initial_scene", "choose_preset", "in_hounsfield_units"]

_BY_MODALITY = {"CT": "ct-bone", "MR": "mr-head"}
_GENERIC = "engine"
SCALE_TOLERANCE = 4.0
AIR_HU = -1000.0
SOFT_TISSUE_HU = 40.0
#: a tissue is present when this share of the voxels lies within ``HU_TOLERANCE`` of its value
TISSUE_SHARE = 0.01
HU_TOLERANCE = 100.0
#: what unsigned CT storage adds to HU when no rescale intercept is recorded
UNSIGNED_HU_OFFSET = 1024.0
#: integer data from 0 with at most this many distinct values is a label map or mask (8-bit
#: scans use nearly all 256)
LABEL_VALUES = 64


def choose_preset(volume: Volume, preset: str | None = None, sample: str | None = None) -> str:
    if preset:
        return preset
    if sample:
        return sample_preset(sample)
    modality = volume.modality.upper()
    if modality:
        return _BY_MODALITY.get(modality, _GENERIC)
    if in_hounsfield_units(volume):
        return _BY_MODALITY["CT"]
    # no modality and not HU: 8-bit data is the classic unitless kind; anything wider (float,
    # 16-bit) is most often an MR exported to NIfTI/NRRD, whose preset is then fitted
    return _GENERIC if volume.dtype.itemsize == 1 else _BY_MODALITY["MR"]


def in_hounsfield_units(volume: Volume) -> bool:
    """Whether ``volume``'s values are HU: a CT (by its modality) not stored as HU + 1024, or a
    scan of unknown modality that holds air at −1000 (see the module docstring)."""
    modality = volume.modality.upper()
    if modality == "CT":
        return hu_offset(volume) == 0
    return not modality and _holds(_values(volume), AIR_HU)


def _values(volume: Volume) -> np.ndarray:
    """The finite voxels, strided down to about two million (plenty for shares and percentiles)."""
    a = volume.array
    sample = a.reshape(-1)[:: max(1, a.size // 2_000_000)]
    return sample[np.isfinite(sample)] if sample.dtype.kind == "f" else sample


def _holds(values: np.ndarray, value: float) -> bool:
    """Whether :data:`TISSUE_SHARE` of ``values`` lie within :data:`HU_TOLERANCE` of ``value``."""
    if values.size == 0:
        return False
    near = np.abs(values.astype(np.float64) - value) <= HU_TOLERANCE
    return np.count_nonzero(near) >= TISSUE_SHARE * values.size


def hu_offset(volume: Volume) -> float:
    """What ``volume``'s values add to HU: :data:`UNSIGNED_HU_OFFSET` for a CT (by its DICOM
    modality: unitless data such as 8-bit scans have "air" near 24 too) without negative values
    that holds both air and soft tissue there, else 0 (see the module docstring)."""
    if volume.modality.upper() != "CT" or volume.value_range[0] < 0:
        return 0.0
    values = _values(volume)
    shifted = [hu + UNSIGNED_HU_OFFSET for hu in (AIR_HU, SOFT_TISSUE_HU)]
    return UNSIGNED_HU_OFFSET if all(_holds(values, v) for v in shifted) else 0.0


def _is_label_map(volume: Volume) -> bool:
    if volume.dtype.kind not in "iu" or volume.value_range[0] != 0:
        return False
    return np.unique(_values(volume)).size <= LABEL_VALUES


def _robust_range(volume: Volume) -> tuple[float, float]:
    sample = _values(volume)
    if sample.size == 0:
        return volume.value_range
    lo, hi = np.percentile(sample, [1.0, 99.5])
    return (float(lo), float(hi)) if hi > lo else volume.value_range


def _span(scene: Scene, name: str) -> tuple[float, float]:
    declared = value_span(name)
    if declared is not None:
        return declared
    ctx = scene.context
    values = [scene.focus.iso] + [p[0] for p in ctx.color_points] + [p[0] for p in ctx.opacity_points]
    return min(values), max(values)


def _clear_up_to(scene: Scene) -> float:
    """The value up to which the context is fully transparent (the last of its leading
    zero-opacity points); infinite when it starts out visible, as nothing needs hiding then."""
    points = sorted(scene.context.opacity_points)
    clear = [p[0] for p in itertools.takewhile(lambda p: p[1] == 0, points)]
    return clear[-1] if clear else math.inf


def _fits(scene: Scene, span: tuple[float, float], target: tuple[float, float]) -> bool:
    ratio = (target[1] - target[0]) / max(span[1] - span[0], 1e-12)
    inside = target[0] <= scene.focus.iso <= target[1]
    hidden = target[0] <= _clear_up_to(scene)
    return inside and hidden and 1 / SCALE_TOLERANCE <= ratio <= SCALE_TOLERANCE


def _fit(scene: Scene, span: tuple[float, float], target: tuple[float, float]) -> None:
    """Map every data-unit value of ``scene`` from ``span`` onto ``target``."""
    lo, hi = span
    if hi > lo:
        scale = (target[1] - target[0]) / (hi - lo)
        _map_values(scene, lambda v: target[0] + (v - lo) * scale)


def _map_values(scene: Scene, m: Callable[[float], float]) -> None:
    """Replace every data-unit value ``v`` of ``scene`` (isovalue, transfer-function points) by
    ``m(v)``."""
    ctx = scene.context
    scene.update(
        {
            "focus": {"iso": m(scene.focus.iso)},
            "context": {
                "color_points": [(m(p[0]), *p[1:]) for p in ctx.color_points],
                "opacity_points": [(m(p[0]), *p[1:]) for p in ctx.opacity_points],
            },
        }
    )


def initial_scene(
    volume: VolumeLike,
    preset: str | None = None,
    sample: str | None = None,
    *,
    spacing: Sequence[float] | None = None,
) -> Scene:
    """The scene to open ``volume`` with (see the module docstring for the rules).

    Parameters
    ----------
    volume : Volume, pyvista.ImageData or numpy.ndarray
        The scan (see :func:`fcvr_vtk.as_volume`); its modality and value range choose and fit
        the preset.
    preset : str, optional
        A preset name (:func:`fcvr_vtk.preset_names`) to start from instead of the chosen one.
    sample : str, optional
        The embedded sample ``volume`` came from: its own preset.
    spacing : sequence of 3 floats, optional
        Voxel size in mm when ``volume`` is a numpy array.

    Examples
    --------
    >>> import fcvr_vtk as fc
    >>> volume = fc.load(fc.sample_path("ct-abdomen"))
    >>> scene = fc.initial_scene(volume)
    >>> scene.focus.iso > 100                 # bone, in HU
    True
    """
    volume = as_volume(volume, spacing)
    name = choose_preset(volume, preset, sample)
    scene = Scene.from_preset(name)
    if name.startswith("ct-"):
        offset = hu_offset(volume)
        if offset:
            _map_values(scene, lambda v: v + offset)
    else:
        span, target = _span(scene, name), _robust_range(volume)
        if not _fits(scene, span, target):
            _fit(scene, span, target)
        if _is_label_map(volume):
            scene.focus.iso = 0.5
    return scene

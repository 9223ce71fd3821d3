"""The geometry and rescale tags of a DICOM series, checked slice by slice: a missing or invalid
value is never replaced silently. GDCM puts 1 mm in place of a missing, zero or unparsable
PixelSpacing, the identity for a missing or broken ImageOrientationPatient, flips the axes for a
negative spacing and ignores a zero or NaN RescaleSlope, all without a word. Here each tag either
has a documented fallback with a warning naming it, or the series is refused
(``docs/loading.md``, "Geometry and rescale tags").
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np

from ..errors import VolumeLoadError
from .dicom_header import tag_numbers

__all__ = [
    "TAGS", "in_plane_spacing", "image_axes", "slice_positions", "fallback_slice_spacing", "check_rescale",
    "rescale_varies",
]

PIXEL_SPACING = "0028|0030"
ORIENTATION = "0020|0037"
POSITION = "0020|0032"
SLOPE = "0028|1053"
INTERCEPT = "0028|1052"
SPACING_BETWEEN_SLICES = "0018|0088"
SLICE_THICKNESS = "0018|0050"

#: every tag read here, as SimpleITK names it -> as DICOM writes it, with its keyword
TAGS = {
    PIXEL_SPACING: "PixelSpacing (0028,0030)",
    ORIENTATION: "ImageOrientationPatient (0020,0037)",
    POSITION: "ImagePositionPatient (0020,0032)",
    SLOPE: "RescaleSlope (0028,1053)",
    INTERCEPT: "RescaleIntercept (0028,1052)",
    SPACING_BETWEEN_SLICES: "SpacingBetweenSlices (0018,0088)",
    SLICE_THICKNESS: "SliceThickness (0018,0050)",
}

#: ImageOrientationPatient's cosines must be unit vectors and perpendicular within this much
#: (scanners round them to about 6 digits; anything worse is not an orientation)
ORIENTATION_TOLERANCE = 1e-3

#: modalities whose values mean nothing without their rescale (CT: HU; PET: activity)
RESCALED_MODALITIES = frozenset({"CT", "PT"})

#: per-slice tag texts: None where a slice does not have the tag
Texts = list[str | None]


def _numbers(text: str | None) -> tuple[float, ...] | None:
    return None if text is None else tag_numbers(text)


def _quoted(text: str | None) -> str:
    return f"'{text.strip()[:40]}'" if text is not None else "missing"


def _positive(values: tuple[float, ...] | None, count: int) -> bool:
    return values is not None and len(values) == count and all(math.isfinite(v) and v > 0 for v in values)


def in_plane_spacing(texts: Texts, messages: list[str]) -> tuple[float, float]:
    """(column spacing, row spacing) in mm, i.e. along i and j, from PixelSpacing (which lists
    the row spacing first). Missing or invalid (not two positive numbers): 1 x 1 mm, with a
    warning; one positive number: used for both, with a warning. Slices that disagree: the first
    slice's, with a warning."""
    name = TAGS[PIXEL_SPACING]
    first = texts[0]
    values = _numbers(first)
    if _positive(values, 2):
        others = {t.strip() for t in texts if t is not None and _numbers(t) != values}
        if others:
            messages.append(
                f"{name} differs between slices ({_quoted(first)} and {len(others)} other value(s), "
                f"e.g. {_quoted(sorted(others)[0])}): the first slice's is used"
            )
        return values[1], values[0]
    if _positive(values, 1):
        messages.append(f"{name} has one value ({values[0]:g}), not two: taken for rows and columns")
        return values[0], values[0]
    state = "missing" if first is None else f"invalid ({_quoted(first)}: not two positive numbers)"
    messages.append(f"{name} is {state}: the pixels are taken as 1 x 1 mm, so sizes and distances are not in mm")
    return 1.0, 1.0


def image_axes(texts: Texts, where: Path, messages: list[str]) -> np.ndarray:
    """The row and column directions (3x2, orthonormal) from ImageOrientationPatient.

    Missing on every slice: the patient axes (rows along x = left, columns along y = posterior),
    with a warning. Present but not two perpendicular unit vectors: refused. Missing on some
    slices or different between slices: the first slice's, with a warning.
    """
    name = TAGS[ORIENTATION]
    given = [t for t in texts if t is not None]
    if not given:
        messages.append(
            f"{name} is missing: the image rows are taken along the patient's x axis (to the "
            "left) and the columns along y (to the back), so the orientation may be wrong"
        )
        return np.eye(3)[:, :2]
    values = _numbers(given[0])
    axes = np.asarray(values if values is not None and len(values) == 6 else [np.nan] * 6).reshape(2, 3).T
    gram = axes.T @ axes
    if not np.all(np.isfinite(axes)) or np.abs(gram - np.eye(2)).max() > ORIENTATION_TOLERANCE:
        raise VolumeLoadError(
            where,
            f"{name} is invalid ({_quoted(given[0])}): not two perpendicular unit vectors, so "
            "the slices cannot be placed in the patient",
        )
    row = axes[:, 0] / np.linalg.norm(axes[:, 0])
    col = axes[:, 1] - (axes[:, 1] @ row) * row
    axes = np.column_stack([row, col / np.linalg.norm(col)])
    missing = len(texts) - len(given)
    differ = sum(
        1 for t in given
        if (v := _numbers(t)) is None or len(v) != 6 or not np.allclose(v, values, rtol=0, atol=ORIENTATION_TOLERANCE)
    )
    if missing or differ:
        what = ", ".join(
            part for part in (f"missing on {missing}" if missing else "", f"different on {differ}" if differ else "")
            if part
        )
        messages.append(f"{name} is {what} of {len(texts)} slices: the first slice's is used for all")
    return axes


def slice_positions(texts: Texts) -> np.ndarray:
    """(n, 3) ImagePositionPatient per slice; a row of NaN where it is missing or not three
    finite numbers."""
    out = np.full((len(texts), 3), np.nan)
    for k, text in enumerate(texts):
        values = _numbers(text)
        if values is not None and len(values) == 3 and all(math.isfinite(v) for v in values):
            out[k] = values
    return out


def fallback_slice_spacing(texts: dict[str, Texts]) -> tuple[float, str]:
    """The slice spacing when the slice positions cannot give it, and where it comes from:
    SpacingBetweenSlices, else SliceThickness (of the first slice), else 1 mm."""
    for tag in (SPACING_BETWEEN_SLICES, SLICE_THICKNESS):
        values = _numbers(texts[tag][0])
        if _positive(values, 1):
            return values[0], f"from {TAGS[tag]}"
    return 1.0, f"a guess: neither {TAGS[SPACING_BETWEEN_SLICES]} nor {TAGS[SLICE_THICKNESS]} is usable"


def check_rescale(texts: dict[str, Texts], modality: str, where: Path, messages: list[str]) -> None:
    """Refuse a RescaleSlope/RescaleIntercept that is present but not a finite number (or a
    slope of 0), or present on some slices and missing on others (GDCM then mixes stored and
    rescaled values); warn when a CT or PET series has none (its values are taken as stored)."""
    for tag in (SLOPE, INTERCEPT):
        name = TAGS[tag]
        values = texts[tag]
        bad = [t for t in values if t is not None and not _rescale_value(t, tag)]
        if bad:
            raise VolumeLoadError(
                where,
                f"{name} is invalid ({_quoted(bad[0])}) on {len(bad)} of {len(values)} slice(s): "
                "the stored values cannot be converted to physical units",
            )
        missing = sum(t is None for t in values)
        if 0 < missing < len(values):
            common = Counter(t.strip() for t in values if t is not None).most_common(1)[0][0]
            raise VolumeLoadError(
                where,
                f"{name} is missing on {missing} of {len(values)} slices while the others have "
                f"{common}: their values would not agree",
            )
    if modality in RESCALED_MODALITIES:
        absent = [TAGS[tag] for tag in (SLOPE, INTERCEPT) if texts[tag][0] is None]
        if absent:
            unit = "HU" if modality == "CT" else "physical units"
            messages.append(
                f"{' and '.join(absent)} missing on a {modality} series: taken as "
                f"{'slope 1' if TAGS[SLOPE] in absent else ''}{' and ' if len(absent) == 2 else ''}"
                f"{'intercept 0' if TAGS[INTERCEPT] in absent else ''}, so the values may not be {unit}"
            )


def rescale_varies(texts: dict[str, Texts]) -> bool:
    """Whether the slices have different RescaleSlope/RescaleIntercept: GDCM picks the output
    type from the first slice, so an integer one would truncate the others' fractional values."""
    return len({(_numbers(s), _numbers(i)) for s, i in zip(texts[SLOPE], texts[INTERCEPT])}) > 1


def _rescale_value(text: str, tag: str) -> bool:
    values = tag_numbers(text)
    if values is None or not math.isfinite(values[0]):
        return False
    return values[0] != 0 or tag == INTERCEPT

"""Premultiplied RGBA layers for the image-space styles: line layers and compositing.

Conventions as in :mod:`fcvr_vtk.render.layers`: uint8 (H, W, 4), colour premultiplied by alpha.
"""

from __future__ import annotations

import numpy as np

__all__ = ["line_layer", "over", "under_front"]


def line_layer(
    edges: np.ndarray, color: tuple[float, float, float], coverage: np.ndarray | None = None
) -> np.ndarray:
    """An RGBA line layer: ``color`` where ``edges`` (bool (H, W)), transparent elsewhere.

    ``coverage`` (uint8 (H, W), e.g. the focus layer's alpha) limits the lines to where the
    source layer was drawn, as the thesis's shaders do (their line alpha is the centre pixel's).
    """
    alpha = np.where(edges, np.uint8(255), np.uint8(0))
    if coverage is not None:
        alpha = np.minimum(alpha, coverage)
    out = np.empty(edges.shape + (4,), np.uint8)
    a = alpha.astype(np.float32) / 255.0
    for k in range(3):
        out[..., k] = np.rint(a * (255.0 * float(color[k]))).astype(np.uint8)
    out[..., 3] = alpha
    return out


def _blend(top: np.ndarray, bottom: np.ndarray) -> np.ndarray:
    t = top.astype(np.float32)
    b = bottom.astype(np.float32)
    return t + (1.0 - t[..., 3:4] / 255.0) * b


def over(top: np.ndarray, bottom: np.ndarray) -> np.ndarray:
    """``top`` composited over ``bottom`` (the Porter–Duff *over* of premultiplied layers)."""
    return np.clip(np.rint(_blend(top, bottom)), 0, 255).astype(np.uint8)


def under_front(lines: np.ndarray, final: np.ndarray, front: np.ndarray) -> np.ndarray:
    """``lines`` slid under ``front``, the part of ``final`` in front of the focus.

    ``final = front + (1 − α_front) · behind`` (premultiplied), so the lines drawn over
    ``behind`` and then covered by ``front`` give
    ``front + (1 − α_front) · lines + (1 − α_lines) · (final − front)``: the order
    focus → lines → context, where the context hides the lines (thesis Fig 3.13, left).
    """
    f = front.astype(np.float32)
    l_ = lines.astype(np.float32)
    g = final.astype(np.float32)
    out = f + (1.0 - f[..., 3:4] / 255.0) * l_ + (1.0 - l_[..., 3:4] / 255.0) * (g - f)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)

"""Premultiplied RGBA layers for the image-space styles: line layers and compositing.

Conventions as in :mod:`fcvr_vtk.render.layers`: uint8 (H, W, 4), colour premultiplied by alpha.
"""

from __future__ import annotations

import numpy as np

from ..jit import parallel_kernel, prange

__all__ = ["line_layer", "over", "under_front", "composite_lines"]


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


def composite_lines(
    image: np.ndarray,
    edges: np.ndarray,
    mask: np.ndarray,
    color: tuple[float, float, float],
    front: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """The line layer of ``edges & mask`` in ``color`` composited with ``image``:
    ``over(line_layer(edges & mask, color), image)``, or with ``front`` (the context in front
    of the focus) ``under_front(line_layer(...), image, front)`` — the same bytes, without the
    layer and the float temporaries (uint8 (H, W, 4)). ``out`` (uint8 (H, W, 4), C-contiguous;
    it may be ``image`` itself, which then changes in place) receives the result: only the line
    pixels are written, every other one keeps ``image``'s bytes."""
    colour = line_layer(np.ones((1, 1), bool), color)[0, 0, :3]  # the layer's own rounding
    if out is None:
        out = np.array(image, np.uint8, order="C")
    elif out is not image:
        if out.shape != image.shape or out.dtype != np.uint8 or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous uint8 array of {image.shape}")
        np.copyto(out, image)
    under = front is not None
    _draw_lines(
        np.ascontiguousarray(edges, np.bool_),
        np.ascontiguousarray(mask, np.bool_),
        colour,
        np.ascontiguousarray(front, np.uint8) if under else out[:0, :0],
        under,
        out,
    )
    return out


@parallel_kernel
def _draw_lines(edges, mask, colour, front, under, out):
    """Each line pixel (``edges ∧ mask``) of ``out`` becomes opaque ``colour`` (lines last) or
    ``front + (1 − α_front) · line`` (lines under the context in front, the float32 steps of
    :func:`under_front` with the line's alpha 1: its last term is 0); every other pixel keeps
    what ``out`` holds (in both orders the formulas give exactly that for a transparent line
    pixel)."""
    h, w = edges.shape
    inv = np.float32(255.0)
    for y in prange(h):
        e = edges[y]
        m = mask[y]
        for x in range(w):
            if not (e[x] and m[x]):
                continue
            if not under:
                for k in range(3):
                    out[y, x, k] = colour[k]
                out[y, x, 3] = 255
                continue
            keep = np.float32(1.0) - np.float32(front[y, x, 3]) / inv
            for k in range(4):
                line = np.float32(colour[k]) if k < 3 else np.float32(255.0)
                v = np.rint(np.float32(front[y, x, k]) + keep * line)
                out[y, x, k] = min(max(v, np.float32(0.0)), np.float32(255.0))

"""A scene's :class:`~fcvr_vtk.scene.Style` applied to one frame's layers (thesis Fig 3.13).

:func:`edge_pixels` runs the style's edge detector on the focus-diffuse layer (ambient +
diffuse, no specular: highlights would make edges of their own, §3.3.4.1); :func:`stylise`
abstracts the context pixels of the final image (those the focus does not cover: Kuwahara, then
saturation variation) and composites the lines of those edges on the focus in the style's order.
Every step is a compiled kernel on the uint8 layers (the DoG reads the layer's luminance as it
blurs; :func:`~.layers.composite_lines` draws the line pixels into the abstracted frame in
place), so that the heaviest style fits in a frame. A :class:`StyleChain` keeps its buffers
from one frame to the next: a fresh 1024² frame buffer costs its first-touch page faults again
on every frame.
"""

from __future__ import annotations

import numpy as np

from ..scene import Style
from .abstraction import kuwahara, vary_saturation
from .edges import canny, dog_edges, luminance, sobel_edges
from .layers import composite_lines

__all__ = ["edge_pixels", "abstract_context", "stylise", "StyleChain"]


def edge_pixels(
    style: Style, focus_diffuse: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """The edge pixels (bool (H, W)) of ``style.edges`` in the focus-diffuse layer (into
    ``out``, a C-contiguous bool (H, W) array, if given)."""
    if style.edges == "dog":  # the luminance is read in the blur's own pass
        return dog_edges(focus_diffuse, style.dog_sigma, style.dog_threshold, out=out)
    grey = luminance(focus_diffuse)
    if style.edges == "sobel":
        edges = sobel_edges(grey, style.sobel_threshold)
    elif style.edges == "canny":
        high = max(style.canny_high, style.canny_low)
        edges = canny(grey, style.canny_sigma, style.canny_low, high, style.canny_hysteresis)
    else:
        edges = np.zeros(grey.shape, bool)
    if out is None:
        return edges
    np.copyto(out, edges)
    return out


def abstract_context(
    style: Style, final: np.ndarray, focus_mask: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """``final`` with the style's abstraction applied where ``focus_mask`` is False (into
    ``out``, an array like ``final``, if given); ``final`` itself when the style abstracts
    nothing."""
    image = final
    if style.kuwahara_radius > 0:
        image = kuwahara(image, style.kuwahara_radius, keep=focus_mask, out=out)
    if style.saturation < 1.0:
        image = vary_saturation(image, style.saturation, keep=focus_mask, out=out)
    return image


class StyleChain:
    """:func:`stylise` for the frames of one view: the frame and edge buffers are allocated
    once per layer size and reused, so the result is the chain's own array, overwritten by the
    next call (copy it to keep it)."""

    def __init__(self) -> None:
        self._buffers: dict[str, np.ndarray] = {}

    def _buffer(self, name: str, shape: tuple[int, ...], dtype) -> np.ndarray:
        b = self._buffers.get(name)
        if b is None or b.shape != shape or b.dtype != dtype:
            b = self._buffers[name] = np.empty(shape, dtype)
        return b

    def __call__(
        self,
        style: Style,
        final: np.ndarray,
        visible_focus: np.ndarray,
        focus_diffuse: np.ndarray | None = None,
        focus_mask: np.ndarray | None = None,
        context_front: np.ndarray | None = None,
    ) -> np.ndarray:
        """The styled frame (uint8 premultiplied RGBA) from the renderer's layers.

        ``final`` is the rendered image and ``visible_focus`` where it shows the focus (the
        abstraction leaves those pixels alone; where an opaque context hides the focus, the
        pixel is context). Edges need ``focus_diffuse`` and ``focus_mask``, where the focus
        surface lies whether hidden or not; the order ``"lines-under-context"`` needs
        ``context_front``, the context in front of the focus.
        """
        edged = style.edges != "none"
        under = style.order == "lines-under-context"
        if edged and (focus_diffuse is None or focus_mask is None):
            raise ValueError(f"the {style.edges} edges need the focus-diffuse layer and its mask")
        if edged and under and context_front is None:
            raise ValueError("the order lines-under-context needs the context-front layer")
        frame = self._buffer("frame", final.shape, final.dtype)
        image = abstract_context(style, final, visible_focus, out=frame)
        if not edged:
            return image
        edges = edge_pixels(style, focus_diffuse, self._buffer("edges", final.shape[:2], np.bool_))
        return composite_lines(
            image, edges, focus_mask, style.edge_color, context_front if under else None, out=frame
        )


def stylise(
    style: Style,
    final: np.ndarray,
    visible_focus: np.ndarray,
    focus_diffuse: np.ndarray | None = None,
    focus_mask: np.ndarray | None = None,
    context_front: np.ndarray | None = None,
) -> np.ndarray:
    """The styled frame in a new array: :class:`StyleChain`'s call (see there) with buffers of
    its own."""
    return StyleChain()(style, final, visible_focus, focus_diffuse, focus_mask, context_front)

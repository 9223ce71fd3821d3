"""A scene's :class:`~fcvr_vtk.scene.Style` applied to one frame's layers (thesis Fig 3.13).

:func:`edge_pixels` runs the style's edge detector on the focus-diffuse layer (ambient +
diffuse, no specular: highlights would make edges of their own, §3.3.4.1); :func:`stylise`
abstracts the context pixels of the final image (those the focus does not cover: Kuwahara, then
saturation variation) and composites the lines of those edges on the focus in the style's order.
Every step is a compiled kernel on the uint8 layers (:func:`~.layers.composite_lines` makes no
line layer of its own), so that the heaviest style fits in a frame.
"""

from __future__ import annotations

import numpy as np

from ..scene import Style
from .abstraction import kuwahara, vary_saturation
from .edges import canny, dog_edges, luminance, sobel_edges
from .layers import composite_lines

__all__ = ["edge_pixels", "abstract_context", "stylise"]


def edge_pixels(style: Style, focus_diffuse: np.ndarray) -> np.ndarray:
    """The edge pixels (bool (H, W)) of ``style.edges`` in the focus-diffuse layer."""
    grey = luminance(focus_diffuse)
    if style.edges == "sobel":
        edges = sobel_edges(grey, style.sobel_threshold)
    elif style.edges == "dog":
        edges = dog_edges(grey, style.dog_sigma, style.dog_threshold)
    elif style.edges == "canny":
        high = max(style.canny_high, style.canny_low)
        edges = canny(grey, style.canny_sigma, style.canny_low, high, style.canny_hysteresis)
    else:
        edges = np.zeros(grey.shape, bool)
    return edges


def abstract_context(style: Style, final: np.ndarray, focus_mask: np.ndarray) -> np.ndarray:
    """``final`` with the style's abstraction applied where ``focus_mask`` is False."""
    out = final
    if style.kuwahara_radius > 0:
        out = kuwahara(out, style.kuwahara_radius, keep=focus_mask)
    if style.saturation < 1.0:
        out = vary_saturation(out, style.saturation, keep=focus_mask)
    return out


def stylise(
    style: Style,
    final: np.ndarray,
    visible_focus: np.ndarray,
    focus_diffuse: np.ndarray | None = None,
    focus_mask: np.ndarray | None = None,
    context_front: np.ndarray | None = None,
) -> np.ndarray:
    """The styled frame (uint8 premultiplied RGBA) from the renderer's layers.

    ``final`` is the rendered image and ``visible_focus`` where it shows the focus (the
    abstraction leaves those pixels alone; where an opaque context hides the focus, the pixel is
    context). Edges need ``focus_diffuse`` and ``focus_mask``, where the focus surface lies
    whether hidden or not; the order ``"lines-under-context"`` needs ``context_front``, the
    context in front of the focus.
    """
    image = abstract_context(style, final, visible_focus)
    if style.edges == "none":
        return image
    if focus_diffuse is None or focus_mask is None:
        raise ValueError(f"the {style.edges} edges need the focus-diffuse layer and its mask")
    under = style.order == "lines-under-context"
    if under and context_front is None:
        raise ValueError("the order lines-under-context needs the context-front layer")
    edges = edge_pixels(style, focus_diffuse)
    return composite_lines(
        image, edges, focus_mask, style.edge_color, context_front if under else None
    )

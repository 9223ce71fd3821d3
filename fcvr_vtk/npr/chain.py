"""A scene's :class:`~fcvr_vtk.scene.Style` applied to one frame's layers (thesis Fig 3.13).

:func:`edge_layer` runs the style's edge detector on the focus-diffuse layer (ambient + diffuse,
no specular: highlights would make edges of their own, §3.3.4.1) and returns an RGBA line
layer on the focus; :func:`stylise` abstracts the context pixels of the final image (those the
focus does not cover: Kuwahara, then saturation variation) and composites the lines in the
style's order.
"""

from __future__ import annotations

import numpy as np

from ..scene import Style
from .abstraction import kuwahara, vary_saturation
from .edges import canny, dog_edges, luminance, sobel_edges
from .layers import line_layer, over, under_front

__all__ = ["edge_layer", "abstract_context", "stylise"]


def edge_layer(style: Style, focus_diffuse: np.ndarray, focus_mask: np.ndarray) -> np.ndarray:
    """The RGBA line layer of ``style.edges`` on the focus (uint8 premultiplied (H, W, 4))."""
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
    return line_layer(edges & focus_mask, style.edge_color)


def abstract_context(style: Style, final: np.ndarray, focus_mask: np.ndarray) -> np.ndarray:
    """``final`` with the style's abstraction applied where ``focus_mask`` is False."""
    if not style.abstracts:
        return final
    out = final
    if style.kuwahara_radius > 0:
        out = kuwahara(out, style.kuwahara_radius)
    if style.saturation < 1.0:
        out = vary_saturation(out, style.saturation)
    return np.where(focus_mask[..., None], final, out)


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
    lines = edge_layer(style, focus_diffuse, focus_mask)
    if style.order == "lines-under-context":
        if context_front is None:
            raise ValueError("the order lines-under-context needs the context-front layer")
        return under_front(lines, image, context_front)
    return over(lines, image)

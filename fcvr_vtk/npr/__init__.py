"""Non-photorealistic image-space filters (thesis §3.2.2) and the layers they make.

Array functions (:mod:`.edges`, :mod:`.abstraction`, compiled with numba), the same filters as
VTK image algorithms (:mod:`.algorithms`), and premultiplied layer compositing (:mod:`.layers`).
This package sits below :mod:`fcvr_vtk.render`, which applies a scene's style with it.
"""

from .abstraction import kuwahara, vary_saturation
from .algorithms import (
    CannyFilter,
    DifferenceOfGaussiansFilter,
    KuwaharaFilter,
    SaturationFilter,
    SobelFilter,
)
from .edges import (
    MARR_HILDRETH_RATIO,
    canny,
    difference_of_gaussians,
    dog_edges,
    luminance,
    sobel_edges,
    sobel_magnitude,
)
from .layers import line_layer, over, under_front

__all__ = [
    "MARR_HILDRETH_RATIO",
    "CannyFilter",
    "DifferenceOfGaussiansFilter",
    "KuwaharaFilter",
    "SaturationFilter",
    "SobelFilter",
    "canny",
    "difference_of_gaussians",
    "dog_edges",
    "kuwahara",
    "line_layer",
    "luminance",
    "over",
    "sobel_edges",
    "sobel_magnitude",
    "under_front",
    "vary_saturation",
]

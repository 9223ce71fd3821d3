"""The context transfer functions: a :class:`fcvr_vtk.scene.Context` as VTK functions.

Our shader applies the opacity scale and the desaturation as uniforms (no rebuild while a slider
moves); VTK's plain shader (the fallback, and the reference renders) gets them baked into the
functions instead (``baked=True``). A change of the functions themselves makes VTK regenerate
the shader source, which comes out the same: its shader cache hands back the compiled program
(no compile; the tables are uploaded again). The gradient-magnitude modulation uses VTK's own gradient opacity.
"""

from __future__ import annotations

import numpy as np

from ..scene import Context

__all__ = ["color_function", "scaled_opacity", "opacity_function", "gradient_opacity_function", "apply_context"]

# Rec. 709 luma weights: the grey a colour desaturates towards
_LUMA = (0.2126, 0.7152, 0.0722)


def color_function(context: Context, desaturation: float):
    """A ``vtkColorTransferFunction`` of the context colours, desaturated by ``desaturation``."""
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction

    ctf = vtkColorTransferFunction()
    d = desaturation
    for value, r, g, b in context.color_points:
        grey = _LUMA[0] * r + _LUMA[1] * g + _LUMA[2] * b
        ctf.AddRGBPoint(value, *((1 - d) * c + d * grey for c in (r, g, b)))
    return ctf


def scaled_opacity(alpha, scale: float):
    """The context opacity scale ``scale`` applied to opacity ``alpha``: 1 − (1 − α)^s.

    Step-invariant: VTK corrects a table opacity for the sample distance Δ as 1 − (1 − α)^Δ
    (unit distance 1 mm), and the two powers commute, so scaling before the correction (baked
    into the function) and after it (the shader's uniform) give the same image at every step,
    which min(s·α, 1) does not. Scale 0 is fully transparent.
    """
    alpha = np.clip(np.asarray(alpha, float), 0.0, 1.0)
    if scale <= 0:
        return np.zeros_like(alpha)
    return 1.0 - (1.0 - alpha) ** scale


#: points per segment of a baked scaled opacity function (1 − (1 − α)^s is not linear in α)
_BAKED_POINTS = 16


def opacity_function(context: Context, scale: float):
    """A ``vtkPiecewiseFunction`` of the context opacities scaled by ``scale``
    (:func:`scaled_opacity`; each segment sampled at :data:`_BAKED_POINTS` points unless the
    scale is 1)."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction

    points = np.asarray(context.opacity_points, float).reshape(-1, 2)
    if scale != 1.0 and len(points) > 1:
        t = np.linspace(0.0, 1.0, _BAKED_POINTS, endpoint=False)[None, :, None]
        inner = points[:-1, None] + t * (points[1:, None] - points[:-1, None])
        points = np.vstack([inner.reshape(-1, 2), points[-1:]])
    otf = vtkPiecewiseFunction()
    for value, alpha in zip(points[:, 0], scaled_opacity(points[:, 1], scale)):
        otf.AddPoint(float(value), float(alpha))
    return otf


def gradient_opacity_function(context: Context):
    """The gradient-magnitude opacity function, or None when the modulation is off."""
    if not context.gradient_opacity:
        return None
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction

    gtf = vtkPiecewiseFunction()
    for magnitude, factor in context.gradient_opacity:
        gtf.AddPoint(magnitude, factor)
    return gtf


def apply_context(prop, context: Context, baked: bool = True) -> None:
    """Set a ``vtkVolumeProperty``'s colour, opacity and gradient opacity from ``context``;
    ``baked`` folds the opacity scale and desaturation into the functions."""
    prop.SetColor(color_function(context, context.desaturation if baked else 0.0))
    prop.SetScalarOpacity(opacity_function(context, context.opacity_scale if baked else 1.0))
    gtf = gradient_opacity_function(context)
    if gtf is None:
        prop.DisableGradientOpacityOn()
    else:
        prop.SetGradientOpacity(gtf)
        prop.DisableGradientOpacityOff()

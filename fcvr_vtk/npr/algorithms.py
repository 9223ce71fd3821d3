"""The image-space filters as VTK image algorithms, usable on their own in any VTK pipeline.

Each is a ``VTKPythonAlgorithmBase`` (one ``vtkImageData`` in, one out, same geometry) whose
work is the compiled array function of :mod:`~fcvr_vtk.npr.edges` or
:mod:`~fcvr_vtk.npr.abstraction`; parameters are properties named as in the literature, and
setting one marks the algorithm modified (the pipeline re-executes on the next ``Update``).

- :class:`SobelFilter`, :class:`DifferenceOfGaussiansFilter`, :class:`CannyFilter` read a grey,
  RGB or RGBA image (e.g. the focus-diffuse layer) and write an RGBA *line layer* (uint8,
  premultiplied): ``line_color`` on the edges, transparent elsewhere; with an alpha channel in
  the input the lines are limited to where it is drawn.
- :class:`KuwaharaFilter`, :class:`SaturationFilter` read RGB or RGBA and write the same.

>>> from vtkmodules.vtkImagingSources import vtkImageCanvasSource2D  # doctest: +SKIP
>>> canny = CannyFilter(sigma=1.4, low_threshold=0.1, high_threshold=0.2)  # doctest: +SKIP
>>> canny.SetInputConnection(source.GetOutputPort()); canny.Update()  # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

from . import abstraction, edges
from .layers import line_layer

__all__ = [
    "image_to_array",
    "array_to_image",
    "SobelFilter",
    "DifferenceOfGaussiansFilter",
    "CannyFilter",
    "KuwaharaFilter",
    "SaturationFilter",
]


def image_to_array(image: vtkImageData) -> np.ndarray:
    """The point scalars of a 2-D ``vtkImageData`` as (H, W, C), row 0 at the image's y = 0."""
    nx, ny, nz = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    if scalars is None:
        raise ValueError("the input image has no point scalars")
    if nz != 1:
        raise ValueError(f"the image filters take 2-D images, got {nx}x{ny}x{nz}")
    a = numpy_support.vtk_to_numpy(scalars)
    return a.reshape(ny, nx, scalars.GetNumberOfComponents())


def array_to_image(values: np.ndarray, like: vtkImageData, out: vtkImageData) -> None:
    """Fill ``out`` with the geometry of ``like`` and the (H, W[, C]) ``values`` as scalars."""
    if out is not like:
        out.CopyStructure(like)
    h, w = values.shape[:2]
    c = values.shape[2] if values.ndim == 3 else 1
    arr = numpy_support.numpy_to_vtk(np.ascontiguousarray(values).reshape(h * w, c), deep=True)
    arr.SetName("rgba" if c == 4 else "values")
    out.GetPointData().SetScalars(arr)


class _ImageFilter(VTKPythonAlgorithmBase):
    """One image in, one image out; subclasses define ``_PARAMETERS`` and :meth:`_apply`."""

    _PARAMETERS: dict[str, Any] = {}

    def __init__(self, **parameters: Any) -> None:
        VTKPythonAlgorithmBase.__init__(
            self, nInputPorts=1, inputType="vtkImageData", nOutputPorts=1,
            outputType="vtkImageData",
        )  # fmt: skip
        values = dict(self._PARAMETERS)
        unknown = sorted(set(parameters) - set(values))
        if unknown:
            raise TypeError(
                f"{type(self).__name__} has no parameter {', '.join(unknown)}; "
                f"parameters: {', '.join(values)}"
            )
        values.update(parameters)
        object.__setattr__(self, "_values", {})
        for name, value in values.items():
            setattr(self, name, value)

    def __getattr__(self, name: str) -> Any:
        values = self.__dict__.get("_values", {})
        if name in values:
            return values[name]
        raise AttributeError(name)

    def __setattr__(self, name: str, value: Any) -> None:
        if name in self._PARAMETERS:
            if self._values.get(name) != value:
                self._values[name] = value
                self.Modified()
            return
        object.__setattr__(self, name, value)

    def RequestUpdateExtent(self, request, inInfo, outInfo) -> int:  # noqa: N802 (VTK's name)
        # the filters are not streamed: ask upstream for its whole image
        info = inInfo[0].GetInformationObject(0)
        sddp = vtkStreamingDemandDrivenPipeline
        info.Set(sddp.UPDATE_EXTENT(), info.Get(sddp.WHOLE_EXTENT()), 6)
        return 1

    def RequestData(self, request, inInfo, outInfo) -> int:  # noqa: N802 (VTK's name)
        source = vtkImageData.GetData(inInfo[0])
        target = vtkImageData.GetData(outInfo)
        array_to_image(self._apply(image_to_array(source)), source, target)
        return 1

    def _apply(self, image: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class _EdgeFilter(_ImageFilter):
    def _apply(self, image: np.ndarray) -> np.ndarray:
        grey = edges.luminance(image if image.shape[2] > 1 else image[..., 0])
        coverage = image[..., 3] if image.shape[2] == 4 and image.dtype == np.uint8 else None
        return line_layer(self._edges(grey), self.line_color, coverage)

    def _edges(self, grey: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class SobelFilter(_EdgeFilter):
    """Sobel edges (thesis §3.2.2.2): magnitude ``sqrt(Sx² + Sy²)`` above ``threshold``.

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> image = pv.ImageData(dimensions=(32, 32, 1))
    >>> image.point_data["rgb"] = np.random.default_rng(0).integers(0, 255, (32 * 32, 3), np.uint8)
    >>> f = SobelFilter(threshold=0.5)
    >>> f.SetInputDataObject(image)
    >>> f.Update()
    True
    >>> f.GetOutputDataObject(0).GetNumberOfScalarComponents()   # an RGBA line layer
    4
    """

    _PARAMETERS = {"threshold": 0.5, "line_color": (0.0, 0.0, 0.0)}

    def _edges(self, grey: np.ndarray) -> np.ndarray:
        return edges.sobel_edges(grey, self.threshold)


class DifferenceOfGaussiansFilter(_EdgeFilter):
    """DoG edges (§3.2.2.1): ``|G_σ − G_{ratio·σ}| >= threshold``, ratio 1.6 by default.

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> image = pv.ImageData(dimensions=(32, 32, 1))
    >>> image.point_data["rgb"] = np.random.default_rng(0).integers(0, 255, (32 * 32, 3), np.uint8)
    >>> f = DifferenceOfGaussiansFilter(sigma=1.0)
    >>> f.SetInputDataObject(image)
    >>> f.Update()
    True
    >>> f.GetOutputDataObject(0).GetNumberOfScalarComponents()   # an RGBA line layer
    4
    """

    _PARAMETERS = {
        "sigma": 1.0,
        "ratio": edges.MARR_HILDRETH_RATIO,
        "threshold": 0.01,
        "line_color": (0.0, 0.0, 0.0),
    }

    def _edges(self, grey: np.ndarray) -> np.ndarray:
        return edges.dog_edges(grey, self.sigma, self.threshold, self.ratio)


class CannyFilter(_EdgeFilter):
    """Canny edges (§3.2.2.3) with full hysteresis (``hysteresis=False``: the thesis's version).

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> image = pv.ImageData(dimensions=(32, 32, 1))
    >>> image.point_data["rgb"] = np.random.default_rng(0).integers(0, 255, (32 * 32, 3), np.uint8)
    >>> f = CannyFilter(sigma=1.4, low_threshold=0.1, high_threshold=0.2)
    >>> f.SetInputDataObject(image)
    >>> f.Update()
    True
    >>> f.GetOutputDataObject(0).GetNumberOfScalarComponents()   # an RGBA line layer
    4
    """

    _PARAMETERS = {
        "sigma": 1.4,
        "low_threshold": 0.1,
        "high_threshold": 0.2,
        "hysteresis": True,
        "line_color": (0.0, 0.0, 0.0),
    }

    def _edges(self, grey: np.ndarray) -> np.ndarray:
        return edges.canny(
            grey, self.sigma, self.low_threshold, self.high_threshold, self.hysteresis
        )


class KuwaharaFilter(_ImageFilter):
    """Kuwahara filter (§3.2.2.4) of ``radius`` (quadrants of ``(radius+1)²`` pixels).

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> image = pv.ImageData(dimensions=(32, 32, 1))
    >>> image.point_data["rgb"] = np.random.default_rng(0).integers(0, 255, (32 * 32, 3), np.uint8)
    >>> f = KuwaharaFilter(radius=3)
    >>> f.SetInputDataObject(image)
    >>> f.Update()
    True
    >>> f.GetOutputDataObject(0).GetNumberOfScalarComponents()   # RGB in, RGB out
    3
    """

    _PARAMETERS = {"radius": 3}

    def _apply(self, image: np.ndarray) -> np.ndarray:
        return abstraction.kuwahara(image, self.radius)


class SaturationFilter(_ImageFilter):
    """Saturation variation (§3.2.2.5): HSV saturation times ``factor``.

    Examples
    --------
    >>> import numpy as np, pyvista as pv
    >>> image = pv.ImageData(dimensions=(32, 32, 1))
    >>> image.point_data["rgb"] = np.random.default_rng(0).integers(0, 255, (32 * 32, 3), np.uint8)
    >>> f = SaturationFilter(factor=0.3)
    >>> f.SetInputDataObject(image)
    >>> f.Update()
    True
    >>> f.GetOutputDataObject(0).GetNumberOfScalarComponents()   # RGB in, RGB out
    3
    """

    _PARAMETERS = {"factor": 0.3}

    def _apply(self, image: np.ndarray) -> np.ndarray:
        return abstraction.vary_saturation(image, self.factor)

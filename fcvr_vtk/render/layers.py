"""Reading a rendered window back as numpy layers, and the :class:`RenderResult` they make.

Conventions of every array here: row 0 is the *top* of the image; colours are uint8 RGBA
*premultiplied* by alpha over a transparent black background (what the framebuffer holds:
``rgba[..., :3]`` is already the image over black; :meth:`RenderResult.image` composites over
any colour). Depths are in millimetres along the viewing direction from the eye (the camera
plane for parallel projection), NaN where the focus surface was not hit.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from ..camera import ViewGeometry

__all__ = [
    "RenderResult",
    "read_rgba",
    "read_window_depth",
    "viewport_rect",
    "unproject",
    "split_light_fraction",
    "write_png",
]


def viewport_rect(renderer) -> tuple[int, int, int, int]:
    """``renderer``'s viewport in window pixels: x, y of its lower-left corner, width, height."""
    x, y = renderer.GetOrigin()
    w, h = renderer.GetSize()
    return int(x), int(y), int(w), int(h)


def read_rgba(window, rect: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The window's colour buffer (or the ``rect`` of :func:`viewport_rect`) as uint8
    (H, W, 4), top row first."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

    x, y, w, h = rect if rect is not None else (0, 0, *window.GetSize())
    data = vtkUnsignedCharArray()
    window.GetRGBACharPixelData(x, y, x + w - 1, y + h - 1, 0, data)
    return numpy_support.vtk_to_numpy(data).reshape(h, w, 4)[::-1].copy()


def read_window_depth(window, rect: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The window's depth buffer (or the ``rect`` of :func:`viewport_rect`) as float32 (H, W)
    in [0, 1], top row first."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkFloatArray

    x, y, w, h = rect if rect is not None else (0, 0, *window.GetSize())
    data = vtkFloatArray()
    window.GetZbufferData(x, y, x + w - 1, y + h - 1, data)
    return numpy_support.vtk_to_numpy(data).reshape(h, w)[::-1].copy()


def unproject(
    window_depth: np.ndarray, renderer, mask: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World points (H, W, 3) and view-direction depths (H, W) in mm of the ``mask`` pixels.

    Pixels outside ``mask`` are NaN. Uses the renderer's camera as it was for the render.
    """
    h, w = window_depth.shape
    cam = renderer.GetActiveCamera()
    m = cam.GetCompositeProjectionTransformMatrix(w / h, -1, 1)
    world_to_ndc = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    ndc_to_world = np.linalg.inv(world_to_ndc)
    ys, xs = np.nonzero(mask)
    ndc = np.stack(
        [
            (xs + 0.5) / w * 2 - 1,
            1 - (ys + 0.5) / h * 2,  # row 0 is the top
            2.0 * window_depth[ys, xs].astype(float) - 1,
            np.ones(xs.size),
        ]
    )
    p = ndc_to_world @ ndc
    p = (p[:3] / p[3]).T
    eye = np.asarray(cam.GetPosition())
    direction = np.asarray(cam.GetDirectionOfProjection())
    points = np.full((h, w, 3), np.nan, np.float32)
    depth = np.full((h, w), np.nan, np.float32)
    points[ys, xs] = p
    depth[ys, xs] = (p - eye) @ direction
    return points, depth


def split_light_fraction(diffuse: np.ndarray, hit: np.ndarray) -> np.ndarray:
    """The light fraction the focus-only pass wrote into its alpha (``(1 + 254 x fraction) /
    255``, see ``focus_exit.glsl``) as float32 (H, W), NaN off ``hit``; sets that alpha to 255."""
    light = np.full(hit.shape, np.nan, np.float32)
    light[hit] = (diffuse[hit, 3].astype(np.float32) - 1.0) / 254.0
    diffuse[hit, 3] = 255
    return light


def write_png(path: str | Path, rgb: np.ndarray) -> None:
    """Write a uint8 (H, W, 3|4) image, top row first, as PNG.

    VTK encodes into memory and Python writes the file, so a path that cannot be written raises
    ``OSError`` (VTK's own writer only logs an error and leaves no trace for the caller).
    """
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    rgb = np.ascontiguousarray(rgb[::-1])
    h, w, c = rgb.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    arr = numpy_support.numpy_to_vtk(rgb.reshape(-1, c), deep=True)
    img.GetPointData().SetScalars(arr)
    writer = vtkPNGWriter()
    writer.WriteToMemoryOn()
    writer.SetInputData(img)
    writer.Write()
    Path(path).write_bytes(numpy_support.vtk_to_numpy(writer.GetResult()).tobytes())


@dataclasses.dataclass
class RenderResult:
    """One offscreen render and its layers (see the module docstring for the conventions).

    Attributes
    ----------
    rgba : uint8 (H, W, 4)
        The final image (context, focus and lines), premultiplied over transparent black.
    focus_diffuse : uint8 (H, W, 4) or None
        The focus surface alone, ambient + diffuse only (no specular; tone shading gives its
        tone colour), alpha 255 where hit and 0 elsewhere; the input of image-space line
        detection. None when layers were not requested.
    focus_depth : float32 (H, W) or None
        Depth of the focus surface in mm along the view direction, NaN where no focus.
    focus_points : float32 (H, W, 3) or None
        World (LPS, mm) positions of the focus surface, NaN where no focus.
    focus_light : float32 (H, W) or None
        The share of the light reaching the focus surface along its shadow ray: 1 lit, 0 fully
        shadowed (steps of 1/254), NaN where no focus; 1 everywhere on the focus without shadows.
    lines_rgba : uint8 (H, W, 4) or None
        The line layer alone (depth-tested against the focus), when lines are set.
    stats : dict
        ``first_frame_s`` (the first render of this renderer: shader compile + upload),
        ``frame_s`` (this final image), ``layers_s`` (the layer passes), ``shader_builds``,
        ``texture_bytes`` and ``volume_bytes``.
    warnings : list of str
        Messages for the user (isovalue outside the data, shader fallback, NaN voxels...).
    view : ViewGeometry
        The camera the image was rendered with.

    Examples
    --------
    >>> import fcvr_vtk as fc
    >>> r = fc.render_image(fc.load(fc.sample_path("ct-abdomen")), fc.Scene.from_preset("ct-bone"), (64, 64))
    >>> r.focus_depth.shape, r.image().shape
    ((64, 64), (64, 64, 3))
    >>> r.save("bone.png")                     # doctest: +SKIP
    """

    rgba: np.ndarray
    focus_diffuse: np.ndarray | None
    focus_depth: np.ndarray | None
    focus_points: np.ndarray | None
    focus_light: np.ndarray | None
    lines_rgba: np.ndarray | None
    stats: dict[str, Any]
    warnings: list[str]
    view: ViewGeometry

    @property
    def focus_mask(self) -> np.ndarray | None:
        """Pixels where the focus surface was hit (bool (H, W)), or None without layers."""
        return None if self.focus_depth is None else np.isfinite(self.focus_depth)

    def image(self, background: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray:
        """The final image composited over ``background`` (RGB in [0, 1]) as uint8 (H, W, 3)."""
        rgb = self.rgba[..., :3].astype(np.float32)
        a = self.rgba[..., 3:4].astype(np.float32) / 255.0
        out = rgb + (1.0 - a) * 255.0 * np.asarray(background, np.float32)
        return np.clip(np.rint(out), 0, 255).astype(np.uint8)

    def save(
        self, path: str | Path, background: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ) -> None:
        """Write :meth:`image` as PNG."""
        write_png(path, self.image(background))

"""The Scene: everything a focus + context rendering depends on, as plain observable data.

A :class:`Scene` holds eleven sections: ``focus`` (the isosurface), ``context`` (the volume around
it), ``sampling`` (the ray step), ``camera`` (:class:`fcvr_vtk.camera.Camera`), ``lines``
(object-space line drawings), ``time_critical`` (holding a frame rate), ``adaptive``
(image-space adaptive sampling), ``lighting`` (the light, focus shadows, context ambient
occlusion), ``style`` (NPR styles), ``region`` (the focus region) and ``clip`` (cropping box and
clip planes). Sections are dataclasses with no VTK or Qt object inside; every
assignment is validated at once and raises :class:`~fcvr_vtk.errors.SceneError` naming the field.

Observing changes
-----------------
``scene.observe(callback)`` registers ``callback(path)``; it is called after every assignment
that changes a field of any section, with the dotted path of what changed (``"focus.iso"``), or
with the section name when a whole section is replaced (``scene.focus = Focus(iso=300)`` gives
``"focus"``). ``observe`` returns a function that unregisters the callback.
:meth:`Scene.update_from` (a preset or a loaded session replacing everything) notifies once with
the empty path ``""``. Values are never mutated in place behind the observers' back: colours and
point lists are stored as tuples.

>>> scene = Scene()
>>> seen = []
>>> stop = scene.observe(seen.append)
>>> scene.focus.iso = 300
>>> seen
['focus.iso']
>>> stop()

JSON
----
``scene.to_json()`` / ``Scene.from_json(text)`` round-trip the scene with a ``"version"`` key
(:data:`SCENE_VERSION`); unknown keys and newer versions are refused with a clear message. Older
versions are migrated step by step (:data:`_MIGRATIONS`): version 1 kept the light in
``focus.light_direction``, version 2 moved it to ``lighting.direction``, version 3 added the
``style`` section (an older scene has "No style"), version 4 ``lines.antialias`` and
``lines.fade``, version 5 the ``region`` (focus region) and ``clip`` (cropping box, clip planes)
sections, version 6 the camera's ``frame`` (an older scene frames the volume's box), version 7
the camera's ``roll`` (an older scene has 0: the head up).
``Scene.from_file(path)`` reads a scene file defensively (:mod:`fcvr_vtk.json_file`: a regular
file of at most :data:`MAX_SCENE_BYTES`, UTF-8, bounded numbers and nesting); a transfer function
holds at most :data:`MAX_POINTS` points.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

from .camera import Camera, check_frame
from .errors import FcvrError, SceneError
from .json_file import parse_json, read_json_file

__all__ = [
    "SCENE_VERSION",
    "MAX_POINTS",
    "SHADING_MODELS",
    "GRADIENT_ESTIMATORS",
    "REFINEMENT_METHODS",
    "LINE_MODES",
    "LIGHT_TYPES",
    "AO_NEIGHBOURHOODS",
    "Focus",
    "Context",
    "Sampling",
    "SceneCamera",
    "Lines",
    "TimeCritical",
    "Adaptive",
    "Lighting",
    "light_direction",
    "DEFAULT_LIGHT",
    "Style",
    "Region",
    "Clip",
    "REGION_KINDS",
    "MAX_CLIP_PLANES",
    "Scene",
    "EDGE_FILTERS",
    "LINE_ORDERS",
]

SCENE_VERSION = 7
#: most points of one transfer function (colour, opacity, gradient opacity)
MAX_POINTS = 4096
#: largest scene file read (a scene with every list at MAX_POINTS fits well within it)
MAX_SCENE_BYTES = 4 << 20
SHADING_MODELS = ("phong", "tone", "cel")
GRADIENT_ESTIMATORS = ("central", "sobel")
REFINEMENT_METHODS = ("secant", "bisection")
LINE_MODES = ("full", "interactive", "auto")
CORRECTION_MODES = ("loop", "off")
LIGHT_TYPES = ("directional", "point")
AO_NEIGHBOURHOODS = (6, 26)
EDGE_FILTERS = ("none", "sobel", "dog", "canny")
LINE_ORDERS = ("lines-last", "lines-under-context")

Color = tuple[float, float, float]
Observer = Callable[[str], None]


# -- field checks: each takes (path, value) and returns the normalised value or raises ----------
def _number(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False):
    def check(path: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SceneError(f"{path} must be a number, got {value!r}")
        v = float(value)
        if not math.isfinite(v):
            raise SceneError(f"{path} must be finite, got {v}")
        if lo is not None and (v <= lo if lo_open else v < lo):
            raise SceneError(f"{path} must be {'>' if lo_open else '>='} {lo:g}, got {v:g}")
        if hi is not None and v > hi:
            raise SceneError(f"{path} must be <= {hi:g}, got {v:g}")
        return v

    return check


def _integer(lo: int, hi: int):
    def check(path: str, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SceneError(f"{path} must be an integer, got {value!r}")
        if not lo <= value <= hi:
            raise SceneError(f"{path} must be between {lo} and {hi}, got {value}")
        return int(value)

    return check


def _one_of_ints(*options: int):
    def check(path: str, value: Any) -> int:
        if isinstance(value, bool) or value not in options:
            raise SceneError(
                f"{path} must be one of {', '.join(map(str, options))}, got {value!r}"
            )
        return int(value)

    return check


def _flag(path: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise SceneError(f"{path} must be True or False, got {value!r}")
    return value


def _choice(*options: str):
    def check(path: str, value: Any) -> str:
        if value not in options:
            raise SceneError(
                f"{path} must be one of {', '.join(repr(o) for o in options)}, got {value!r}"
            )
        return str(value)

    return check


def _vector(path: str, value: Any, n: int, lo: float | None, hi: float | None) -> tuple:
    try:
        items = tuple(value)
    except TypeError:
        raise SceneError(f"{path} must be a sequence of {n} numbers, got {value!r}") from None
    if len(items) != n:
        raise SceneError(f"{path} must have {n} components, got {len(items)}")
    num = _number(lo, hi)
    return tuple(num(f"{path}[{i}]", x) for i, x in enumerate(items))


def _color(path: str, value: Any) -> Color:
    return _vector(path, value, 3, 0.0, 1.0)  # type: ignore[return-value]


def _direction(path: str, value: Any) -> Color:
    v = _vector(path, value, 3, None, None)
    if math.hypot(*v) < 1e-9:
        raise SceneError(f"{path} must be a non-zero direction, got {v}")
    return v  # type: ignore[return-value]


def _rows(path: str, value: Any, limit: int, what: str, unit: str, row=tuple) -> list:
    """The items of the list ``value`` (each made a ``row``), at most ``limit`` ``unit``."""
    try:
        rows = [row(p) for p in itertools.islice(value, limit + 1)]
    except TypeError:
        raise SceneError(f"{path} must be a list of {what}, got {value!r}") from None
    if len(rows) > limit:
        raise SceneError(f"{path} holds more than {limit} {unit}")
    return rows


def _points(width: int, lo: float = 0.0, hi: float = 1.0, what: str = ""):
    """A list of points ``(x, y1, ...)``: x any finite number (increasing), the rest in [lo, hi]."""

    def check(path: str, value: Any) -> tuple:
        rows = _rows(path, value, MAX_POINTS, f"{what} points", "points")
        out = []
        for i, row in enumerate(rows):
            if len(row) != width:
                raise SceneError(f"{path}[{i}] must be {what}, got {row!r}")
            x = _number()(f"{path}[{i}][0]", row[0])
            ys = [_number(lo, hi)(f"{path}[{i}][{j + 1}]", y) for j, y in enumerate(row[1:])]
            out.append((x, *ys))
        xs = [p[0] for p in out]
        if any(b < a for a, b in zip(xs, xs[1:], strict=False)):
            raise SceneError(f"{path} must be sorted by value, got {xs}")
        return tuple(out)

    return check


def _check(fn) -> dict[str, Any]:
    return {"check": fn}


class _Section:
    """Base of the observable sections: validated, notifying attribute assignment."""

    _section: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            setattr(self, f.name, getattr(self, f.name))

    def __setattr__(self, name: str, value: Any) -> None:
        fields = {f.name: f for f in dataclasses.fields(self)}  # type: ignore[arg-type]
        if name not in fields:
            if name.startswith("_"):
                object.__setattr__(self, name, value)
                return
            raise SceneError(f"{self._section} has no field {name!r}; fields: {', '.join(fields)}")
        check = fields[name].metadata.get("check")
        if check is not None:
            value = check(f"{self._section}.{name}", value)
        unchanged = name in self.__dict__ and self.__dict__[name] == value
        object.__setattr__(self, name, value)
        owner = self.__dict__.get("_owner")
        if owner is not None and not unchanged:
            owner._notify(f"{self._section}.{name}")

    def to_dict(self) -> dict[str, Any]:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}  # type: ignore[arg-type]

    @classmethod
    def from_dict(cls, data: dict[str, Any]):
        if not isinstance(data, dict):
            raise SceneError(f"{cls._section} must be a mapping, got {data!r}")
        names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        unknown = sorted(set(data) - names)
        if unknown:
            raise SceneError(
                f"unknown {cls._section} field(s) {', '.join(unknown)}; "
                f"known: {', '.join(sorted(names))}"
            )
        return cls(**data)

    def __repr__(self) -> str:
        rows = [(f.name, getattr(self, f.name)) for f in dataclasses.fields(self)]  # type: ignore[arg-type]
        width = max(len(n) for n, _ in rows)
        body = "\n".join(f"  {n + ':':<{width + 1}} {_short(v)}" for n, v in rows)
        return f"{type(self).__name__}\n{body}"


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple) and value and isinstance(value[0], tuple):
        pts = ", ".join("(" + ", ".join(f"{x:g}" for x in p) + ")" for p in value)
        return f"[{pts}]"
    if isinstance(value, tuple):
        return "(" + ", ".join(f"{x:g}" if isinstance(x, float) else repr(x) for x in value) + ")"
    return repr(value)


@dataclasses.dataclass(repr=False)
class Focus(_Section):
    """The focus isosurface, shaded as a surface over the context.

    Attributes
    ----------
    enabled : bool
        Draw the focus surface; off renders VTK's plain composite of the context.
    iso : float
        Isovalue in data units (HU for CT). Outside the data range only the context is drawn.
    color : (r, g, b) in [0, 1]
        Surface colour (Phong and cel).
    opacity : float in (0, 1]
        1 ends each ray at the surface; below 1 the ray continues behind it. Only the first
        crossing along a ray is the focus: behind it the context transfer function applies.
    shading : {"phong", "tone", "cel"}
        Phong; tone after Gooch (thesis Eq 3.4: surfaces facing the light take ``warm``);
        cel with ``bands`` levels (Eq 3.9) and an outline where ``|N.V| < outline``.
    ambient, diffuse, specular, shininess : float
        Phong coefficients (cel uses ambient and diffuse). The light is the scene's
        ``lighting`` section.
    warm, cool : (r, g, b)
        Tone shading colours.
    bands : int
        Number of cel levels n (1–16).
    outline : float in [0, 1)
        Cel outline where ``|N.V|`` is below this; 0 turns it off.
    outline_color : (r, g, b)
        Cel outline colour.
    bisection : int
        Most refinement steps for each hit between the last two samples (0–32, default 10):
        bisection steps, or secant steps; 0 takes the first sample past the isovalue.
    refinement : {"secant", "bisection"}
        How the hit is refined. "secant" (default): regula falsi with the Illinois modification,
        started from the straight line through the two samples; it stays inside their bracket
        and takes a bisection step when it stalls. "bisection": the thesis's method, one halving
        per fetch. A feature switch: changing it rebuilds the shader. The ``render`` benchmark
        chose the default: with the tolerance below it matches 10 bisection steps' depth error
        (≈ 0.001 voxel) in 1–4 fetches, where bisection at a 4-voxel step needs 8.
    refine_tolerance : float in [0, 1]
        Refinement stops early once the hit is known to this many voxels (bisection: half the
        bracket; secant: the bracket or its last move); default 0.01, a fifth of the 0.05-voxel
        accuracy goal; 0 always runs all ``bisection`` steps (the thesis's behaviour).

    Examples
    --------
    >>> scene = Scene()
    >>> scene.focus.iso, scene.focus.shading = 300.0, "tone"
    >>> scene.focus.iso
    300.0
    """

    _section: ClassVar[str] = "focus"

    enabled: bool = dataclasses.field(default=True, metadata=_check(_flag))
    iso: float = dataclasses.field(default=0.0, metadata=_check(_number()))
    color: Color = dataclasses.field(default=(0.93, 0.89, 0.80), metadata=_check(_color))
    opacity: float = dataclasses.field(
        default=1.0, metadata=_check(_number(0.0, 1.0, lo_open=True))
    )
    shading: str = dataclasses.field(default="phong", metadata=_check(_choice(*SHADING_MODELS)))
    ambient: float = dataclasses.field(default=0.15, metadata=_check(_number(0.0, 1.0)))
    diffuse: float = dataclasses.field(default=0.75, metadata=_check(_number(0.0, 1.0)))
    specular: float = dataclasses.field(default=0.25, metadata=_check(_number(0.0, 1.0)))
    shininess: float = dataclasses.field(default=24.0, metadata=_check(_number(1.0, 256.0)))
    warm: Color = dataclasses.field(default=(0.95, 0.75, 0.40), metadata=_check(_color))
    cool: Color = dataclasses.field(default=(0.25, 0.35, 0.70), metadata=_check(_color))
    bands: int = dataclasses.field(default=4, metadata=_check(_integer(1, 16)))
    outline: float = dataclasses.field(default=0.25, metadata=_check(_number(0.0, 0.99)))
    outline_color: Color = dataclasses.field(default=(0.0, 0.0, 0.0), metadata=_check(_color))
    bisection: int = dataclasses.field(default=10, metadata=_check(_integer(0, 32)))
    refinement: str = dataclasses.field(
        default="secant", metadata=_check(_choice(*REFINEMENT_METHODS))
    )
    refine_tolerance: float = dataclasses.field(default=0.01, metadata=_check(_number(0.0, 1.0)))
    gradient: str = dataclasses.field(
        default="central", metadata=_check(_choice(*GRADIENT_ESTIMATORS))
    )


@dataclasses.dataclass(repr=False)
class Context(_Section):
    """The semi-transparent context: a 1-D transfer function in data units.

    Attributes
    ----------
    color_points : list of (value, r, g, b)
        Colour transfer function, sorted by value.
    opacity_points : list of (value, alpha)
        Opacity per unit distance (1 mm, VTK's convention), sorted by value.
    opacity_scale : float >= 0
        Multiplies each context sample's opacity (after VTK's correction for the ray step),
        clamped at 1; 1 keeps the transfer function. A uniform: no shader rebuild.
    desaturation : float in [0, 1]
        Mixes each context colour towards its grey (Rec. 709 luma); 1 is grey. A uniform.
    gradient_opacity : list of (gradient magnitude, factor)
        Optional gradient-magnitude opacity modulation (data units per mm); empty turns it off.
        This uses VTK's own per-sample gradient and costs several times a plain frame.

    Examples
    --------
    >>> scene = Scene.from_preset("ct-bone")
    >>> scene.context.opacity_scale = 0.5        # half as opaque; a uniform
    >>> len(scene.context.opacity_points) > 1
    True
    """

    _section: ClassVar[str] = "context"

    color_points: tuple = dataclasses.field(
        default=((-1000.0, 0.0, 0.0, 0.0), (0.0, 0.75, 0.45, 0.35), (400.0, 0.95, 0.85, 0.75)),
        metadata=_check(_points(4, what="(value, r, g, b)")),
    )
    opacity_points: tuple = dataclasses.field(
        default=((-1000.0, 0.0), (-200.0, 0.0), (100.0, 0.03), (400.0, 0.0)),
        metadata=_check(_points(2, what="(value, alpha)")),
    )
    opacity_scale: float = dataclasses.field(default=1.0, metadata=_check(_number(0.0, 100.0)))
    desaturation: float = dataclasses.field(default=0.0, metadata=_check(_number(0.0, 1.0)))
    gradient_opacity: tuple = dataclasses.field(
        default=(), metadata=_check(_points(2, 0.0, 1.0, what="(magnitude, factor)"))
    )


@dataclasses.dataclass(repr=False)
class Sampling(_Section):
    """The ray step.

    Attributes
    ----------
    step : float
        Distance between samples in voxels of the smallest spacing (0.05–16, default 0.5).
    jitter : bool
        Offset each ray's start randomly (VTK's jittering) to trade banding for noise.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.sampling.step = 0.25             # a quarter of the finest voxel spacing
    """

    _section: ClassVar[str] = "sampling"

    step: float = dataclasses.field(default=0.5, metadata=_check(_number(0.05, 16.0)))
    jitter: bool = dataclasses.field(default=False, metadata=_check(_flag))


def _frame(path: str, value: Any) -> tuple:
    if not isinstance(value, (list, tuple)) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    ):
        raise SceneError(f"{path} must be [] or [x, y, z, radius], got {_short(value)}")
    try:
        return check_frame(value)
    except ValueError as exc:
        raise SceneError(str(exc).replace("camera.frame", path)) from None


@dataclasses.dataclass(repr=False)
class SceneCamera(_Section, Camera):
    """:class:`fcvr_vtk.camera.Camera` with validated, observed fields (see ``Camera``).

    Examples
    --------
    >>> scene = Scene()
    >>> scene.camera.azimuth = 90.0            # observed: a plotter's camera follows
    """

    _section: ClassVar[str] = "camera"

    azimuth: float = dataclasses.field(default=0.0, metadata=_check(_number()))
    elevation: float = dataclasses.field(default=0.0, metadata=_check(_number()))
    zoom: float = dataclasses.field(
        default=1.0, metadata=_check(_number(0.0, 1000.0, lo_open=True))
    )
    parallel: bool = dataclasses.field(default=False, metadata=_check(_flag))
    frame: tuple = dataclasses.field(default=(), metadata=_check(_frame))
    roll: float = dataclasses.field(default=0.0, metadata=_check(_number()))

    def __post_init__(self) -> None:  # the field checks replace Camera's
        _Section.__post_init__(self)


@dataclasses.dataclass(repr=False)
class Lines(_Section):
    """Object-space line drawings over the image (extracted by :mod:`fcvr_vtk.lines`).

    Attributes
    ----------
    contours, suggestive : bool
        Draw contours / suggestive contours (both off by default).
    mode : {"full", "interactive", "auto"}
        Extraction mode: every line; only near the previous frame's lines (cheaper while the
        camera moves a little on smooth shapes); or full when the camera rests and, while it
        moves, interactive where its views cost clearly less than full ones (the window times
        both: on real scans, whose lines lie near almost every face, they cost more).
    color : (r, g, b)
        Line colour.
    width : float
        Line width in pixels (0.5–20).
    min_angle_deg : float
        Suggestive contours: minimum angle (degrees) between the view vector and the tangent
        plane (DeCarlo et al.'s θ_c); the same default as :func:`fcvr_vtk.lines.extract_lines`.
    min_strength : float
        Suggestive contours: minimum dimensionless strength D_w κ_r · ℓ² (t_d), ℓ half the
        volume's diagonal; the same default as :func:`fcvr_vtk.lines.extract_lines`.
    depth_tolerance : float
        Voxels by which a line may lie behind the focus surface and still show. On top of it the
        renderer adds the depth the surface spans across ``width`` pixels (a slope-scaled offset),
        so silhouettes drawn on the surface, where it is seen edge-on, are not hidden by it.
    antialias : bool
        Anti-alias the line layer (FXAA over the frame the lines are drawn in; on by default).
    fade : bool
        Fade suggestive contours in with their strength, from transparent at ``min_strength``
        to opaque at twice it (DeCarlo et al. 2003); off by default.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.lines.contours, scene.lines.suggestive = True, True
    >>> scene.lines.width = 1.5
    """

    _section: ClassVar[str] = "lines"

    contours: bool = dataclasses.field(default=False, metadata=_check(_flag))
    suggestive: bool = dataclasses.field(default=False, metadata=_check(_flag))
    mode: str = dataclasses.field(default="auto", metadata=_check(_choice(*LINE_MODES)))
    color: Color = dataclasses.field(default=(0.0, 0.0, 0.0), metadata=_check(_color))
    width: float = dataclasses.field(default=2.0, metadata=_check(_number(0.5, 20.0)))
    min_angle_deg: float = dataclasses.field(default=5.0, metadata=_check(_number(0.0, 90.0)))
    min_strength: float = dataclasses.field(default=2.0, metadata=_check(_number(0.0)))
    depth_tolerance: float = dataclasses.field(default=1.0, metadata=_check(_number(0.0, 16.0)))
    antialias: bool = dataclasses.field(default=True, metadata=_check(_flag))
    fade: bool = dataclasses.field(default=False, metadata=_check(_flag))


def _dilation(path: str, value: Any) -> int:
    k = _integer(0, 15)(path, value)
    if k % 2 == 0 and k != 0:
        raise SceneError(f"{path} must be 0 or an odd filter size (3, 5, 7, ...), got {k}")
    return k


@dataclasses.dataclass(repr=False)
class TimeCritical(_Section):
    """Time-critical sampling (thesis §4.2): the ray step, then the image resolution, follow the
    measured frame time so that frames arrive at ``target_fps`` (see
    :mod:`fcvr_vtk.sampling.controller`).

    Attributes
    ----------
    interactive : bool
        Hold the target while the user interacts (drag, wheel); when the interaction ends the
        next frame is at full quality (``sampling.step``, full resolution). On by default.
    still : bool
        Hold the target for every frame, still ones included (off by default: a still frame
        is rendered at ``sampling.step``).
    target_fps : float
        Frames per second to hold (0.1–120, default 10).
    coarsest_step : float
        The coarsest ray step in voxels the controller may use (the minimum rate); its finest
        is ``sampling.step``.
    min_resolution : float
        The smallest fraction of the full image size per axis, used only at the coarsest step
        (0.1–1; 0.25 renders a quarter of the width and height and scales it up).
    gain : float
        The fraction of Eq 4.1's correction applied per frame, in log space (1: the thesis's
        undamped rule; smaller is steadier and slower to follow).

    Examples
    --------
    >>> scene = Scene()
    >>> scene.time_critical.target_fps = 10.0
    """

    _section: ClassVar[str] = "time_critical"

    interactive: bool = dataclasses.field(default=True, metadata=_check(_flag))
    still: bool = dataclasses.field(default=False, metadata=_check(_flag))
    target_fps: float = dataclasses.field(default=10.0, metadata=_check(_number(0.1, 120.0)))
    coarsest_step: float = dataclasses.field(default=6.0, metadata=_check(_number(0.05, 16.0)))
    min_resolution: float = dataclasses.field(
        default=0.25, metadata=_check(_number(0.1, 1.0))
    )
    gain: float = dataclasses.field(default=0.7, metadata=_check(_number(0.05, 1.0)))


@dataclasses.dataclass(repr=False)
class Adaptive(_Section):
    """Image-space adaptive sampling (thesis §4.3): rays through the pixels that mattered in the
    previous frame march at the high rate, the others at ``1 / ratio`` of it.

    Attributes
    ----------
    enabled : bool
        A feature switch (the shader code is absent when off); off by default.
    threshold : float
        A pixel is important when its final alpha exceeded this (default 0.05, Table 4.3);
        focus-surface pixels always do.
    dilation : int
        The importance map is dilated by a k × k filter (0: none; 3, 5, 7 as in §4.3.1.4).
    ratio : float
        High rate / low rate (2–16, default 4).
    correction : {"loop", "off"}
        "loop": a low-rate ray whose alpha reaches ``threshold`` goes back one sample and
        continues at the high rate (Algorithm 1); "off": it stays at the low rate.
    motion : bool
        Adapt the dilation to the camera motion (beyond the thesis, its §6.2.1): none while
        zooming out, stretched along the image motion while rotating or panning.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.adaptive.enabled = True
    """

    _section: ClassVar[str] = "adaptive"

    enabled: bool = dataclasses.field(default=False, metadata=_check(_flag))
    threshold: float = dataclasses.field(
        default=0.05, metadata=_check(_number(0.0, 1.0, lo_open=True))
    )
    dilation: int = dataclasses.field(default=5, metadata=_check(_dilation))
    ratio: float = dataclasses.field(default=4.0, metadata=_check(_number(2.0, 16.0)))
    correction: str = dataclasses.field(
        default="loop", metadata=_check(_choice(*CORRECTION_MODES))
    )
    motion: bool = dataclasses.field(default=True, metadata=_check(_flag))
def light_direction(left_of_vertical_deg: float, above_horizontal_deg: float) -> Color:
    """The eye-space direction towards a light seen ``left_of_vertical_deg`` to the left of the
    image's vertical and raised ``above_horizontal_deg`` above the line of sight (the horizontal
    of a viewer looking straight ahead): tilt and slant as perception studies give them."""
    tilt, slant = math.radians(left_of_vertical_deg), math.radians(above_horizontal_deg)
    return (
        -math.sin(slant) * math.sin(tilt),
        math.sin(slant) * math.cos(tilt),
        math.cos(slant),
    )


#: the thesis's light (§5.5.2): 16.7° left of vertical, 26.6° above horizontal, the position
#: found best for perceiving shape [O'Shea, Banks, Agrawala 2008]
DEFAULT_LIGHT = light_direction(16.7, 26.6)


@dataclasses.dataclass(repr=False)
class Lighting(_Section):
    """The one light of the scene, ray-cast shadows on the focus, ambient occlusion in the context.

    The focus shading, its shadows and the context's ambient occlusion all use this light.

    Attributes
    ----------
    light : {"directional", "point"}
        A directional light shines along ``direction`` from infinitely far; a point light sits
        ``distance`` mm from the volume's centre in that direction (and moves with the camera).
    direction : (x, y, z)
        Towards the light in eye coordinates (x right, y up, z towards the viewer); the default
        is :data:`DEFAULT_LIGHT`. See :func:`light_direction` for angles.
    distance : float
        Point light: mm from the centre of the volume's box (0 puts it at the centre).
    shadows : bool
        Cast one shadow ray from each focus hit towards the light (thesis §5.3). A feature
        switch: off, the shader has no shadow code.
    shadow_step : float
        Shadow-ray step in voxels of the smallest spacing (0.05–16).
    shadow_quality : float in [0, 1]
        Adaptive sampling (§5.3.1): the shadow ray steps 8 times finer while the value it samples
        is within this fraction of the data range of the isovalue; 0 never refines, 1 always.
    shadow_jitter : bool
        Start each shadow ray a random fraction of its first step from the hit (§5.3.2), a
        fixed pattern per pixel (no flicker from frame to frame).
    shadow_jitter_animated : bool
        Draw a new jitter pattern every frame (noise that averages out over frames).
    shadow_transition : int
        Smooth shadow transitions (§5.3.3): the shadow ray continues through occluders and counts
        the times it enters the focus surface; the light falls by 1/N per entry, full shadow at N
        (1–64; 1 gives hard shadows).
    shadow_box_exit : bool
        Early termination: stop the shadow ray at the nearer of the light and the exit of the
        volume's box (default). False marches to a point light only (the plain shadow ray, for
        comparisons; a directional light always stops at the box).
    ao : bool
        Ambient occlusion of the context samples (thesis §5.2). A feature switch.
    ao_neighbours : {6, 26}
        6: the face neighbours (the fetches of a central-difference gradient, thesis Listing B.7);
        26: the full 3×3×3 neighbourhood, slower and smoother (the benchmark's reference).
    ao_radius : float
        Distance of the neighbours in voxels (1–8); 1 is the gradient's neighbourhood.
    ao_darkening : float in [0, 1]
        How much an occluded sample darkens: its colour times 1 − darkening × occlusion.
    ao_opacity : float in [0, 1]
        How far an occluded sample's opacity moves towards its most opaque neighbour's (so the
        transparent side of a boundary shows as a dark rim); 0 keeps the opacity.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.lighting.shadows, scene.lighting.ao = True, True
    """

    _section: ClassVar[str] = "lighting"

    light: str = dataclasses.field(default="directional", metadata=_check(_choice(*LIGHT_TYPES)))
    direction: Color = dataclasses.field(default=DEFAULT_LIGHT, metadata=_check(_direction))
    distance: float = dataclasses.field(default=500.0, metadata=_check(_number(0.0, 1.0e6)))
    shadows: bool = dataclasses.field(default=False, metadata=_check(_flag))
    shadow_step: float = dataclasses.field(default=1.0, metadata=_check(_number(0.05, 16.0)))
    shadow_quality: float = dataclasses.field(default=0.05, metadata=_check(_number(0.0, 1.0)))
    shadow_jitter: bool = dataclasses.field(default=True, metadata=_check(_flag))
    shadow_jitter_animated: bool = dataclasses.field(default=False, metadata=_check(_flag))
    shadow_transition: int = dataclasses.field(default=1, metadata=_check(_integer(1, 64)))
    shadow_box_exit: bool = dataclasses.field(default=True, metadata=_check(_flag))
    ao: bool = dataclasses.field(default=False, metadata=_check(_flag))
    ao_neighbours: int = dataclasses.field(
        default=6, metadata=_check(_one_of_ints(*AO_NEIGHBOURHOODS))
    )
    ao_radius: float = dataclasses.field(default=1.0, metadata=_check(_number(1.0, 8.0)))
    ao_darkening: float = dataclasses.field(default=0.6, metadata=_check(_number(0.0, 1.0)))
    ao_opacity: float = dataclasses.field(default=0.3, metadata=_check(_number(0.0, 1.0)))


def _text(path: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise SceneError(f"{path} must be a non-empty string, got {value!r}")
    return value


@dataclasses.dataclass(repr=False)
class Style(_Section):
    """Image-space NPR (thesis §3.2.2): edge lines from the focus, abstraction of the context.

    A named style (:mod:`fcvr_vtk.styles`) sets these fields and some of ``lines`` and
    ``focus``; any of them can be changed afterwards. Thresholds are for images in [0, 1].

    Attributes
    ----------
    name : str
        The style this section started from (e.g. ``"DoG / Suggestive contours"``); a label,
        editing the fields does not change it.
    edges : {"none", "sobel", "dog", "canny"}
        The edge detector run on the focus-diffuse layer (no specular highlights, §3.3.4.1);
        its lines are drawn in ``edge_color`` on the focus.
    edge_color : (r, g, b)
        Colour of the image-space lines.
    sobel_threshold : float
        Sobel edges: ``sqrt(Sx² + Sy²)`` above this (the magnitude reaches 4·√2 at a black to
        white step).
    dog_sigma, dog_threshold : float
        DoG edges: ``|G_σ − G_1.6σ|`` at or above ``dog_threshold``, σ in pixels.
    canny_sigma, canny_low, canny_high : float
        Canny: blur σ in pixels, hysteresis thresholds on the Sobel magnitude of the blurred
        image (scikit-image's units); a ``canny_high`` below ``canny_low`` acts as ``canny_low``.
    canny_hysteresis : bool
        Trace weak edges from strong ones (True); False keeps only the maxima at or above
        ``canny_high`` (the thesis's GPU version).
    kuwahara_radius : int
        Kuwahara abstraction of the context with quadrants of ``(r+1)²`` pixels; 0 is off.
    saturation : float in [0, 1]
        Saturation variation of the context: HSV saturation times this; 1 is off.
    order : {"lines-last", "lines-under-context"}
        Compositing order: focus → context → lines (the thesis's choice, Fig 3.13: the lines
        are never hidden), or focus → lines → context (the context in front covers them;
        costs one more volume pass).
    ridges : bool
        Object-space ridge and valley lines on the focus (§3.2.3.2), from the principal
        curvatures κ1 ≥ κ2 of the geometry tensor (Eq 3.5–3.8). A feature switch (shader
        rebuild); the curvature costs 6 gradients per hit pixel.
    ridge_threshold, valley_threshold : float
        1/mm: a ridge where κ1 > ``ridge_threshold``, a valley where κ2 < −``valley_threshold``
        (a sphere of radius r has κ = 1/r).
    ridge_color, valley_color : (r, g, b)
        Their colours.
    volumetric_contours : bool
        The context style of Csébfalvi et al. (Eq 3.10–3.12): each context sample's opacity
        becomes ramp(|∇f|; a, b) × (1 − |N·V|)^c, its colour stays the transfer function's. A
        feature switch; a gradient per sample (several times a plain frame).
    contour_a, contour_b : float
        Gradient magnitudes (data units per mm): below a a sample is no boundary (opacity 0),
        above b fully one; linear between.
    contour_c : float
        The silhouette exponent c: larger draws thinner contours.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.style.edges = "canny"            # or apply_style(scene, "Canny")
    >>> scene.style.active
    True
    """

    _section: ClassVar[str] = "style"

    name: str = dataclasses.field(default="No style", metadata=_check(_text))
    edges: str = dataclasses.field(default="none", metadata=_check(_choice(*EDGE_FILTERS)))
    edge_color: Color = dataclasses.field(default=(0.0, 0.0, 0.0), metadata=_check(_color))
    sobel_threshold: float = dataclasses.field(default=0.5, metadata=_check(_number(0.0, 8.0)))
    dog_sigma: float = dataclasses.field(default=1.0, metadata=_check(_number(0.3, 16.0)))
    dog_threshold: float = dataclasses.field(default=0.01, metadata=_check(_number(0.0, 1.0)))
    canny_sigma: float = dataclasses.field(default=1.4, metadata=_check(_number(0.3, 16.0)))
    canny_low: float = dataclasses.field(default=0.1, metadata=_check(_number(0.0, 8.0)))
    canny_high: float = dataclasses.field(default=0.2, metadata=_check(_number(0.0, 8.0)))
    canny_hysteresis: bool = dataclasses.field(default=True, metadata=_check(_flag))
    kuwahara_radius: int = dataclasses.field(default=0, metadata=_check(_integer(0, 16)))
    saturation: float = dataclasses.field(default=1.0, metadata=_check(_number(0.0, 1.0)))
    order: str = dataclasses.field(default="lines-last", metadata=_check(_choice(*LINE_ORDERS)))
    ridges: bool = dataclasses.field(default=False, metadata=_check(_flag))
    ridge_threshold: float = dataclasses.field(default=0.3, metadata=_check(_number(0.0)))
    valley_threshold: float = dataclasses.field(default=0.2, metadata=_check(_number(0.0)))
    ridge_color: Color = dataclasses.field(default=(0.05, 0.05, 0.05), metadata=_check(_color))
    valley_color: Color = dataclasses.field(default=(0.15, 0.25, 0.6), metadata=_check(_color))
    volumetric_contours: bool = dataclasses.field(default=False, metadata=_check(_flag))
    contour_a: float = dataclasses.field(default=10.0, metadata=_check(_number(0.0)))
    contour_b: float = dataclasses.field(default=100.0, metadata=_check(_number(0.0)))
    contour_c: float = dataclasses.field(default=2.0, metadata=_check(_number(0.0, 64.0)))

    @property
    def active(self) -> bool:
        """Anything to do in image space (False: the frame is drawn as without a style)."""
        return self.edges != "none" or self.abstracts

    @property
    def abstracts(self) -> bool:
        """An abstraction filter is on (Kuwahara or saturation variation)."""
        return self.kuwahara_radius > 0 or self.saturation < 1.0


REGION_KINDS = ("none", "sphere", "box", "mask", "lens")
#: most clip planes besides the cropping box
MAX_CLIP_PLANES = 4


def _positive_vector(path: str, value: Any) -> Color:
    v = _vector(path, value, 3, None, None)
    for i, x in enumerate(v):
        if not x > 0:
            raise SceneError(f"{path}[{i}] must be > 0, got {x:g}")
    return v  # type: ignore[return-value]


def _point(path: str, value: Any) -> Color:
    return _vector(path, value, 3, None, None)  # type: ignore[return-value]


def _labels(path: str, value: Any) -> tuple[int, ...]:
    items = _rows(path, value, 256, "integer labels", "labels", row=lambda x: x)
    check = _integer(-(2**31), 2**31 - 1)
    return tuple(sorted({check(f"{path}[{i}]", x) for i, x in enumerate(items)}))


def _lens_center(path: str, value: Any) -> tuple[float, float]:
    return _vector(path, value, 2, 0.0, 1.0)  # type: ignore[return-value]


def _mask_path(path: str, value: Any) -> str:
    if not isinstance(value, str):
        raise SceneError(f"{path} must be a file path (a string), got {value!r}")
    return value


@dataclasses.dataclass(repr=False)
class Region(_Section):
    """The focus region (thesis §4.3.1.2; ClearView's lens): the focus isosurface is drawn only
    inside it; outside, the isovalue's crossings are context like any other sample.

    Attributes
    ----------
    kind : {"none", "sphere", "box", "mask", "lens"}
        A feature switch (its code is absent from the shader for "none"). "sphere" and "box"
        are in world coordinates (LPS mm, as everywhere in the API), "box" axis-aligned in
        LPS; "mask" is a label image on the volume's grid (``mask``); "lens" a circle on the
        screen.
    center : (x, y, z)
        Sphere or box centre, LPS mm.
    radius : float > 0
        Sphere radius, mm.
    size : (sx, sy, sz) > 0
        Box side lengths along L, P, S, mm.
    mask : str
        The label image file (any format :func:`fcvr_vtk.load` reads) on the volume's grid.
    labels : list of int
        The mask labels that make the region; empty: every non-zero voxel.
    lens_center : (x, y) in [0, 1]
        Lens centre as a fraction of the viewport, x to the right, y downwards (row 0 on top).
    lens_radius : float in (0, 1]
        Lens radius as a fraction of the viewport height.
    falloff : float >= 0
        Width of the smooth border inside the region's boundary: mm for sphere, box and mask,
        a fraction of the lens radius for the lens. Across it the focus fades from opaque to
        absent (its opacity times a smoothstep weight); 0 is a sharp border. A uniform.
    context_opacity : float in [0, 1]
        The context's opacity scale inside the region (the see-through lens: 0 hides the
        context in the region, 1 keeps it), faded with the same weight. Below 1 it costs a
        region test per context sample.
    importance : bool
        With adaptive sampling, the rays that meet the region march at the high rate.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.region.kind = "sphere"           # a feature switch: the region's code is added
    >>> scene.region.center = (10.0, -40.0, 25.0)
    >>> scene.region.radius, scene.region.falloff = 30.0, 5.0   # uniforms
    >>> Scene.from_json(scene.to_json()).region.radius
    30.0
    """

    _section: ClassVar[str] = "region"

    kind: str = dataclasses.field(default="none", metadata=_check(_choice(*REGION_KINDS)))
    center: Color = dataclasses.field(default=(0.0, 0.0, 0.0), metadata=_check(_point))
    radius: float = dataclasses.field(
        default=50.0, metadata=_check(_number(0.0, 1e6, lo_open=True))
    )
    size: Color = dataclasses.field(default=(100.0, 100.0, 100.0), metadata=_check(_positive_vector))
    mask: str = dataclasses.field(default="", metadata=_check(_mask_path))
    labels: tuple = dataclasses.field(default=(), metadata=_check(_labels))
    lens_center: tuple = dataclasses.field(default=(0.5, 0.5), metadata=_check(_lens_center))
    lens_radius: float = dataclasses.field(
        default=0.25, metadata=_check(_number(0.0, 1.0, lo_open=True))
    )
    falloff: float = dataclasses.field(default=0.0, metadata=_check(_number(0.0, 1e6)))
    context_opacity: float = dataclasses.field(default=1.0, metadata=_check(_number(0.0, 1.0)))
    importance: bool = dataclasses.field(default=True, metadata=_check(_flag))

    @property
    def enabled(self) -> bool:
        return self.kind != "none"


def _planes(path: str, value: Any) -> tuple:
    rows = _rows(path, value, MAX_CLIP_PLANES, "planes (x, y, z, nx, ny, nz)", "planes")
    out = []
    for i, row in enumerate(rows):
        v = _vector(f"{path}[{i}]", row, 6, None, None)
        if math.hypot(*v[3:]) < 1e-9:
            raise SceneError(f"{path}[{i}] must have a non-zero normal, got {v[3:]}")
        out.append(v)
    return tuple(out)


@dataclasses.dataclass(repr=False)
class Clip(_Section):
    """Cropping and clipping (Slicer's ROI box, VTK's clip planes), applied alike to the
    context, the focus, its shadows and the lines: what is cut away is not there at all.

    Attributes
    ----------
    crop : bool
        Keep only what lies inside the box ``crop_center`` ± ``crop_size`` / 2 (axis-aligned in
        LPS mm). A feature switch, like the number of planes; the box and planes are uniforms.
    crop_center : (x, y, z)
        Box centre, LPS mm.
    crop_size : (sx, sy, sz) > 0
        Box side lengths, mm.
    planes : list of (x, y, z, nx, ny, nz)
        Up to :data:`MAX_CLIP_PLANES` planes, each a point and a normal in LPS mm; the side the
        normal points to is kept.

    Examples
    --------
    >>> scene = Scene()
    >>> scene.clip.crop = True                   # keep x <= 0 (the patient's right half)
    >>> scene.clip.crop_center, scene.clip.crop_size = (-250.0, 0.0, 0.0), (500.0, 1e3, 1e3)
    >>> scene.clip.planes = [(0.0, 0.0, 10.0, 0.0, 0.0, -1.0)]   # and z <= 10
    >>> scene.clip.enabled
    True
    """

    _section: ClassVar[str] = "clip"

    crop: bool = dataclasses.field(default=False, metadata=_check(_flag))
    crop_center: Color = dataclasses.field(default=(0.0, 0.0, 0.0), metadata=_check(_point))
    crop_size: Color = dataclasses.field(
        default=(500.0, 500.0, 500.0), metadata=_check(_positive_vector)
    )
    planes: tuple = dataclasses.field(default=(), metadata=_check(_planes))

    @property
    def enabled(self) -> bool:
        return self.crop or bool(self.planes)


_SECTIONS: dict[str, type[_Section]] = {
    "focus": Focus,
    "context": Context,
    "sampling": Sampling,
    "camera": SceneCamera,
    "lines": Lines,
    "time_critical": TimeCritical,
    "adaptive": Adaptive,
    "lighting": Lighting,
    "style": Style,
    "region": Region,
    "clip": Clip,
}


def _light_to_lighting(data: dict[str, Any]) -> dict[str, Any]:
    """Version 1 -> 2: ``focus.light_direction`` became ``lighting.direction``."""
    focus = data.get("focus")
    if isinstance(focus, dict) and "light_direction" in focus:
        focus = dict(focus)
        lighting = dict(data.get("lighting", {}))
        lighting["direction"] = focus.pop("light_direction")
        data = {**data, "focus": focus, "lighting": lighting}
    return data


def _unchanged(data: dict[str, Any]) -> dict[str, Any]:
    """Versions 2 -> 3 (the ``style`` section was added), 3 -> 4 (``lines.antialias`` and
    ``lines.fade`` were added), 4 -> 5 (the ``region`` and ``clip`` sections were added) and
    5 -> 6 (``camera.frame`` was added) and 6 -> 7 (``camera.roll`` was added): a scene without
    them has their defaults ("No style"; anti-aliased lines, no fade; no focus region, nothing
    cut away; the volume's box framed; the head up), so the dict is unchanged."""
    return data


#: version v -> the function that turns a version-v scene dict into a version v + 1 one
_MIGRATIONS: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {
    1: _light_to_lighting,
    2: _unchanged,
    3: _unchanged,
    4: _unchanged,
    5: _unchanged,
    6: _unchanged,
}


class Scene:
    """A focus + context scene: ``focus``, ``context``, ``sampling``, ``camera``, ``lines``,
    ``time_critical``, ``adaptive``, ``lighting``, ``style``, ``region``, ``clip``.

    Sections may be given as section objects or as dicts of their fields.

    Examples
    --------
    >>> scene = Scene.from_preset("ct-bone")
    >>> scene.focus.iso = 300.0
    >>> scene.focus.shading = "tone"
    >>> Scene.from_json(scene.to_json()).focus.iso
    300.0
    """

    focus: Focus
    context: Context
    sampling: Sampling
    camera: SceneCamera
    lines: Lines
    time_critical: TimeCritical
    adaptive: Adaptive
    lighting: Lighting
    style: Style
    region: Region
    clip: Clip

    def __init__(
        self,
        focus: Focus | dict | None = None,
        context: Context | dict | None = None,
        sampling: Sampling | dict | None = None,
        camera: Camera | dict | None = None,
        lines: Lines | dict | None = None,
        time_critical: TimeCritical | dict | None = None,
        adaptive: Adaptive | dict | None = None,
        lighting: Lighting | dict | None = None,
        style: Style | dict | None = None,
        region: Region | dict | None = None,
        clip: Clip | dict | None = None,
    ) -> None:
        object.__setattr__(self, "_observers", [])
        object.__setattr__(self, "_muted", False)
        given = {
            "focus": focus,
            "context": context,
            "sampling": sampling,
            "camera": camera,
            "lines": lines,
            "time_critical": time_critical,
            "adaptive": adaptive,
            "lighting": lighting,
            "style": style,
            "region": region,
            "clip": clip,
        }
        for name, value in given.items():
            setattr(self, name, _SECTIONS[name]() if value is None else value)

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in _SECTIONS:
            raise SceneError(f"a scene has no section {name!r}; sections: {', '.join(_SECTIONS)}")
        cls = _SECTIONS[name]
        if isinstance(value, dict):
            value = cls.from_dict(value)
        elif name == "camera" and isinstance(value, Camera) and not isinstance(value, SceneCamera):
            value = SceneCamera(**dataclasses.asdict(value))
        if not isinstance(value, cls):
            raise SceneError(
                f"scene.{name} must be a {cls.__name__} or a dict, got {type(value).__name__}"
            )
        old = self.__dict__.get(name)
        if old is not None and old is not value:
            old._owner = None
        if value.__dict__.get("_owner") not in (None, self):
            value = cls.from_dict(value.to_dict())  # a section belongs to one scene
        value._owner = self
        object.__setattr__(self, name, value)
        if old is not None:
            self._notify(name)

    # -- observation ---------------------------------------------------------------------------
    def observe(self, callback: Observer) -> Callable[[], None]:
        """Call ``callback(path)`` after every change; returns a function that stops it."""
        self._observers.append(callback)

        def stop() -> None:
            if callback in self._observers:
                self._observers.remove(callback)

        return stop

    def _notify(self, path: str) -> None:
        if self._muted:
            return
        for callback in list(self._observers):
            callback(path)

    # -- (de)serialisation ---------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"version": SCENE_VERSION}
        out.update({name: getattr(self, name).to_dict() for name in _SECTIONS})
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scene:
        if not isinstance(data, dict):
            raise SceneError(f"a scene must be a mapping, got {type(data).__name__}")
        version = data.get("version", SCENE_VERSION)
        if not isinstance(version, int) or version > SCENE_VERSION or version < 1:
            raise SceneError(
                f"scene version {version!r} is not supported "
                f"(this fcvr-vtk reads up to {SCENE_VERSION})"
            )
        for old in range(version, SCENE_VERSION):
            data = _MIGRATIONS[old](data)
        unknown = sorted(set(data) - set(_SECTIONS) - {"version"})
        if unknown:
            raise SceneError(
                f"unknown scene section(s) {', '.join(unknown)}; known: {', '.join(_SECTIONS)}"
            )
        return cls(**{name: data[name] for name in _SECTIONS if name in data})

    def to_json(self, indent: int | None = 1) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_json(cls, text: str | bytes) -> Scene:
        try:
            data = parse_json(text)
        except FcvrError as exc:
            raise SceneError(f"a scene file must be JSON: {exc}") from None
        return cls.from_dict(data)

    @classmethod
    def from_file(cls, path: str | Path) -> Scene:
        """The scene in a JSON file, read defensively (see the module docstring); a
        :class:`~fcvr_vtk.errors.FcvrError` naming the file says what is wrong."""
        data = read_json_file(path, MAX_SCENE_BYTES)
        try:
            return cls.from_dict(data)
        except SceneError as exc:
            raise SceneError(f"{path}: {exc}") from None

    def copy(self) -> Scene:
        """An independent copy with no observers."""
        return Scene.from_dict(self.to_dict())

    def update(self, data: dict[str, Any]) -> None:
        """Set fields from a nested dict (``{"focus": {"iso": 300}}``); each change notifies."""
        for name, fields in data.items():
            if name == "version":
                continue
            if name not in _SECTIONS:
                raise SceneError(f"unknown scene section {name!r}; known: {', '.join(_SECTIONS)}")
            section = getattr(self, name)
            if not isinstance(fields, dict):
                raise SceneError(f"scene.{name} must be a mapping, got {fields!r}")
            for key, value in fields.items():
                setattr(section, key, value)

    def update_from(self, other: Scene, keep_camera: bool = False) -> None:
        """Take a copy of every section of ``other`` (not the camera when ``keep_camera``);
        observers are told once, with the path ``""``."""
        object.__setattr__(self, "_muted", True)
        try:
            for name in _SECTIONS:
                if not (keep_camera and name == "camera"):
                    setattr(self, name, _SECTIONS[name].from_dict(getattr(other, name).to_dict()))
        finally:
            object.__setattr__(self, "_muted", False)
        self._notify("")

    @classmethod
    def from_preset(cls, name: str) -> Scene:
        """The scene of the named preset (see :func:`fcvr_vtk.presets.preset_names`)."""
        from .presets import preset

        scene = cls()
        scene.update(preset(name))
        return scene

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and self.to_dict() == other.to_dict()

    def __repr__(self) -> str:
        parts = [f"Scene (version {SCENE_VERSION})"]
        for name in _SECTIONS:
            body = repr(getattr(self, name)).split("\n", 1)[1]
            parts.append(f"{name}:\n" + "\n".join("  " + line for line in body.splitlines()))
        return "\n".join(parts)

"""The focus + context volume: VTK's GPU ray-cast mapper with our shader replacements.

:class:`FocusContextVolume` owns the ``vtkVolume``, its mapper, property and shader
replacements for one :class:`~fcvr_vtk.volume.Volume` and one :class:`~fcvr_vtk.scene.Scene`.
It observes the scene and applies each change the cheapest way:

- focus colours, isovalue, opacity, Phong/tone/cel parameters, refinement steps and tolerance,
  context opacity scale and desaturation: uniforms only (the scale's and the desaturation's
  code is compiled in when they leave 1 and 0, and out when they return: one rebuild each);
- the light, shadow and ambient-occlusion parameters: uniforms only;
- the focus region's and the clipping's shapes, falloff and see-through opacity: uniforms; the
  region's kind, clipping on/off and see-through on/off: new replacements;
- focus on/off, shading model, gradient estimator, refinement method, shadows and ambient
  occlusion on/off, ridge/valley lines and volumetric contours on/off: new replacements (a
  shader rebuild);
- context transfer-function points: new transfer functions. VTK regenerates the shader source
  (its rebuild test compares the property's MTime, which includes the functions', with the
  build time) but the source is unchanged, so its shader cache returns the same compiled
  program: no GLSL compile, about 2 ms; the new tables are texture uploads;
- sampling step / jitter: mapper settings (VTK rebuilds the shader);
- lines drawn over the image (:attr:`overlay_lines`) on or off: a shader rebuild;
- time-critical and adaptive sampling: the per-ray step code is in the shader while a
  time-critical keeper is attached (:attr:`step_control`) or adaptive sampling is on; the
  frame's step (:attr:`step_scale`) and the adaptive parameters are uniforms.

If the assembled shader fails to compile, the volume falls back to VTK's plain composite
rendering and says so in :attr:`warnings`; the caller re-renders (see :meth:`check_compile`).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

from ..errors import FcvrError
from ..region import RegionMask, load_mask
from ..scene import Scene
from ..volume import Volume
from . import shader_assembly as sa
from .transfer import apply_context
from .region_uniforms import set_region_uniforms
from .upload import upload_image

__all__ = ["FocusContextVolume", "SceneHolder"]

log = logging.getLogger(__name__)

# an isovalue no ray reaches: used when the focus isovalue lies outside the data
_UNREACHABLE = 3.0e38


class FocusContextVolume:
    """The renderable focus + context volume (attach :attr:`actor` to any ``vtkRenderer``).

    Parameters
    ----------
    volume : Volume
        The scan; shared with VTK without a copy unless it holds non-finite voxels.
    scene : Scene
        Observed: every change is applied before the next render. Assign :attr:`scene` to
        switch to another scene.

    Attributes
    ----------
    actor : vtkVolume
        Add it to a renderer (``renderer.AddVolume(fcv.actor)``).
    on_change : list of callables
        Called with the dotted path after each applied scene change (e.g. to re-render).

    Examples
    --------
    >>> import fcvr_vtk as fc
    >>> from vtkmodules.vtkRenderingCore import vtkRenderer
    >>> fcv = FocusContextVolume(fc.load(fc.sample_path("engine")), fc.Scene())
    >>> renderer = vtkRenderer()
    >>> renderer.AddVolume(fcv.actor)
    >>> fcv.close()
    """

    def __init__(self, volume: Volume, scene: Scene) -> None:
        from vtkmodules.vtkCommonCore import vtkCommand, vtkInformation
        from vtkmodules.vtkRenderingCore import vtkVolume, vtkVolumeProperty
        from vtkmodules.vtkRenderingOpenGL2 import vtkOpenGLActor
        from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

        self.volume = volume
        image, self._fixed_warnings = upload_image(volume)
        if min(volume.dimensions) < 2:
            self._fixed_warnings.append(
                f"the volume is one voxel thick ({'x'.join(map(str, volume.dimensions))}): "
                "a ray caster needs at least two samples across, so nothing is drawn"
            )
        self._scene_warnings: list[str] = []
        self._region_warnings: list[str] = []
        #: the mask of a mask region (None for other regions or when it cannot be used)
        self.region_mask: RegionMask | None = None
        self._mask_unit = 0
        self._mask_box = ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
        self.on_change: list[Callable[[str], None]] = []

        self.mapper = vtkOpenGLGPUVolumeRayCastMapper()
        self.mapper.SetInputData(image)
        self.mapper.SetBlendModeToComposite()
        self.mapper.SetAutoAdjustSampleDistances(0)
        self.mapper.SetLockSampleDistanceToInputSpacing(0)
        self.property = vtkVolumeProperty()
        self.property.SetInterpolationTypeToLinear()
        self.property.ShadeOff()
        self.actor = vtkVolume()
        self.actor.SetMapper(self.mapper)
        self.actor.SetProperty(self.property)
        # let the shader's gl_FragDepth (the focus depth) reach the depth buffer
        keys = vtkInformation()
        keys.Set(vtkOpenGLActor.GLDepthMaskOverride(), 1)
        self.actor.SetPropertyKeys(keys)

        self._min_spacing = min(volume.spacing)
        self._features: sa.ShaderFeatures | None = None
        self._context: dict | None = None
        self._layer_mode = sa.LAYER_FINAL
        #: the focus-diffuse layer writes the exact hit depth (False: the depth of the final
        #: image, pushed behind the surface for the line overlay; see :meth:`layer_mode`)
        self.exact_layer_depth = True
        #: the focus-diffuse layer is drawn over the depth buffer of the same frame's final pass
        #: (the style pass): it keeps that depth, and its rays that met no focus there end at
        #: once (a uniform, see :func:`~fcvr_vtk.render.shader_assembly.uniforms`), except with
        #: adaptive sampling, whose rays change their step on the way
        self.layer_from_depth = False
        #: compile the principal-curvature layer (``LAYER_CURVATURE``) in; a feature switch
        self.curvature_layer = False
        #: the curvature layer writes ``0.5 + 0.5 κ · curvature_scale`` (κ in 1/mm)
        self.curvature_scale = 1.0
        self._depth_bias_mm = 0.0
        self.fallback = False
        self._compile_failed = False
        self._renders = 0
        self._shader_updates = 0
        self._step_control = False
        self._overlay_lines = False
        self._step_scale = 1.0
        self.adaptive_view = 0
        self.importance_unit = 0
        self.recast = False
        self.mapper.AddObserver("ErrorEvent", self._on_error)
        self.mapper.AddObserver(vtkCommand.VolumeMapperRenderStartEvent, self._on_render_start)
        self.mapper.AddObserver(vtkCommand.UpdateShaderEvent, self._on_shader_update)

        self._scene: Scene | None = None
        self._stop_observing: Callable[[], None] | None = None
        self.scene = scene

    # -- scene ------------------------------------------------------------------------------
    @property
    def scene(self) -> Scene:
        assert self._scene is not None
        return self._scene

    @scene.setter
    def scene(self, scene: Scene) -> None:
        if self._stop_observing is not None:
            self._stop_observing()
        self._scene = scene
        self._stop_observing = scene.observe(self._on_scene_change)
        self.sync()

    def _on_scene_change(self, path: str) -> None:
        self.sync()
        for callback in list(self.on_change):
            callback(path)

    def sync(self) -> None:
        """Bring the VTK objects up to date with the scene, touching only what differs."""
        scene = self.scene
        # the depth of the focus wherever it lies: for the line overlay's depth test, and for the
        # style pass's focus-diffuse layer (edges also where the context hides the focus)
        edges = scene.style.edges != "none"
        lines = self._overlay_lines or scene.lines.contours or scene.lines.suggestive or edges
        region = self._region_kind()
        features = sa.ShaderFeatures(
            context=not self.fallback,
            opacity_scale=scene.context.opacity_scale != 1.0,
            desaturation=scene.context.desaturation != 0.0,
            focus=scene.focus.enabled and not self.fallback,
            seek_through_context=lines,
            shading=scene.focus.shading,
            gradient=scene.focus.gradient,
            refinement=scene.focus.refinement,
            step_control=(self._step_control or scene.adaptive.enabled) and not self.fallback,
            adaptive=scene.adaptive.enabled and not self.fallback,
            shadows=scene.lighting.shadows and scene.focus.enabled and not self.fallback,
            ao=scene.lighting.ao and not self.fallback,
            ridges=scene.style.ridges,
            curvature_layer=self.curvature_layer,
            volumetric_contours=scene.style.volumetric_contours and not self.fallback,
            region=region if not self.fallback else "none",
            see_through=region != "none" and scene.region.context_opacity < 1.0,
            clip=scene.clip.enabled and not self.fallback,
        )
        if features != self._features:
            sa.install(self.actor.GetShaderProperty(), sa.replacements(features))
            self._features = features
        baked = self.fallback  # VTK's plain shader has no uniforms for the adjustments
        context = scene.context.to_dict()
        if not baked:
            del context["opacity_scale"], context["desaturation"]
        context["baked"] = baked
        if context != self._context:
            apply_context(self.property, scene.context, baked)
            self._context = context
        distance = scene.sampling.step * self._min_spacing
        if not math.isclose(self.mapper.GetSampleDistance(), distance, rel_tol=1e-6):
            self.mapper.SetSampleDistance(distance)
        if bool(self.mapper.GetUseJittering()) != scene.sampling.jitter:
            self.mapper.SetUseJittering(int(scene.sampling.jitter))
        self._depth_bias_mm = scene.lines.depth_tolerance * self._min_spacing
        self._set_uniforms()

    def _region_kind(self) -> str:
        """The region's kind to compile in; loads a mask region's mask ("none", with a
        warning, when it cannot be used)."""
        region = self.scene.region
        self._region_warnings = []
        self.region_mask = None
        if region.kind != "mask":
            return region.kind
        try:
            self.region_mask = load_mask(region, self.volume)
        except FcvrError as exc:
            self._region_warnings.append(f"{exc}: the focus region is off")
            return "none"
        return "mask"

    def set_mask_unit(self, unit: int) -> None:
        """The texture unit of the mask region's distance field (see ``region_mask.py``)."""
        if unit != self._mask_unit:
            self._mask_unit = int(unit)
            self._set_uniforms()

    def set_mask_box(self, lo, hi) -> None:
        """The texture-coordinate box of the mask's inside voxels (adaptive importance)."""
        self._mask_box = (tuple(lo), tuple(hi))
        self._set_uniforms()

    def _set_uniforms(self) -> None:
        focus = self.scene.focus
        lo, hi = self.volume.value_range
        self._scene_warnings = []
        iso = focus.iso
        if focus.enabled and not (lo < iso <= hi):
            where = (
                f"lies outside the data range [{lo:g}, {hi:g}]"
                if math.isfinite(lo)
                else "cannot be reached: the volume has no finite voxel"
            )
            self._scene_warnings.append(
                f"the focus isovalue {iso:g} {where}: only the context is drawn"
            )
            iso = _UNREACHABLE
        assert self._features is not None
        # a layer pass ends its rays that met no focus at once when the depth is there wherever
        # the focus lies and the rays keep one step along their way (no adaptive sampling)
        kept = 0
        if self.layer_from_depth:
            early = self._features.seek_through_context and not self._features.adaptive
            kept = 2 if early else 1
        exact = self._layer_mode == sa.LAYER_FOCUS_DIFFUSE and self.exact_layer_depth
        bias = 0.0 if exact else self._depth_bias_mm
        slope = 0.0 if exact else self.scene.lines.width
        values = sa.uniforms(
            focus,
            self.scene.context,
            self.scene.style,
            iso,
            bias,
            slope,
            self._layer_mode,
            self.curvature_scale,
            kept,
        )
        values.update(sa.lighting_uniforms(self.scene.lighting, self._min_spacing, self._renders))
        values.update(
            sa.sampling_uniforms(
                self._features,
                self._step_scale,
                self.scene.adaptive,
                self.adaptive_view,
                self.importance_unit,
                self.recast,
            )
        )
        custom = self.actor.GetShaderProperty().GetFragmentCustomUniforms()
        for name in sa.SAMPLING_UNIFORMS:
            if name not in values:
                custom.RemoveUniform(name)
        sa.set_uniforms(custom, values)
        set_region_uniforms(
            custom, self._features, self.scene.region, self.scene.clip, self._mask_unit,
            self._mask_box,
        )

    # -- per-ray step (time-critical and adaptive sampling) -----------------------------------
    @property
    def step_control(self) -> bool:
        """The per-ray step code is in the shader even without adaptive sampling (set by a
        time-critical keeper; a feature switch: changing it rebuilds the shader)."""
        return self._step_control

    @step_control.setter
    def step_control(self, on: bool) -> None:
        self._step_control = bool(on)
        self.sync()

    @property
    def overlay_lines(self) -> bool:
        """Lines are drawn over the image (set by the line overlay's owner). While they are, or
        while the scene's ``lines`` section turns a kind on or its style has edges (the style
        pass's focus-diffuse layer starts at that depth), rays keep seeking the focus after
        their context saturated, so that the depth buffer the lines are tested against holds the
        focus wherever it lies; otherwise a ray ends where its context saturates, as in VTK.
        A feature switch: a change that switches the seek rebuilds the shader."""
        return self._overlay_lines

    @overlay_lines.setter
    def overlay_lines(self, on: bool) -> None:
        if bool(on) != self._overlay_lines:
            self._overlay_lines = bool(on)
            self.sync()

    @property
    def step_scale(self) -> float:
        """This frame's ray step as a multiple of ``sampling.step`` (1 at full quality); a
        uniform. Has no effect without :attr:`step_control` or adaptive sampling."""
        return self._step_scale

    @step_scale.setter
    def step_scale(self, scale: float) -> None:
        if not (scale > 0 and math.isfinite(scale)):
            raise ValueError(f"step_scale must be a positive number, got {scale}")
        self._step_scale = float(scale)
        self._set_uniforms()

    def set_adaptive_state(
        self, view: int | None = None, importance_unit: int | None = None, recast: bool | None = None
    ) -> None:
        """Uniforms of adaptive sampling (None keeps a value): the diagnostics mode (1: the
        per-ray sampling class), the importance map's texture unit, and the recast pass of the
        check-after-the-loop variant."""
        if view is not None:
            self.adaptive_view = int(view)
        if importance_unit is not None:
            self.importance_unit = int(importance_unit)
        if recast is not None:
            self.recast = bool(recast)
        self._set_uniforms()

    # -- layers -----------------------------------------------------------------------------
    @property
    def layer_mode(self) -> int:
        """What the next render writes: ``LAYER_FINAL`` (default), ``LAYER_FOCUS_DIFFUSE``
        (the focus only, diffusely lit; exact depth while :attr:`exact_layer_depth`),
        ``LAYER_DEPTH_ONLY`` (no colour; the focus depth for the line layer),
        ``LAYER_CONTEXT_FRONT`` (the context in front of the focus, the focus left out) or
        ``LAYER_CURVATURE`` (κ1, κ2 in red and green; needs :attr:`curvature_layer`). A
        uniform: switching never rebuilds the shader."""
        return self._layer_mode

    @layer_mode.setter
    def layer_mode(self, mode: int) -> None:
        self._layer_mode = mode
        self._set_uniforms()

    # -- diagnostics ------------------------------------------------------------------------
    @property
    def focus_active(self) -> bool:
        """The focus code is in the shader (enabled, compiled, no fallback)."""
        return bool(self._features and self._features.focus)

    @property
    def warnings(self) -> list[str]:
        """Messages for the user about the current rendering (empty when all is well)."""
        return self._fixed_warnings + self._scene_warnings + self._region_warnings

    @property
    def shader_builds(self) -> int:
        """Shader (re)builds so far: VTK skips ``UpdateShaderEvent`` on the frames it rebuilds."""
        return self._renders - self._shader_updates

    def check_compile(self) -> bool:
        """After a render: if the shader failed to compile, fall back to plain composite.

        Returns True when the caller must render again (the fallback shader is new).
        """
        if not self._compile_failed:
            return False
        self._compile_failed = False
        if self.fallback:
            return False
        self.fallback = True
        message = (
            "the focus + context shader failed to compile on this OpenGL driver; "
            "showing VTK's plain composite rendering of the context instead"
        )
        self._fixed_warnings.append(message)
        log.warning(message)
        self.sync()
        return True

    def _on_error(self, _obj, _event) -> None:
        self._compile_failed = True

    def _on_render_start(self, _obj, _event) -> None:
        self._renders += 1
        if self.scene.lighting.shadow_jitter_animated:  # a new shadow-jitter pattern per frame
            self._set_uniforms()

    def _on_shader_update(self, _obj, _event) -> None:
        self._shader_updates += 1

    def close(self) -> None:
        """Stop observing the scene."""
        if self._stop_observing is not None:
            self._stop_observing()
            self._stop_observing = None


class SceneHolder:
    """Base of the objects that render one :class:`FocusContextVolume` (offscreen renderer,
    plotter handle): ``scene`` reads and replaces the observed scene."""

    focus_context: FocusContextVolume

    @property
    def scene(self) -> Scene:
        return self.focus_context.scene

    @scene.setter
    def scene(self, scene: Scene) -> None:
        self.focus_context.scene = scene
        self._scene_replaced()

    def _scene_replaced(self) -> None:
        """Called after ``scene`` was assigned (the scene's own changes are observed)."""

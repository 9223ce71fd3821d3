"""Assemble the focus + context fragment-shader replacements from ``glsl_replacements/``.

The GLSL lives in snippet files, one per feature and VTK template tag (package ``fcvr_glsl``).
:func:`replacements` picks the snippets a :class:`ShaderFeatures` needs; everything continuous
(isovalue, colours, opacities, refinement steps and tolerance, ...) is a uniform
(:func:`uniforms`), so only a change of :class:`ShaderFeatures` rebuilds the shader.

Tag replacements are applied with VTK's ``replaceFirst=True`` (on the raw template, before VTK's
own substitutions) and keep the tag text, so VTK's default code for the tag is still inserted
— before our code (``position="after"``) or after it (``"before"``). One ``"post"`` replacement
edits VTK's generated sample fetch so that the sample loop fetches each sample once (the focus
test and VTK's compositing share it; measured 1.2-1.3x -> 0.95-1.0x of plain composite); two
more apply the context opacity scale and desaturation to VTK's per-sample opacity and colour,
each only while it is not the identity (scale 1, desaturation 0): the per-sample ``pow`` of the
scale, even behind a uniform test, cost 1.26-1.33x of plain composite where the scale was 1
(llvmpipe evaluates both sides of the test). Moving a slider off the identity compiles the
edit in once; further moves are uniforms. Should a VTK version word those lines differently,
the shared fetch silently does not apply (the shader stays correct, only slower) and the
context edits would be lost: ``tests/test_render_basic.py`` checks the generated source for all
three.
"""

from __future__ import annotations

import dataclasses
from functools import cache
from importlib import resources
from typing import Literal

__all__ = [
    "ShaderFeatures",
    "Replacement",
    "read_snippet",
    "replacements",
    "install",
    "uniforms",
    "sampling_uniforms",
    "lighting_uniforms",
    "set_uniforms",
]


@dataclasses.dataclass(frozen=True)
class ShaderFeatures:
    """The switches that change the shader's code (any other parameter is a uniform).

    ``context`` False means VTK's own shader, untouched (the compile-failure fallback); with it
    True the context opacity scale and desaturation are uniforms. ``focus`` adds the isosurface,
    its hit refined by ``refinement`` (``refine_<method>_dec.glsl``). ``step_control`` adds the
    per-ray step (``fc_stepScale``, for time-critical sampling) with the context opacity
    corrected for it; ``adaptive`` (which needs ``step_control``) adds image-space adaptive
    sampling with its correction and diagnostics. ``opacity_scale`` and ``desaturation`` add
    the context's opacity scale and desaturation (the scene's values are not 1 and 0).
    ``seek_through_context`` keeps a ray seeking the focus after its context saturated, without
    compositing (``focus_saturation.glsl``): the focus depth the line overlay is tested
    against, wherever the focus lies (only while lines are drawn). ``shadows`` adds the
    focus's shadow ray
    (``shadow_ray_dec.glsl``, else ``shadow_none_dec.glsl``). ``ao`` adds the context's
    ambient occlusion (``context_ao_dec.glsl``).
    ``ridges`` draws ridge and valley lines on the focus from its principal curvatures,
    ``curvature_layer`` adds the curvature read-back layer; ``volumetric_contours`` replaces each
    context sample's opacity by Csébfalvi's contour opacity (a gradient per sample: several
    times a plain frame).
    ``region`` is the focus region's kind (``region_<kind>_dec.glsl``; "none": every crossing
    is focus), ``see_through`` lowers the context's opacity inside it (a region test per
    context sample); ``clip`` adds the cropping box and clip planes (a test per sample, also on
    the shadow rays). Off, their hooks in the focus code are constant and fold away.
    """

    context: bool = True
    opacity_scale: bool = False
    desaturation: bool = False
    focus: bool = True
    seek_through_context: bool = False
    shading: str = "phong"
    gradient: str = "central"
    refinement: str = "secant"
    step_control: bool = False
    adaptive: bool = False
    shadows: bool = False
    ao: bool = False
    ridges: bool = False
    curvature_layer: bool = False
    volumetric_contours: bool = False
    region: str = "none"
    see_through: bool = False
    clip: bool = False


@dataclasses.dataclass(frozen=True)
class Replacement:
    """``tag`` is a template tag without ``//VTK::`` (e.g. ``"Shading::Impl"``), or for
    ``position="post"`` the exact text of VTK's generated shader that ``code`` replaces."""

    tag: str
    code: str
    position: Literal["before", "after", "post"]

    @property
    def tag_text(self) -> str:
        return self.tag if self.position == "post" else f"//VTK::{self.tag}"

    @property
    def text(self) -> str:
        if self.position == "before":
            return f"{self.code}\n{self.tag_text}"
        if self.position == "after":
            return f"{self.tag_text}\n{self.code}"
        return self.code


@cache
def _read(name: str) -> str:
    return (resources.files("fcvr_glsl") / name).read_text(encoding="utf-8")


def read_snippet(name: str) -> str:
    """The text of snippet file ``name`` (e.g. ``"focus_impl.glsl"``)."""
    return _read(name)


def _post(name: str) -> Replacement:
    """The edit of VTK's generated text in ``<name>_vtk.glsl`` into ``<name>.glsl``."""
    return Replacement(
        read_snippet(f"{name}_vtk.glsl").strip(), read_snippet(f"{name}.glsl").strip(), "post"
    )


def replacements(features: ShaderFeatures) -> list[Replacement]:
    """The replacements for ``features``; none at all for VTK's plain shader (the fallback)."""
    if not features.context:
        return []
    if features.adaptive and not features.step_control:
        raise ValueError("adaptive sampling needs step_control")
    declarations = ["context_dec.glsl"]
    opacity = _post("context_opacity")  # VTK's opacity line -> the scaled one
    if features.step_control:
        declarations.append("step_dec.glsl")
        opacity = dataclasses.replace(opacity, code=read_snippet("context_opacity_step.glsl").strip())
    elif not features.opacity_scale:
        opacity = dataclasses.replace(opacity, code=opacity.tag)  # VTK's own
    # snippets sharing a tag go into one replacement (VTK keeps one per tag), in this order
    init, impl, exit_ = [], [], []
    focus_dec = features.focus or features.volumetric_contours
    region_dec = _region_declarations(features, focus_dec or features.ao)
    declarations += region_dec
    if "world_dec.glsl" in region_dec:
        init.append("world_init.glsl")
    if features.clip:
        init.append("clip_init.glsl")
    if features.see_through and features.region != "none":
        code = opacity.code + "\n" + read_snippet("region_see_through.glsl").strip()
        opacity = dataclasses.replace(opacity, code=code)
    if focus_dec:
        declarations += ["focus_dec.glsl", f"gradient_{features.gradient}_dec.glsl"]
    if features.volumetric_contours:
        # the sample's opacity (scaled, step-corrected as without contours) is the contour's
        declarations.append("volumetric_contours_dec.glsl")
        init.append("contours_init.glsl")
        code = opacity.code.replace("computeOpacity(scalar)", "fc_contourOpacity(g_dataPos)")
        opacity = dataclasses.replace(opacity, code=code)
    reps = [opacity] if opacity.code != opacity.tag else []
    if features.desaturation:
        declarations.append("context_desaturation_dec.glsl")
        reps.append(_post("context_color"))
    if features.step_control:
        init.append("step_init.glsl")
    if features.adaptive:
        declarations.append("adaptive_dec.glsl")
        init.append("adaptive_init.glsl")
        if features.region != "none":
            init.append("region_adaptive_init.glsl")
        impl.append("adaptive_correct_impl.glsl")
        reps.append(_post("adaptive_sampler"))
    if features.ao:
        declarations.append("context_ao_dec.glsl")
        reps.append(_post("context_ao"))
    if features.clip:  # after the adaptive correction, which may move the sample
        impl.append("clip_impl.glsl")
    if features.focus:
        if features.ridges or features.curvature_layer:
            declarations.append("curvature_dec.glsl")
        hit = "ridges" if features.ridges else "curvature" if features.curvature_layer else "none"
        declarations += [
            f"refine_{features.refinement}_dec.glsl",
            "light_dec.glsl",
            "shadow_ray_dec.glsl" if features.shadows else "shadow_none_dec.glsl",
            f"shade_{features.shading}_dec.glsl",
            "focus_hit_dec.glsl",
            f"style_hit_{hit}_dec.glsl",
        ]
        if features.region != "none":
            init.append("region_init.glsl")
        init.append("focus_init.glsl")
        impl.append("focus_impl.glsl")
        if features.adaptive:
            exit_.append("adaptive_focus_exit.glsl")
        if features.seek_through_context:
            declarations.append("focus_hold_dec.glsl")
            impl.append("focus_hold_impl.glsl")
            exit_.append("focus_hold_exit.glsl")
            reps.append(
                Replacement("DepthPass::Impl", read_snippet("focus_saturation.glsl"), "before")
            )
        exit_.append("focus_exit.glsl")
        reps += [
            Replacement("DepthPass::Exit", read_snippet("focus_depth_exit.glsl"), "after"),
            _post("shared_fetch"),
        ]
    if features.adaptive:
        exit_.append("adaptive_view_exit.glsl")
    if features.region == "mask":
        reps.append(_post("region_mask_sampler"))
    for tag, names, position in (
        ("Shading::Init", init, "after"),
        ("Shading::Impl", impl, "before"),
        ("Shading::Exit", exit_, "after"),
    ):
        if names:
            reps.append(Replacement(tag, "".join(read_snippet(n) for n in names), position))
    code = "\n".join(read_snippet(name) for name in declarations)
    # helpers may call computeOpacity/computeColor: after VTK's computeRayDirection()
    return [Replacement("ComputeRayDirection::Dec", code, "after"), *reps]


def _region_declarations(features: ShaderFeatures, hooks: bool) -> list[str]:
    """The clip and focus-region snippets, declared before the focus and ambient-occlusion code
    that call them; that code (``hooks``) needs their no-op variants when they are off."""
    names = []
    region = features.region != "none"
    if features.clip or region:
        names.append("world_dec.glsl")
    if features.clip:
        names.append("clip_dec.glsl")
    elif hooks:
        names.append("clip_none_dec.glsl")
    if region:
        names += [f"region_{features.region}_dec.glsl", "region_dec.glsl"]
        if features.see_through:
            names.append("region_see_through_dec.glsl")
    elif hooks:
        names.append("region_none_dec.glsl")
    return names


def install(shader_property, reps: list[Replacement]) -> None:
    """Replace all fragment replacements of ``shader_property`` (vtkShaderProperty) by ``reps``."""
    shader_property.ClearAllFragmentShaderReplacements()
    for r in reps:
        shader_property.AddFragmentShaderReplacement(
            r.tag_text, r.position != "post", r.text, False
        )


#: values of ``fc_layerMode``: what one render of the volume writes (the final image; the
#: focus alone, diffusely lit; the focus depth alone; the context in front of the focus; the
#: principal curvatures of the focus)
LAYER_FINAL, LAYER_FOCUS_DIFFUSE, LAYER_DEPTH_ONLY, LAYER_CONTEXT_FRONT, LAYER_CURVATURE = range(5)

UniformValue = int | float | tuple[float, float, float]


def uniforms(
    focus,
    context,
    style,
    iso: float,
    depth_bias_mm: float,
    depth_slope_px: float,
    layer_mode: int,
    curvature_scale: float = 1.0,
    kept_depth: int = 0,
) -> dict[str, UniformValue]:
    """The snippets' uniforms for the scene's ``focus``, ``context`` and ``style`` sections.

    ``iso`` is the isovalue to use in data units (the caller moves it out of reach when the
    focus isovalue lies outside the data); ``depth_bias_mm`` and ``depth_slope_px`` push the
    depth written for the focus behind the surface (see ``focus_exit.glsl``); ``layer_mode`` is
    one of ``LAYER_*``; the curvature layer writes ``κ · curvature_scale`` (κ in 1/mm);
    ``kept_depth`` is for the focus-diffuse layer drawn over the depth buffer of the frame's
    final pass: 1 keeps that depth (the rays march two steps past it), 2 also ends at once the
    rays whose depth shows that they met no focus (``fc_keptDepthMissesFocus`` in
    ``focus_dec.glsl``) and starts the others a few steps before it (``fc_startNearDepth``).
    """
    return {
        "fc_iso": float(iso),
        "fc_focusColor": tuple(focus.color),
        "fc_focusOpacity": float(focus.opacity),
        "fc_refineSteps": int(focus.bisection),
        "fc_refineTolerance": float(focus.refine_tolerance),
        "fc_ambient": float(focus.ambient),
        "fc_diffuse": float(focus.diffuse),
        "fc_specular": float(focus.specular),
        "fc_shininess": float(focus.shininess),
        "fc_warm": tuple(focus.warm),
        "fc_cool": tuple(focus.cool),
        "fc_bands": int(focus.bands),
        "fc_outline": float(focus.outline),
        "fc_outlineColor": tuple(focus.outline_color),
        "fc_depthBias": float(depth_bias_mm),
        "fc_depthSlope": float(depth_slope_px),
        "fc_layerMode": int(layer_mode),
        "fc_keptDepth": int(kept_depth) if layer_mode == LAYER_FOCUS_DIFFUSE else 0,
        "fc_contextOpacityScale": float(context.opacity_scale),
        "fc_desaturation": float(context.desaturation),
        "fc_ridgeThreshold": float(style.ridge_threshold),
        "fc_valleyThreshold": float(style.valley_threshold),
        "fc_ridgeColor": tuple(style.ridge_color),
        "fc_valleyColor": tuple(style.valley_color),
        "fc_curvatureScale": float(curvature_scale),
        "fc_contourA": float(style.contour_a),
        "fc_contourB": float(style.contour_b),
        "fc_contourC": float(style.contour_c),
    }


def sampling_uniforms(
    features: ShaderFeatures,
    step_scale: float,
    adaptive,
    adaptive_view: int,
    importance_unit: int,
    recast: bool = False,
) -> dict[str, UniformValue]:
    """The uniforms of the per-ray step and adaptive snippets that ``features`` include.

    ``step_scale`` is the frame's step as a multiple of the scene's (time-critical sampling);
    ``adaptive`` the scene's :class:`~fcvr_vtk.scene.Adaptive` section; ``adaptive_view`` 1
    writes the per-ray sampling class instead of the colour; ``importance_unit`` the texture
    unit of the importance map; ``recast`` makes the frame the recast pass of the
    check-after-the-loop variant (only the rays the map marks, at the high rate).
    """
    values: dict[str, UniformValue] = {}
    if features.step_control:
        values["fc_stepScale"] = float(step_scale)
    if features.adaptive:
        values.update(
            fc_lowRatio=float(adaptive.ratio),
            fc_alphaThreshold=float(adaptive.threshold),
            fc_correction=int(adaptive.correction == "loop"),
            fc_adaptiveView=int(adaptive_view),
            fc_importance=int(importance_unit),
            fc_recast=int(recast),
        )
    return values


#: every uniform :func:`sampling_uniforms` may set (removed when their feature is off)
SAMPLING_UNIFORMS = (
    "fc_stepScale", "fc_lowRatio", "fc_alphaThreshold", "fc_correction", "fc_adaptiveView",
    "fc_importance", "fc_recast",
)


def lighting_uniforms(
    lighting, min_spacing_mm: float, frame: int
) -> dict[str, UniformValue]:
    """The uniforms of the scene's ``lighting`` section: the light, the shadow ray (steps in mm
    from ``min_spacing_mm``; its jitter seeded by ``frame`` when animated) and the occlusion."""
    return {
        "fc_lightDir": tuple(lighting.direction),
        "fc_lightPoint": int(lighting.light == "point"),
        "fc_lightDistance": float(lighting.distance),
        "fc_shadowStep": float(lighting.shadow_step * min_spacing_mm),
        # the first shadow sample half a voxel off the surface, clear of the hit's own crossing
        "fc_shadowStart": float(0.5 * min_spacing_mm),
        "fc_shadowQuality": float(lighting.shadow_quality),
        "fc_shadowJitter": int(lighting.shadow_jitter),
        "fc_shadowSeed": int(frame % 65536) if lighting.shadow_jitter_animated else 0,
        "fc_shadowRange": int(lighting.shadow_transition),
        "fc_shadowBoxExit": int(lighting.shadow_box_exit),
        "fc_aoNeighbours": int(lighting.ao_neighbours),
        "fc_aoRadius": float(lighting.ao_radius),
        "fc_aoDarkening": float(lighting.ao_darkening),
        "fc_aoOpacity": float(lighting.ao_opacity),
    }


def set_uniforms(custom_uniforms, values: dict[str, UniformValue]) -> None:
    """Write ``values`` into a ``vtkUniforms`` (int -> i, float -> f, 3-tuple -> 3f)."""
    for name, value in values.items():
        if isinstance(value, tuple):
            custom_uniforms.SetUniform3f(name, value)
        elif isinstance(value, int):
            custom_uniforms.SetUniformi(name, value)
        else:
            custom_uniforms.SetUniformf(name, value)

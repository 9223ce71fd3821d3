"""The compiled image-space chain: each fused step against the filters composed one by one,
and no kernel left to compile once the window's warm-up ran."""

from __future__ import annotations

import dataclasses

import numba
import numpy as np
import pytest

from fcvr_vtk import npr
from fcvr_vtk.npr.chain import StyleChain, stylise
from fcvr_vtk.npr.layers import composite_lines
from fcvr_vtk.scene import Scene, Style
from fcvr_vtk.styles import apply_style, style_names


def _layers(h: int = 45, w: int = 61, seed: int = 0):
    """A frame's layers: a smooth shaded disc as the focus, a noisy context, a front layer."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[:h, :w]
    disc = (yy - h / 2) ** 2 + (xx - w / 2) ** 2 < (0.3 * w) ** 2
    shade = 128 + 100 * np.sin(xx / 4.0) * np.cos(yy / 5.0)
    diffuse = np.zeros((h, w, 4), np.uint8)
    diffuse[disc, :3] = shade[disc, None].astype(np.uint8)
    diffuse[disc, 3] = 255
    final = rng.integers(0, 256, (h, w, 4)).astype(np.uint8)
    final[..., 3] = np.where(xx < 5, 0, 255)  # a transparent strip: premultiplied black
    final[xx < 5, :3] = 0
    front = (final // 3).astype(np.uint8)
    return final, diffuse, disc, disc & (xx % 7 != 0), front


def _composed(style: Style, final, visible, diffuse, focus_mask, front) -> np.ndarray:
    """The chain the slow way: each filter on its own, numpy in between."""
    abstracted = final
    if style.kuwahara_radius > 0:
        abstracted = npr.kuwahara(abstracted, style.kuwahara_radius)
    if style.saturation < 1.0:
        abstracted = npr.vary_saturation(abstracted, style.saturation)
    image = np.where(visible[..., None], final, abstracted)
    if style.edges == "none":
        return image
    grey = npr.luminance(diffuse)
    edges = {
        "sobel": lambda: npr.sobel_edges(grey, style.sobel_threshold),
        "dog": lambda: npr.dog_edges(grey, style.dog_sigma, style.dog_threshold),
        "canny": lambda: npr.canny(grey, style.canny_sigma, style.canny_low, style.canny_high),
    }[style.edges]()
    lines = npr.line_layer(edges & focus_mask, style.edge_color)
    if style.order == "lines-under-context":
        return npr.under_front(lines, image, front)
    return npr.over(lines, image)


@pytest.mark.parametrize("name", style_names())
def test_every_styles_chain_equals_its_filters_composed(name):
    scene = Scene()
    apply_style(scene, name)
    style = dataclasses.replace(scene.style, edge_color=(0.9, 0.2, 0.4))
    final, diffuse, focus_mask, visible, front = _layers()
    for order in ("lines-last", "lines-under-context"):
        style = dataclasses.replace(style, order=order)
        got = stylise(style, final, visible, diffuse, focus_mask, front)
        expected = _composed(style, final, visible, diffuse, focus_mask, front)
        assert got.dtype == np.uint8 and np.array_equal(got, expected), (name, order)


def test_the_heaviest_chain_changes_context_and_draws_lines_only_on_the_focus():
    scene = Scene()
    apply_style(scene, "DoG / Suggestive contours / Kuwahara")
    final, diffuse, focus_mask, visible, front = _layers(64, 80, seed=1)
    out = stylise(scene.style, final, visible, diffuse, focus_mask)
    lines = np.all(out == (0, 0, 0, 255), axis=-1) & ~np.all(final == (0, 0, 0, 255), axis=-1)
    assert lines.sum() > 30 and not (lines & ~focus_mask).any()
    context = ~visible
    assert np.mean(out[context] != final[context]) > 0.5  # abstracted
    assert np.array_equal(out[visible & ~lines], final[visible & ~lines])  # the focus kept


def test_a_style_chain_reuses_its_buffers_and_gives_each_frame_what_stylise_gives():
    """One StyleChain over frames of changing content, style and size (its buffers are reused
    and reallocated on a new size): every result equals a fresh stylise of that frame, also
    for a style that abstracts twice in its buffer (Kuwahara, then saturation in place)."""
    chain = StyleChain()
    both = dataclasses.replace(Style(), edges="dog", kuwahara_radius=2, saturation=0.3)
    sobel = dataclasses.replace(Style(), edges="sobel", sobel_threshold=0.3)  # no abstraction
    frames = [(both, _layers(45, 61, 0)), (sobel, _layers(45, 61, 1)),
              (both, _layers(45, 61, 2)), (both, _layers(30, 33, 3))]  # fmt: skip
    for style, (final, diffuse, focus_mask, visible, front) in frames:
        for order in ("lines-last", "lines-under-context"):
            styled = dataclasses.replace(style, order=order)
            args = (styled, final, visible, diffuse, focus_mask, front)
            got = chain(*args).copy()
            assert np.array_equal(got, _composed(*args)), (style.edges, order)
            assert np.array_equal(got, stylise(*args))


def test_dog_edges_of_a_colour_layer_are_those_of_its_luminance():
    """The DoG kernel reads an RGB(A) layer's luminance as it blurs (uint8 RGBA as packed
    words): the same edges as the luminance image, on a layer whose channels differ."""
    rng = np.random.default_rng(5)
    yy, xx = np.mgrid[:50, :70]
    layer = np.zeros((50, 70, 4), np.uint8)
    layer[..., 0] = np.where(xx < 30, 220, 20)  # red edge at x = 30
    layer[..., 1] = np.where(yy < 25, 40, 200)  # green edge at y = 25
    layer[..., 2] = np.where(xx + yy < 60, 250, 0)  # blue diagonal
    layer[..., 3] = rng.integers(0, 256, (50, 70))  # alpha is no part of the luminance
    for image in (layer, layer[..., :3], layer.astype(np.float32) / 255.0):
        grey = npr.luminance(image)
        expected = npr.dog_edges(grey, 1.0, 0.02)
        assert 50 < expected.sum() < expected.size / 2
        assert np.array_equal(npr.dog_edges(image, 1.0, 0.02), expected)
    out = np.ones((50, 70), bool)
    assert npr.dog_edges(layer, 1.0, 0.02, out=out) is out
    assert np.array_equal(out, npr.dog_edges(npr.luminance(layer), 1.0, 0.02))


def test_composite_lines_is_over_and_under_front_of_the_line_layer():
    rng = np.random.default_rng(4)
    for _ in range(3):
        front = rng.integers(0, 256, (23, 31, 4)).astype(np.uint8)
        front[..., :3] = np.minimum(front[..., :3], front[..., 3:])  # premultiplied
        image = np.maximum(rng.integers(0, 256, (23, 31, 4)), front).astype(np.uint8)
        edges, mask = rng.random((2, 23, 31)) < 0.5
        colour = tuple(rng.random(3))
        lines = npr.line_layer(edges & mask, colour)
        assert np.array_equal(composite_lines(image, edges, mask, colour), npr.over(lines, image))
        assert np.array_equal(
            composite_lines(image, edges, mask, colour, front), npr.under_front(lines, image, front)
        )


def _dispatchers() -> dict[str, int]:
    """Every numba kernel of the npr package and how many signatures it has compiled."""
    import importlib

    counts = {}
    for module in ("abstraction", "blur", "edges", "layers"):
        mod = importlib.import_module(f"fcvr_vtk.npr.{module}")
        for name, obj in vars(mod).items():
            if isinstance(obj, numba.core.registry.CPUDispatcher):
                counts[f"{module}.{name}"] = len(obj.signatures)
    return counts


def test_after_the_warm_up_no_style_compiles_a_kernel():
    from fcvr_vtk.npr.warmup import warm_up

    warm_up()
    before = _dispatchers()
    assert len(before) > 8 and before["abstraction._kuwahara_rows"] == 2  # int32, int64 sums
    final, diffuse, focus_mask, visible, front = _layers(40, 52)
    for name in style_names():
        scene = Scene()
        apply_style(scene, name)
        for order in ("lines-last", "lines-under-context"):
            for radius in (scene.style.kuwahara_radius, 12):
                style = dataclasses.replace(scene.style, order=order, kuwahara_radius=radius)
                stylise(style, final, visible, diffuse, focus_mask, front)
    assert _dispatchers() == before

"""Styles: the catalogue, the scene section, and styled renders (offscreen and in a plotter)."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk.errors import SceneError
from fcvr_vtk.scene import Scene
from fcvr_vtk.styles import apply_style, describe_style, style_names, style_scene

from conftest import sphere_distance

STUDY = [
    "No style", "Sobel", "DoG", "Canny", "Silhouettes", "Suggestive contours",
    "Sobel / Silhouettes", "DoG / Silhouettes", "Canny / Silhouettes",
    "Sobel / Suggestive contours", "DoG / Suggestive contours", "Canny / Suggestive contours",
    "DoG / Suggestive contours / Kuwahara", "Kuwahara", "Saturation variation",
]  # fmt: skip


def test_catalogue_has_the_study_styles_and_more():
    names = style_names()
    assert names[:15] == STUDY
    assert {"Thesis recommendation", "Tone shaded", "Cel shaded"} <= set(names)
    assert all(describe_style(n) for n in names)
    with pytest.raises(SceneError, match="unknown style 'Nope'; known styles: No style"):
        apply_style(Scene(), "Nope")


def test_a_style_replaces_the_previous_one_and_keeps_the_rest():
    scene = Scene()
    scene.focus.iso = 123.0
    apply_style(scene, "DoG / Suggestive contours / Kuwahara")
    assert scene.style.edges == "dog" and scene.style.kuwahara_radius > 0
    assert scene.lines.contours and scene.lines.suggestive
    seen = []
    scene.observe(seen.append)
    apply_style(scene, "Cel shaded")
    assert seen == [""]  # one notification for the whole style
    assert scene.style.edges == "none" and scene.style.kuwahara_radius == 0
    assert not scene.lines.suggestive and scene.focus.shading == "cel"
    assert scene.focus.iso == 123.0 and scene.style.name == "Cel shaded"
    # the user can change anything after choosing a style; it round-trips
    scene.style.canny_sigma = 2.0
    assert Scene.from_json(scene.to_json()) == scene


def test_style_fields_are_validated_and_old_scenes_load():
    scene = Scene()
    with pytest.raises(SceneError, match="style.edges must be one of"):
        scene.style.edges = "laplace"
    with pytest.raises(SceneError, match="style.saturation must be <= 1"):
        scene.style.saturation = 2.0
    with pytest.raises(SceneError, match="style.kuwahara_radius must be an integer"):
        scene.style.kuwahara_radius = 2.5
    old = Scene().to_dict()
    del old["style"]
    old["version"] = 1
    assert Scene.from_dict(old).style.name == "No style"


def _differing(a: np.ndarray, b: np.ndarray, level: int = 16) -> float:
    return float(np.mean(np.abs(a.astype(int) - b.astype(int)).max(axis=-1) > level))


@pytest.mark.render
def test_every_style_renders_the_ct_head(shared_data):
    """Each style gives a non-trivial image of the CT head, different from "No style"."""
    from fcvr_vtk import initial_scene
    from fcvr_vtk.io import load
    from fcvr_vtk.render import OffscreenRenderer
    from fcvr_vtk.render.scene_lines import scene_lines

    volume = load(shared_data / "ct-head-64-dicom")
    scene = initial_scene(volume)
    lines_cache: dict = {}
    images = {}
    with OffscreenRenderer(volume, scene, (128, 128)) as renderer:
        for name in style_names():
            apply_style(renderer.scene, name)
            kinds = (renderer.scene.lines.contours, renderer.scene.lines.suggestive)
            if kinds not in lines_cache:
                lines_cache[kinds] = scene_lines(volume, renderer.scene)
            renderer.set_lines(lines_cache[kinds])
            images[name] = renderer.render(layers=False).image((1.0, 1.0, 1.0))
        builds = renderer.focus_context.shader_builds
    # phong, tone, cel, ridges, volumetric contours switch shader code, and so does the seek
    # through a saturated context, on while lines are drawn (three switches in the catalogue's
    # order); image-space filters switch none
    assert builds <= 5 + 3
    plain = images["No style"]
    drawn = np.any(plain < 240, axis=-1).mean()
    assert 0.1 < drawn < 0.9, "the unstyled head is not in view"
    for name, img in images.items():
        assert np.any(img < 240, axis=-1).mean() > 0.5 * drawn, f"{name}: nearly blank"
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50, f"{name}: trivial image"
        if name != "No style":
            assert _differing(img, plain) > 0.002, f"{name} looks like No style"
    # the edge detectors differ from each other, and edges darken the focus
    for a, b in (("Sobel", "DoG"), ("DoG", "Canny"), ("Sobel", "Canny")):
        assert _differing(images[a], images[b]) > 0.002
    for name in ("Sobel", "DoG", "Canny"):
        assert images[name].mean() < plain.mean()


def _shell_scene() -> Scene:
    """The sphere as focus inside a nearly opaque green context shell (values -6..-2 mm)."""
    scene = Scene()
    scene.focus.iso = 0.0
    scene.sampling.step = 1.0
    scene.context.color_points = ((-30.0, 0.0, 1.0, 0.0), (0.0, 0.0, 1.0, 0.0))
    scene.context.opacity_points = ((-30.0, 0.0), (-7.0, 0.0), (-6.0, 1.0), (-2.0, 1.0), (-1.0, 0.0))
    scene.context.opacity_scale = 20.0
    scene.style.edges = "sobel"
    scene.style.sobel_threshold = 0.3
    scene.style.edge_color = (1.0, 0.0, 0.0)
    return scene


@pytest.mark.render
def test_blending_order_keeps_lines_over_an_opaque_context():
    """Lines last (the thesis's order): a line pixel keeps its colour though the context in
    front is opaque; lines under the context: the context hides them."""
    from fcvr_vtk.render import OffscreenRenderer

    volume = sphere_distance(48, 16.0)
    with OffscreenRenderer(volume, _shell_scene(), (96, 96)) as renderer:
        result = renderer.render(layers=True)
        last = result.rgba
        renderer.scene.style.order = "lines-under-context"
        under = renderer.render(layers=False).rgba
    red = (last[..., 0] == 255) & (last[..., 1] == 0) & (last[..., 2] == 0)
    assert red.sum() > 50, "no line pixels"
    assert result.focus_mask[red].all(), "lines are drawn only on the focus"
    # the context in front of the sphere is opaque green: under it the lines are gone
    assert np.all(under[red, 1] > 200) and np.all(under[red, 0] < 30)


@pytest.mark.render
def test_render_image_and_a_plotter_honour_the_style():
    import pyvista as pv

    from fcvr_vtk import add_focus_context, render_image

    volume = sphere_distance(48, 16.0)
    scene = _shell_scene()
    scene.context.opacity_scale = 0.05  # a faint shell: the lines show in both orders
    styled = render_image(volume, scene, (96, 96), layers=False).rgba
    plain_scene = scene.copy()
    plain_scene.style.edges = "none"
    plain = render_image(volume, plain_scene, (96, 96), layers=False).rgba
    assert _differing(styled, plain) > 0.01

    plotter = pv.Plotter(off_screen=True, window_size=(96, 96))
    handle = add_focus_context(plotter, volume, scene)
    plotter.show(auto_close=False)
    shots = [plotter.screenshot(return_img=True)]
    handle.scene.camera.azimuth = 30.0  # every frame is styled, with no shader rebuild
    shots.append(plotter.screenshot(return_img=True))
    builds = handle.focus_context.shader_builds
    handle.scene.style.edges = "none"
    shots.append(plotter.screenshot(return_img=True))
    red = lambda img: (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] < 60)  # noqa: E731
    assert red(shots[0]).sum() > 50 and red(shots[1]).sum() > 50
    assert red(shots[2]).sum() == 0
    assert builds == 1
    handle.remove()
    plotter.close()


def test_cli_lists_and_renders_styles(tmp_path, capsys):
    import matplotlib.image

    from fcvr_vtk.cli import main

    assert main(["render", "--list-styles"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert [line.split("\t")[0] for line in listed] == style_names()
    assert all(line.split("\t")[1] for line in listed)

    assert main(["render", "--sample", "ct-abdomen", "--style", "Nope", "-o", "x.png"]) == 2
    err = capsys.readouterr().err
    assert "unknown style 'Nope'" in err and "--list-styles" in err and "Traceback" not in err

    images = {}
    for style in ("No style", "Canny", "Saturation variation"):
        out = tmp_path / f"{len(images)}.png"
        args = ["render", "--sample", "ct-abdomen", "--size", "96", "96", "--step", "1"]
        assert main([*args, "--style", style, "-o", str(out)]) == 0
        images[style] = np.rint(matplotlib.image.imread(out)[..., :3] * 255).astype(np.uint8)
    assert _differing(images["Canny"], images["No style"]) > 0.005
    assert _differing(images["Saturation variation"], images["No style"], 6) > 0.005


@pytest.mark.render
def test_object_lines_stay_over_image_space_styles():
    """The line overlay draws after the styled frame, depth-tested against the focus as without
    a style (the styled frame must not cover the depth it is tested against)."""
    from fcvr_vtk.lines import extract_lines
    from fcvr_vtk.render import OffscreenRenderer

    volume = sphere_distance(48, 16.0)
    scene = _shell_scene()
    scene.context.opacity_scale = 0.05
    scene.lines.color = (0.0, 0.0, 1.0)
    scene.lines.width = 3.0
    lines = extract_lines(volume, 0.0, scene.camera, kinds=("contours",))
    blue = {}
    with OffscreenRenderer(volume, scene, (96, 96)) as renderer:
        renderer.set_lines(lines)
        for edges in ("none", "sobel", "canny"):
            renderer.scene.style.edges = edges
            rgba = renderer.render(layers=False).rgba
            blue[edges] = int(((rgba[..., 2] > 200) & (rgba[..., 0] < 60)).sum())
    assert blue["none"] > 30
    assert blue["sobel"] > 0.5 * blue["none"] and blue["canny"] > 0.5 * blue["none"]

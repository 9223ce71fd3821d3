"""Context ambient occlusion: a cavity inside a hollow shell is darker than the medium outside
it; zero weights and AO off leave the image unchanged; the focus is not occluded."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.render import OffscreenRenderer, render_image
from fcvr_vtk.scene import Scene

pytestmark = pytest.mark.render

SIZE = (96, 96)
MEDIUM, SHELL = 50.0, 150.0


def shell_volume() -> Volume:
    """A hollow shell (3 < r < 5 mm, blue) around a cavity of dim red medium (r < 3), and beside
    it, 2 mm from the shell, a ball of the same medium (r < 3); empty elsewhere; 1-mm voxels."""
    k, j, i = np.indices((32, 32, 48), dtype=np.float32)
    k, j = k - 15.5, j - 15.5
    shell_r = np.sqrt((i - 16.0) ** 2 + j * j + k * k)
    ball_r = np.sqrt((i - 26.0) ** 2 + j * j + k * k)
    a = np.zeros(i.shape, np.float32)
    a[shell_r < 3.0] = MEDIUM
    a[(shell_r > 3.0) & (shell_r < 5.0)] = SHELL
    a[ball_r < 3.0] = MEDIUM
    return Volume(a)


def shell_scene() -> Scene:
    scene = Scene()
    scene.focus.enabled = False
    scene.camera.parallel = True
    scene.camera.zoom = 2.0
    scene.sampling.step = 0.25
    # the medium is pure red, the shell pure blue: the red channel shows the medium only
    scene.context.color_points = (
        (0.0, 0.0, 0.0, 0.0),
        (MEDIUM, 1.0, 0.0, 0.0),
        (100.0, 1.0, 0.0, 0.0),
        (101.0, 0.0, 0.0, 1.0),
        (SHELL, 0.0, 0.0, 1.0),
    )
    scene.context.opacity_points = (
        (0.0, 0.0),
        (MEDIUM, 0.08),
        (100.0, 0.08),
        (101.0, 0.3),
        (SHELL, 0.3),
    )
    scene.lighting.ao_radius = 4.0
    scene.lighting.ao_darkening = 1.0
    scene.lighting.ao_opacity = 0.0
    return scene


def red(rgba: np.ndarray) -> np.ndarray:
    return rgba[..., 0].astype(float)


def test_a_cavity_inside_a_hollow_shell_is_darker_than_the_medium_outside() -> None:
    """The red channel is the medium's alone: its darkening inside the shell, occluded from
    every side, against the ball beside it, occluded from one."""
    scene = shell_scene()
    with OffscreenRenderer(shell_volume(), scene, SIZE) as r:
        plain = red(r.render(layers=False).rgba)
        scene.lighting.ao = True
        occluded = red(r.render(layers=False).rgba)
        scene.lighting.ao = False
    blue = r.render(layers=False).rgba[..., 2].astype(float)
    inside = (blue > 20) & (plain > 5)  # through the shell and its cavity
    rows, cols = np.nonzero(blue > 20)
    y, x = np.indices(plain.shape)
    scale = (cols.max() - cols.min()) / 10.0  # pixels per mm: the shell is 10 mm wide
    inside &= np.hypot(y - rows.mean(), x - cols.mean()) < 1.5 * scale
    outside = (plain > 5) & (blue <= 1)  # through the ball beside the shell only
    assert inside.sum() > 10 and outside.sum() > 50
    ratio_inside = np.median(occluded[inside] / plain[inside])
    ratio_outside = np.median(occluded[outside] / plain[outside])
    assert ratio_inside < 0.8 * ratio_outside, (ratio_inside, ratio_outside)
    assert ratio_outside < 0.99  # the ball's side facing the shell is occluded a little
    assert np.all(occluded <= plain + 1)  # occlusion only darkens (opacity weight 0)


def test_zero_weights_and_ao_off_leave_the_image_unchanged() -> None:
    scene = shell_scene()
    scene.focus.enabled = True
    scene.focus.iso = 120.0
    with OffscreenRenderer(shell_volume(), scene, SIZE) as r:
        off = r.render()
        scene.lighting.ao = True
        scene.lighting.ao_darkening = scene.lighting.ao_opacity = 0.0
        zero = r.render()
        scene.lighting.ao_darkening, scene.lighting.ao_opacity = 1.0, 0.5
        on = r.render()
    assert np.array_equal(zero.rgba, off.rgba)
    assert not np.array_equal(on.rgba, off.rgba)
    # the focus is not occluded: its own layer is the same
    assert np.array_equal(on.focus_diffuse, off.focus_diffuse)


def test_what_a_clip_plane_cuts_away_occludes_nothing() -> None:
    """A plane keeping the ball and cutting the shell away: the ball's ambient occlusion is that
    of the volume whose shell is empty, not that of the whole volume (the shell beside it)."""
    scene = shell_scene()
    scene.lighting.ao = True
    scene.clip.planes = [(22.0, 0.0, 0.0, 1.0, 0.0, 0.0)]  # keeps x >= 22 mm: the ball
    volume = shell_volume()
    cut = red(render_image(volume, scene, SIZE, layers=False).rgba)
    empty = np.array(volume.array)
    empty[..., :22] = 0.0  # [k, j, i]: the shell (i < 21) and the gap
    emptied = red(render_image(Volume(empty), scene, SIZE, layers=False).rgba)
    scene.clip.planes = []
    whole = red(render_image(volume, scene, SIZE, layers=False).rgba)
    ball = emptied > 5
    assert ball.sum() > 50
    assert np.mean(emptied[ball] - whole[ball]) > 1.0  # the shell occludes the ball's near side
    assert np.abs(cut[ball] - emptied[ball]).mean() < 0.25

"""Styles every frame of a window: the layer passes see what the final pass sees (the adaptive
importance map), and the layers of one frame agree."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import sphere_distance
from fcvr_vtk.render import OffscreenRenderer
from fcvr_vtk.render import shader_assembly as sa
from fcvr_vtk.styles import apply_style
from render_fixtures import SIZE, sphere_scene

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def volume():
    return sphere_distance(48, 16.0)


def test_every_volume_pass_of_a_styled_adaptive_frame_samples_the_importance_map(volume):
    """With adaptive sampling and an edge style the volume is drawn twice per frame (final and
    focus-diffuse): both passes have the importance texture bound on the unit the shader reads."""
    import vtk

    scene = sphere_scene(step=1.0)
    apply_style(scene, "Sobel")
    scene.adaptive.enabled = True
    with OffscreenRenderer(volume, scene, SIZE) as r:
        seen = []

        def start(*_):
            fcv = r.focus_context
            seen.append((fcv.layer_mode, r.adaptive.texture.GetTextureUnit(), fcv.importance_unit))

        r.focus_context.mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderStartEvent, start)
        for _ in range(2):
            r.render(layers=False)
        styled = r.render(layers=False).rgba.astype(int)
        seen_adaptive = list(seen)
        r.scene.adaptive.enabled = False
        plain = r.render(layers=False).rgba.astype(int)
    assert {mode for mode, _, _ in seen_adaptive} == {sa.LAYER_FINAL, sa.LAYER_FOCUS_DIFFUSE}
    assert all(unit >= 0 and unit == uniform for _, unit, uniform in seen_adaptive), seen
    # the map marks the object's pixels: the styled frame is the full-rate one there
    edges = (styled[..., :3].max(-1) == 0) & (styled[..., 3] == 255)
    assert edges.sum() > 50
    assert np.abs(styled - plain).mean() < 1.0

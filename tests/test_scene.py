"""The Scene model: validation, observation, JSON round-trip, presets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fcvr_vtk import presets
from fcvr_vtk.camera import Camera
from fcvr_vtk.errors import SceneError
from fcvr_vtk.scene import SCENE_VERSION, Focus, Scene


def test_defaults_and_sections() -> None:
    scene = Scene()
    assert scene.focus.enabled and scene.focus.bisection == 10
    assert scene.sampling.step == 0.5
    assert isinstance(scene.camera, Camera)
    assert not scene.lines.contours and not scene.lines.suggestive


def test_json_round_trip_is_versioned() -> None:
    scene = Scene.from_preset("ct-bone")
    scene.focus.shading = "cel"
    scene.camera.azimuth = 30.0
    data = json.loads(scene.to_json())
    assert data["version"] == SCENE_VERSION
    assert Scene.from_json(scene.to_json()) == scene


@pytest.mark.parametrize(
    ("section", "field", "value", "message"),
    [
        ("focus", "opacity", 0.0, "focus.opacity must be > 0"),
        ("focus", "opacity", 1.5, "focus.opacity must be <= 1"),
        ("focus", "shading", "toon", "focus.shading must be one of 'phong', 'tone', 'cel'"),
        ("focus", "color", (1, 2, 0), r"focus.color\[1\] must be <= 1"),
        ("focus", "bisection", 2.5, "focus.bisection must be an integer"),
        ("focus", "refinement", "newton", "focus.refinement must be one of 'secant', 'bisection'"),
        ("focus", "refine_tolerance", 2.0, "focus.refine_tolerance must be <= 1"),
        ("focus", "iso", float("nan"), "focus.iso must be finite"),
        ("sampling", "step", 0.0, "sampling.step must be >= 0.05"),
        ("camera", "zoom", -1.0, "camera.zoom must be > 0"),
        ("context", "opacity_points", [(10, 0.1), (0, 0.2)], "must be sorted by value"),
        ("lines", "mode", "fast", "lines.mode must be one of"),
        ("focus", "isovalue", 3.0, "focus has no field 'isovalue'"),
    ],
)
def test_validation_names_the_field(section, field, value, message) -> None:
    with pytest.raises(SceneError, match=message):
        setattr(getattr(Scene(), section), field, value)


def test_observers_get_dotted_paths() -> None:
    scene = Scene()
    seen: list[str] = []
    stop = scene.observe(seen.append)
    scene.focus.iso = 300
    scene.focus.iso = 300.0  # unchanged: no notification
    scene.camera.elevation = 10
    scene.lines.contours = True
    scene.focus = Focus(iso=5.0)
    scene.focus.iso = 6.0  # the new section notifies too
    scene.update_from(Scene.from_preset("ct-skin"), keep_camera=True)
    assert seen == ["focus.iso", "camera.elevation", "lines.contours", "focus", "focus.iso", ""]
    assert scene.camera.elevation == 10 and scene.focus.iso == -400
    stop()
    scene.focus.iso = 1.0
    assert len(seen) == 6


def test_rejected_value_does_not_notify_or_change() -> None:
    scene = Scene()
    seen: list[str] = []
    scene.observe(seen.append)
    with pytest.raises(SceneError):
        scene.focus.opacity = 2.0
    assert scene.focus.opacity == 1.0 and seen == []


def test_from_dict_refuses_unknown_keys_and_newer_versions() -> None:
    with pytest.raises(SceneError, match="unknown focus field"):
        Scene.from_dict({"focus": {"isovalue": 3}})
    with pytest.raises(SceneError, match="version 99 is not supported"):
        Scene.from_dict({"version": 99})
    with pytest.raises(SceneError, match="must be JSON"):
        Scene.from_json("{nope")


def test_presets_all_load() -> None:
    names = presets.preset_names()
    for required in ("ct-bone", "ct-skin", "ct-vessels", "mr-head"):
        assert required in names
    for name in names:
        assert Scene.from_preset(name).to_dict()["version"] == SCENE_VERSION
        assert presets.describe(name)
    with pytest.raises(SceneError, match="unknown preset"):
        Scene.from_preset("nope")


def test_repr_lists_values() -> None:
    text = repr(Scene.from_preset("ct-bone"))
    assert "focus:" in text and "iso:" in text and "220" in text and "camera:" in text


def test_version_1_scenes_load_with_their_light_moved_to_the_lighting_section() -> None:
    """Version 1 kept the light in focus.light_direction; version 2 has the lighting section."""
    old = Scene().to_dict()
    old["version"] = 1
    del old["lighting"]
    old["focus"]["light_direction"] = [0.2, 0.5, 1.0]
    scene = Scene.from_json(json.dumps(old))
    assert scene.lighting.direction == (0.2, 0.5, 1.0)
    assert not scene.lighting.shadows and not scene.lighting.ao
    assert scene.to_dict()["version"] == SCENE_VERSION
    old["focus"]["light_direction"] = [0.0, 0.0, 0.0]
    with pytest.raises(SceneError, match=r"lighting.direction must be a non-zero direction"):
        Scene.from_dict(old)
    with pytest.raises(SceneError, match=r"unknown focus field\(s\) light_direction"):
        Scene.from_dict({**Scene().to_dict(), "focus": {"light_direction": [0, 0, 1]}})


def test_the_default_light_is_the_thesis_s() -> None:
    """16.7 degrees left of vertical (in the image), 26.6 degrees above the line of sight."""
    x, y, z = Scene().lighting.direction
    assert np.isclose(np.degrees(np.arctan2(-x, y)), 16.7)
    assert np.isclose(np.degrees(np.arcsin(np.hypot(x, y))), 26.6)
    assert np.isclose(np.hypot(np.hypot(x, y), z), 1.0)

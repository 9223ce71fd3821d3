"""The region and clip sections of the scene (validation, JSON round trip, migration) and their
world-space geometry against brute-force references: the crop box and planes, the box's signed
distance, the smooth border, the lens's projection against VTK's camera, the line cutter."""

from __future__ import annotations

import json

import numpy as np
import pytest
import pyvista as pv

from fcvr_vtk.camera import Camera, to_vtk_camera, view_geometry
from fcvr_vtk.errors import SceneError
from fcvr_vtk.region import (
    clip_kept,
    clip_planes,
    cut_lines,
    fade,
    project_fractions,
    region_distance,
    region_weight,
)
from fcvr_vtk.scene import SCENE_VERSION, Clip, Region, Scene


def _edited_scene() -> Scene:
    scene = Scene()
    scene.region.kind = "box"
    scene.region.center = (1.5, -2.0, 30.0)
    scene.region.size = (10.0, 20.0, 5.0)
    scene.region.falloff = 2.5
    scene.region.context_opacity = 0.2
    scene.region.labels = [3, 1]
    scene.region.lens_center = (0.25, 0.75)
    scene.clip.crop = True
    scene.clip.crop_center = (0.0, 10.0, -5.0)
    scene.clip.crop_size = (80.0, 90.0, 100.0)
    scene.clip.planes = [(0, 0, 0, 0, 0, 1), (1, 2, 3, -1, 0.5, 0)]
    return scene


def test_region_and_clip_round_trip_through_the_scene_json(tmp_path) -> None:
    scene = _edited_scene()
    path = tmp_path / "scene.json"
    path.write_text(scene.to_json(), encoding="utf-8")
    back = Scene.from_file(path)
    assert back == scene
    assert back.region.labels == (1, 3) and back.clip.planes[1] == (1.0, 2.0, 3.0, -1.0, 0.5, 0.0)
    assert json.loads(path.read_text())["version"] == SCENE_VERSION


def test_a_version_4_scene_loads_with_no_region_and_no_clip() -> None:
    old = Scene().to_dict()
    del old["region"], old["clip"]
    old["version"] = 4
    scene = Scene.from_dict(old)
    assert scene.region.kind == "none" and not scene.clip.enabled
    assert scene.to_dict()["version"] == SCENE_VERSION


@pytest.mark.parametrize(
    "section, field, value, message",
    [
        ("region", "kind", "cylinder", "region.kind must be one of"),
        ("region", "radius", 0.0, "region.radius must be > 0"),
        ("region", "size", (1.0, -2.0, 3.0), "region.size[1] must be > 0"),
        ("region", "center", (0.0, float("nan"), 0.0), "region.center[1] must be finite"),
        ("region", "lens_center", (0.5, 1.5), "region.lens_center[1] must be <= 1"),
        ("region", "context_opacity", 1.5, "region.context_opacity must be <= 1"),
        ("region", "labels", [1, 2.5], "region.labels[1] must be an integer"),
        ("region", "mask", 3, "region.mask must be a file path"),
        ("clip", "planes", [(0, 0, 0, 0, 0, 0)], "clip.planes[0] must have a non-zero normal"),
        ("clip", "planes", [(0, 0, 0, 1, 0, 0)] * 5, "clip.planes holds more than 4 planes"),
        ("clip", "planes", [(0, 0, 1)], "clip.planes[0] must have 6 components"),
        ("clip", "crop_size", (0, 1, 1), "clip.crop_size[0] must be > 0"),
    ],
)
def test_bad_region_and_clip_values_are_refused_by_name(section, field, value, message) -> None:
    scene = Scene()
    with pytest.raises(SceneError, match=message.replace("[", r"\[").replace("]", r"\]")):
        setattr(getattr(scene, section), field, value)
    with pytest.raises(SceneError):
        Scene.from_dict({section: {field: value}})


def test_changes_notify_their_path() -> None:
    scene = Scene()
    seen = []
    scene.observe(seen.append)
    scene.region.radius = 12.0
    scene.clip.crop = True
    assert seen == ["region.radius", "clip.crop"]


def test_the_crop_box_and_planes_keep_what_a_brute_force_test_keeps() -> None:
    rng = np.random.default_rng(1)
    points = rng.uniform(-40, 40, (5000, 3))
    clip = Clip(crop=True, crop_center=(5.0, -3.0, 10.0), crop_size=(40.0, 70.0, 30.0),
                planes=[(1.0, 2.0, 3.0, 1.0, -1.0, 0.5)])
    lo = np.array([5.0 - 20, -3.0 - 35, 10.0 - 15])
    hi = np.array([5.0 + 20, -3.0 + 35, 10.0 + 15])
    in_box = np.all((points >= lo) & (points <= hi), axis=1)
    above = (points - [1.0, 2.0, 3.0]) @ np.array([1.0, -1.0, 0.5]) >= 0
    assert np.array_equal(clip_kept(clip, points), in_box & above)
    assert 200 < (in_box & above).sum() < 4500
    assert clip_planes(Clip()).shape == (0, 4) and clip_kept(Clip(), points).all()
    assert np.allclose(np.linalg.norm(clip_planes(clip)[:, :3], axis=1), 1.0)


def test_the_box_distance_is_the_distance_to_the_nearest_face_point() -> None:
    rng = np.random.default_rng(2)
    region = Region(kind="box", center=(2.0, -1.0, 4.0), size=(6.0, 10.0, 3.0))
    points = rng.uniform(-12, 14, (300, 3))
    # brute force: the box's surface sampled finely
    g = [np.linspace(c - s / 2, c + s / 2, 61) for c, s in zip(region.center, region.size)]
    faces = []
    for axis in range(3):
        others = [g[a] for a in range(3) if a != axis]
        for value in (g[axis][0], g[axis][-1]):
            u, v = np.meshgrid(*others, indexing="ij")
            face = np.zeros(u.shape + (3,))
            face[..., [a for a in range(3) if a != axis]] = np.stack([u, v], -1)
            face[..., axis] = value
            faces.append(face.reshape(-1, 3))
    surface = np.concatenate(faces)
    nearest = np.min(np.linalg.norm(points[:, None] - surface[None], axis=-1), axis=1)
    half = np.asarray(region.size) / 2
    inside = np.all(np.abs(points - region.center) <= half, axis=1)
    d = region_distance(region, points)
    assert np.allclose(np.abs(d), nearest, atol=0.15)
    assert np.array_equal(d <= 0, inside)
    sphere = Region(kind="sphere", center=(1.0, 2.0, 3.0), radius=5.0)
    assert np.allclose(region_distance(sphere, [[1.0, 2.0, 11.0], [1.0, 2.0, 3.0]]), [3.0, -5.0])


def test_the_smooth_border_is_a_smoothstep_inside_the_region() -> None:
    assert np.allclose(fade([-5.0, -4.0, -2.0, -1.0, 0.0, 0.5], 4.0),
                       [1.0, 1.0, 0.5, 1 - (0.75**2 * (3 - 1.5)), 0.0, 0.0])
    assert np.array_equal(fade([-0.1, 0.0, 0.1], 0.0), [1.0, 1.0, 0.0])
    assert np.all(region_weight(Region(), np.zeros((4, 3))) == 1.0)


@pytest.mark.parametrize("parallel", [False, True])
def test_the_lens_projection_matches_vtks_camera(parallel) -> None:
    from vtkmodules.vtkRenderingCore import vtkRenderer

    view = view_geometry(Camera(azimuth=30, elevation=-20, zoom=1.5, parallel=parallel),
                         np.array([10.0, -5.0, 3.0]), 80.0)
    renderer = vtkRenderer()
    to_vtk_camera(view, renderer.GetActiveCamera())
    w, h = 200, 120
    m = renderer.GetActiveCamera().GetCompositeProjectionTransformMatrix(w / h, -1, 1)
    world_to_ndc = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    points = np.random.default_rng(3).uniform(-40, 40, (50, 3)) + [10.0, -5.0, 3.0]
    clip = np.c_[points, np.ones(len(points))] @ world_to_ndc.T
    ndc = clip[:, :2] / clip[:, 3:]
    expected = np.c_[(ndc[:, 0] + 1) / 2, (1 - ndc[:, 1]) / 2]
    assert np.allclose(project_fractions(view, points, w / h), expected, atol=1e-9)
    lens = Region(kind="lens", lens_center=(0.5, 0.5), lens_radius=0.2)
    d = region_distance(lens, points, view=view, aspect=w / h)
    pixels = expected * [w, h]
    assert np.allclose(d, np.hypot(*(pixels - [w / 2, h / 2]).T) / (0.2 * h) - 1.0)


def test_cut_lines_keeps_the_runs_inside_with_their_data() -> None:
    t = np.linspace(0, 2 * np.pi, 41)[:-1]
    circle = np.c_[10 * np.cos(t), 10 * np.sin(t), np.zeros_like(t)]
    line = np.c_[np.linspace(-20, 20, 21), np.full(21, 15.0), np.zeros(21)]
    lines = pv.PolyData()
    lines.points = np.r_[circle, line]
    lines.lines = np.r_[41, np.arange(40), 0, 21, np.arange(40, 61)]
    lines.point_data["strength"] = np.arange(61, dtype=float)
    lines.cell_data["kind"] = np.array([0, 1])
    clip = Clip(planes=[(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)])  # keep x >= 0
    cut = cut_lines(lines, clip, Region())
    assert np.all(cut.points[:, 0] >= 0)
    # the closed circle's right half is two runs (split where the polyline closes), the line one
    assert cut.n_cells == 3 and sorted(cut.cell_data["kind"]) == [0, 0, 1]
    # every kept point keeps its strength
    source = {tuple(p): s for p, s in zip(lines.points, lines.point_data["strength"])}
    assert all(source[tuple(p)] == s for p, s in zip(cut.points, cut.point_data["strength"]))
    assert cut.n_points == (lines.points[:, 0] >= 0).sum() > 25
    region = Region(kind="sphere", center=(0.0, 0.0, 0.0), radius=12.0)
    only_circle = cut_lines(lines, Clip(), region)
    assert only_circle.n_cells == 1 and only_circle.cell_data["kind"][0] == 0
    assert only_circle.n_points == 40  # the closed circle: its start is reused at the end
    assert cut_lines(lines, Clip(), Region()) is lines


def test_region_and_clip_round_trip_through_a_session_file(tmp_path) -> None:
    from fcvr_vtk.session import Session, read_session, write_session

    scene = _edited_scene()
    path = tmp_path / "plan.fcvr.json"
    write_session(path, Session(scene=scene))
    back = read_session(path).scene
    assert back.region == scene.region
    assert back.clip == scene.clip

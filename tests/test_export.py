"""Screenshots and turntables (fcvr_vtk.export): the views turn about the superior axis as the
scene camera's azimuth does, files appear only when complete, and they hold the frames."""

from __future__ import annotations

import numpy as np
import pytest

from fcvr_vtk import Volume
from fcvr_vtk.camera import Camera, volume_view
from fcvr_vtk.errors import FcvrError
from fcvr_vtk.export import Turntable, save_screenshot, straight_alpha, turntable_views
from fcvr_vtk.scene import Scene

SIZE = (64, 48)


def _close(a, b) -> bool:
    return all(
        np.allclose(getattr(a, k), getattr(b, k), atol=1e-9)
        for k in ("position", "focal_point", "view_up", "view_angle", "parallel_scale")
    )


def test_turntable_views_are_the_camera_azimuths():
    """Turning a view about +z (LPS superior) is the scene camera's azimuth, at any elevation;
    on a strongly non-cubic, oblique grid too."""
    direction = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    volume = Volume.from_array(np.zeros((8, 30, 90), np.int16), spacing=(2.0, 0.5, 1.0), direction=direction)
    for elevation in (0.0, 35.0):
        start = volume_view(Camera(azimuth=10.0, elevation=elevation, zoom=1.5), volume)
        views = turntable_views(start, 8)
        assert len(views) == 8 and _close(views[0], start)
        for i, view in enumerate(views):
            expected = volume_view(Camera(azimuth=10.0 + 45.0 * i, elevation=elevation, zoom=1.5), volume)
            assert _close(view, expected), i


def test_straight_alpha_undoes_premultiplication():
    rng = np.random.default_rng(0)
    straight = rng.integers(0, 256, (5, 7, 4)).astype(np.uint8)
    straight[..., 3] = np.maximum(straight[..., 3], 40)
    a = straight[..., 3:4].astype(float) / 255
    pre = np.concatenate([np.rint(straight[..., :3] * a), straight[..., 3:4]], -1).astype(np.uint8)
    back = straight_alpha(pre)
    assert np.abs(back.astype(int) - straight.astype(int)).max() <= 255 / 40 / 2 + 1
    assert np.array_equal(back[..., 3], straight[..., 3])


def _scene_and_volume():
    """A sphere with a knob on one side (so a turn shows), a faint context."""
    n = 40
    z, y, x = np.mgrid[:n, :n, :n] - (n - 1) / 2
    field = 12.0 - np.sqrt(x * x + y * y + z * z)
    knob = 5.0 - np.sqrt((x - 13) ** 2 + y * y + z * z)
    volume = Volume.from_array(np.maximum(field, knob).astype(np.float32))
    scene = Scene()
    scene.focus.iso = 0.0
    scene.sampling.step = 1.0
    scene.context.color_points = ((-30.0, 0.2, 0.4, 1.0), (0.0, 1.0, 1.0, 1.0))
    scene.context.opacity_points = ((-30.0, 0.0), (-6.0, 0.0), (0.0, 0.02))
    return volume, scene


@pytest.mark.render
def test_turntable_writes_png_sequence_mp4_and_gif(tmp_path):
    import imageio.v2 as imageio

    volume, scene = _scene_and_volume()
    done = []
    pngs = Turntable(volume, scene, tmp_path / "turn.png", 4, SIZE).run(lambda d, t: done.append((d, t)))
    assert done == [(1, 4), (2, 4), (3, 4), (4, 4)]
    assert [p.name for p in pngs] == [f"turn_{i:04d}.png" for i in range(4)]
    frames = [imageio.imread(p) for p in pngs]
    assert all(f.shape == (SIZE[1], SIZE[0], 3) for f in frames)
    assert frames[0].std() > 10
    # the knob swings round: a quarter turn changes the image, the mirrored half turn too
    assert np.mean(np.abs(frames[0].astype(int) - frames[1]).max(-1) > 24) > 0.02
    assert np.mean(np.abs(frames[0].astype(int) - frames[2]).max(-1) > 24) > 0.02
    mp4 = Turntable(volume, scene, tmp_path / "turn.mp4", 4, SIZE, fps=10).run()[0]
    video = [f for f in imageio.get_reader(mp4)]
    assert len(video) == 4 and video[0].shape == (SIZE[1], SIZE[0], 3)
    assert np.abs(video[1].astype(float) - frames[1]).mean() < 6  # lossy, but the same frames
    gif = Turntable(volume, scene, tmp_path / "turn.gif", 4, SIZE).run()[0]
    assert len(imageio.mimread(gif)) == 4
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [p.name for p in pngs] + ["turn.mp4", "turn.gif"]
    ), "a temporary file was left behind"
    # the screenshot of the start view is the first frame; transparent: alpha 0 off the object
    shot = save_screenshot(volume, scene, tmp_path / "shot.png", SIZE)
    assert np.array_equal(imageio.imread(shot), frames[0])
    clear = imageio.imread(save_screenshot(volume, scene, tmp_path / "clear.png", SIZE, transparent=True))
    assert clear.shape[-1] == 4 and clear[0, 0, 3] == 0 and clear[SIZE[1] // 2, SIZE[0] // 2, 3] == 255


@pytest.mark.render
def test_a_cancelled_turntable_leaves_nothing(tmp_path):
    volume, scene = _scene_and_volume()
    for name in ("turn.mp4", "turn.png"):
        with Turntable(volume, scene, tmp_path / name, 6, SIZE) as turntable:
            turntable.step()
            turntable.step()
            turntable.cancel()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "name, frames, size, transparent, message",
    [
        ("t.avi", 8, SIZE, False, "is written as .png"),
        ("t.mp4", 8, SIZE, True, "transparent background needs PNG"),
        ("t.mp4", 8, (65, 48), False, "even width and height"),
        ("t.gif", 0, SIZE, False, "1 to 3600 frames"),
        ("missing/t.gif", 8, SIZE, False, "there is no folder"),
    ],
)
def test_bad_turntable_requests_are_one_line_errors(tmp_path, name, frames, size, transparent, message):
    volume, scene = _scene_and_volume()
    with pytest.raises(FcvrError, match=message):
        Turntable(volume, scene, tmp_path / name, frames, size, transparent=transparent)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.render
def test_fcvr_render_turntable_writes_an_mp4(tmp_path, capsys):
    import imageio.v2 as imageio

    from fcvr_vtk.cli import main

    out = tmp_path / "turn.mp4"
    args = ["render", "--sample", "ct-abdomen", "--size", "64", "48", "--step", "2"]
    assert main([*args, "--turntable", "3", "--fps", "5", "-o", str(out)]) == 0
    assert len([f for f in imageio.get_reader(out)]) == 3 and f"wrote {out}" in capsys.readouterr().out
    assert main([*args, "--turntable", "3", "--transparent", "-o", str(tmp_path / "t.gif")]) == 2
    assert "transparent background needs PNG" in capsys.readouterr().err
    assert main([*args, "--transparent", "-o", str(tmp_path / "clear.png")]) == 0
    clear = imageio.imread(tmp_path / "clear.png")
    assert clear.shape == (48, 64, 4) and clear[0, 0, 3] == 0 and clear[..., 3].max() == 255
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clear.png", "turn.mp4"]

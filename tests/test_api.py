"""The public scripting API: its surface and docstrings, what it accepts as a volume
(``pyvista.ImageData``, numpy arrays), and ``add_focus_context`` in a PyVista plotter: the
plotter's own screenshot holds the styled image with its lines, in a fresh interpreter."""

from __future__ import annotations

import doctest
import inspect
import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

import fcvr_vtk as fc
from fcvr_vtk.errors import FcvrError
from fcvr_vtk.render.notebook import ClientSideRenderingWarning


def _public_objects():
    for name in fc.__all__:
        obj = getattr(fc, name)
        if not (inspect.isclass(obj) or inspect.isfunction(obj)):
            continue
        if inspect.isclass(obj) and issubclass(obj, (Exception, Warning)):
            continue
        yield name, obj


def test_every_public_function_and_class_has_a_numpydoc_example():
    missing = [n for n, o in _public_objects() if "Examples\n--------" not in (inspect.getdoc(o) or "")]
    assert not missing, f"no Examples section: {missing}"


def test_every_public_function_has_type_hints():
    for name, obj in _public_objects():
        target = obj.__init__ if inspect.isclass(obj) else obj
        if inspect.isclass(obj) and target is object.__init__:
            continue
        hints = inspect.signature(target).parameters
        unhinted = [p for p in hints.values() if p.annotation is inspect.Parameter.empty
                    and p.name not in ("self", "cls") and p.kind not in (p.VAR_KEYWORD,)]
        # a camera may be any of four types (duck-typed: see lines.view.eye_of)
        unhinted = [p.name for p in unhinted if p.name != "camera"]
        assert not unhinted, f"{name}: parameters without a type hint: {unhinted}"


def test_api_page_lists_every_public_name():
    page = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text(encoding="utf-8")
    headings = {line.split("`")[1].split("(")[0] for line in page.splitlines() if line.startswith("### `")}
    assert set(fc.__all__) - {"__version__"} <= headings, "run python docs/api_page.py"


@pytest.mark.render
def test_public_docstring_examples_run():
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    finder = doctest.DocTestFinder(recurse=False)
    ran = 0
    for name, obj in _public_objects():
        module = inspect.getmodule(obj)
        for test in finder.find(obj, name, module=module, globs=dict(vars(module))):
            ran += sum(not e.options.get(doctest.SKIP) for e in test.examples)
            runner.run(test)
    assert runner.failures == 0
    assert ran > 100


# -- what is accepted as a volume -------------------------------------------------------------
def _rotation(ax: float, ay: float) -> np.ndarray:
    cx, sx, cy, sy = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    return rx @ ry


@pytest.mark.parametrize(
    "direction",
    [np.eye(3), _rotation(0.4, -0.7), np.diag([-1.0, 1.0, 1.0])],
    ids=["axis-aligned", "oblique", "mirrored"],
)
def test_image_data_keeps_every_voxel_at_its_world_position(direction):
    image = pv.ImageData(dimensions=(7, 4, 19), spacing=(0.7, 2.5, 0.3), origin=(5.0, -3.0, 40.0))
    image.direction_matrix = direction
    values = np.arange(image.n_points, dtype=np.float32) * 1.5 - 7.0
    image.point_data["density"] = values
    image.SetExtent(2, 8, -1, 2, 3, 21)  # an extent off zero (as a cropped .vti has)
    volume = fc.as_volume(image)
    assert volume.dimensions == (7, 4, 19)
    assert np.shares_memory(volume.array, image.point_data["density"])
    # independent reference: VTK's own point placement, point id by point id
    ids = [0, 5, 33, 200, image.n_points - 1]
    ijk = np.array([np.unravel_index(i, (19, 4, 7))[::-1] for i in ids], float)
    expected = np.array([image.GetPoint(i) for i in ids])
    assert np.allclose(volume.index_to_world(ijk), expected, atol=1e-9)
    k, j, i = ijk[:, 2].astype(int), ijk[:, 1].astype(int), ijk[:, 0].astype(int)
    assert np.array_equal(volume.array[k, j, i], values[ids])


def test_numpy_array_takes_its_spacing_everywhere():
    z, y, x = np.mgrid[0:20, 0:30, 0:40]
    array = (x + 10 * y).astype(np.int16)
    volume = fc.as_volume(array, spacing=(0.5, 1.0, 3.0))
    assert volume.dimensions == (40, 30, 20) and volume.spacing == (0.5, 1.0, 3.0)
    assert np.shares_memory(volume.array, array)
    assert float(fc.Volume(array, spacing=(0.5, 1.0, 3.0)).bounds[5]) == 57.0
    assert fc.as_volume(volume) is volume
    scene = fc.initial_scene(array, spacing=(0.5, 1.0, 3.0))
    assert isinstance(scene, fc.Scene)


@pytest.mark.parametrize(
    ("data", "kwargs", "message"),
    [
        (np.zeros((4, 4)), {}, "a volume needs a 3-D array, got a 2-D array"),
        (np.zeros((4, 4, 4)), {"spacing": (1, 0, 1)}, "spacing must be positive"),
        ("scan.nii", {}, "cannot render a str: give a fcvr_vtk.Volume"),
        (pv.ImageData(dimensions=(3, 3, 3)), {}, "the image data have no point scalars"),
    ],
    ids=["2-D", "zero spacing", "a path", "no scalars"],
)
def test_bad_volume_input_is_one_clear_line(data, kwargs, message):
    with pytest.raises(FcvrError) as info:
        fc.as_volume(data, **kwargs)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_image_data_problems_are_named():
    rgb = pv.ImageData(dimensions=(3, 3, 3))
    rgb.point_data["rgb"] = np.zeros((27, 3), np.uint8)
    with pytest.raises(FcvrError, match="'rgb' has 3 components"):
        fc.as_volume(rgb)
    cells = pv.ImageData(dimensions=(3, 3, 3))
    cells.cell_data["label"] = np.zeros(8, np.uint8)
    with pytest.raises(FcvrError, match="cell data only"):
        fc.as_volume(cells)
    with pytest.raises(FcvrError, match="image data carry their own"):
        fc.as_volume(cells, spacing=(1, 1, 1))


# -- the plotter ------------------------------------------------------------------------------
ACCEPTANCE = r"""
import json, sys
import imageio.v3
import numpy as np
import pyvista as pv, fcvr_vtk as fc

path, kind, out = sys.argv[1:4]
data = fc.load(path) if kind == "load" else pv.read(path)
scene = fc.Scene.from_preset("ct-bone")
fc.apply_style(scene, "Canny / Silhouettes")   # an image-space edge style and contours
p = pv.Plotter(off_screen=True, window_size=(160, 128))
h = fc.add_focus_context(p, data, scene)
p.screenshot(out)
shot = imageio.v3.imread(out)[..., :3].astype(float)
reference = fc.render_image(data, scene, (160, 128))
background = np.asarray(p.background_color.float_rgb)
expected = reference.image(tuple(background)).astype(float)
lines = reference.lines_rgba[..., 3] > 0
print(json.dumps({
    "mean_abs": float(np.abs(shot - expected).mean()),
    "lines_px": int(lines.sum()),
    "lines_dark": float(shot[lines].mean()) if lines.any() else None,
    "handle_lines": int(h.lines.n_lines) if h.lines is not None else 0,
    "style_active": bool(h.layers.style.active),
    "background": float(np.abs(shot[:2, :2] - 255 * background).max()),
}))
"""


def _acceptance(tmp_path, path, kind) -> dict:
    out = tmp_path / f"{kind}.png"
    # headless, as on a server or in CI: no DISPLAY, so VTK takes its EGL offscreen window (under
    # a shared Xvfb, GLX contexts of parallel test runs have failed with BadAccess)
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    r = subprocess.run(
        [sys.executable, "-c", ACCEPTANCE, str(path), kind, str(out)],
        capture_output=True, text=True, timeout=300, env=env,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.render
@pytest.mark.parametrize("kind", ["load", "imagedata"])
def test_plotter_screenshot_holds_the_style_and_lines_in_a_fresh_interpreter(tmp_path, kind):
    """The issue's acceptance snippet, with fc.load(path) and with a pv.read(...) ImageData:
    the plotter's own screenshot equals the offscreen renderer's image (the tested reference
    for styles and lines) over the plotter's background, lines included."""
    path = fc.sample_path("ct-abdomen")
    if kind == "imagedata":
        vti = tmp_path / "abdomen.vti"
        fc.load(path).to_pyvista().save(vti)
        path = vti
    got = _acceptance(tmp_path, path, kind)
    assert got["style_active"] and got["handle_lines"] > 10
    assert got["lines_px"] > 200
    assert got["lines_dark"] < 60, "the black contour lines are missing from the screenshot"
    assert got["mean_abs"] < 2.0, got
    assert got["background"] < 2


@pytest.mark.render
def test_lines_follow_the_plotter_camera_until_lines_are_given(tmp_path):
    volume = fc.load(fc.sample_path("ct-abdomen"))
    scene = fc.Scene.from_preset("ct-bone")
    scene.lines.contours = True
    p = pv.Plotter(off_screen=True, window_size=(96, 96))
    h = fc.add_focus_context(p, volume, scene)
    p.show(auto_close=False)  # a plotter draws nothing before show()
    front = h.lines
    assert front is not None and front.n_lines > 0
    p.camera.azimuth = 90.0
    p.render()
    side = h.lines
    assert side is not front and side.n_points != front.n_points
    expected = fc.extract_lines(volume, scene.focus.iso, p.camera, kinds="contours")
    assert side.n_points == expected.n_points
    h.scene.lines.contours = False
    assert h.lines is None
    own = fc.extract_lines(volume, scene.focus.iso, scene.camera, kinds="contours")
    h.set_lines(own)
    h.scene.lines.contours = True  # given lines win until follow_lines is set again
    assert h.lines is own and not h.follow_lines
    p.close()


@pytest.mark.render
def test_one_rendering_per_plotter_and_another_after_remove():
    """As in the app's console: the plotter shows a scan; a second add_focus_context is refused
    in one line, and after handle.remove() another scan takes its place at once."""
    abdomen = fc.load(fc.sample_path("ct-abdomen"))
    p = pv.Plotter(off_screen=True, window_size=(96, 96))
    h = fc.add_focus_context(p, abdomen, fc.Scene.from_preset("ct-bone"))
    p.show(auto_close=False)
    first = p.screenshot(return_img=True).astype(float)
    z, y, x = np.mgrid[-1:1:32j, -1:1:32j, -1:1:32j]
    ball = (1000 * (1 - np.sqrt(x**2 + y**2 + z**2))).astype(np.int16)
    with pytest.raises(FcvrError, match="already shows") as info:
        fc.add_focus_context(p, ball, spacing=(4, 4, 4))
    assert "\n" not in str(info.value)
    h.remove()
    h2 = fc.add_focus_context(p, ball, fc.Scene(), spacing=(4, 4, 4))  # renders: already shown
    second = p.screenshot(return_img=True).astype(float)
    reference = fc.render_image(ball, fc.Scene(), (96, 96), spacing=(4, 4, 4), layers=False)
    expected = reference.image(tuple(p.background_color.float_rgb)).astype(float)
    assert np.abs(second - first).mean() > 5
    assert np.abs(second - expected).mean() < 2.0
    h2.remove()
    p.close()


@pytest.mark.render
def test_plotter_takes_a_numpy_array_with_spacing():
    z, y, x = np.mgrid[-1:1:32j, -1:1:32j, -1:1:32j]
    ball = (1000 * (1 - np.sqrt(x**2 + y**2 + (z * 2) ** 2))).astype(np.int16)
    p = pv.Plotter(off_screen=True, window_size=(64, 64))
    h = fc.add_focus_context(p, ball, fc.Scene(), spacing=(1.0, 1.0, 0.5))
    assert h.volume.spacing == (1.0, 1.0, 0.5)
    image = p.screenshot(return_img=True)
    assert image.std() > 10
    p.close()


def test_client_side_notebook_backend_falls_back_to_server_rendering():
    theme = pv.themes.Theme()
    theme._jupyter_backend = "client"  # as set_jupyter_backend("client") leaves it (needs trame)
    p = pv.Plotter(off_screen=True, theme=theme)
    volume = fc.Volume(np.zeros((4, 4, 4), np.int16))
    with pytest.warns(ClientSideRenderingWarning, match="vtk.js"):
        h = fc.add_focus_context(p, volume)
    assert p.theme.jupyter_backend in ("server", "static")
    assert pv.global_theme.jupyter_backend != "client"
    with warnings.catch_warnings():
        warnings.simplefilter("error", ClientSideRenderingWarning)
        fc.add_focus_context(pv.Plotter(off_screen=True), volume).plotter.close()
    h.remove()
    p.close()


@pytest.mark.gui
@pytest.mark.render
def test_background_plotter_screenshot_holds_the_style(qapp):
    from pyvistaqt import BackgroundPlotter

    volume = fc.load(fc.sample_path("ct-abdomen"))
    scene = fc.Scene.from_preset("ct-bone")
    fc.apply_style(scene, "Canny")
    p = BackgroundPlotter(show=False, window_size=(128, 128), off_screen=False)
    try:
        h = fc.add_focus_context(p, volume, scene)
        p.render()
        shot = p.screenshot(return_img=True).astype(float)
        ref = fc.render_image(volume, scene, tuple(p.window_size), layers=False)
        expected = ref.image(tuple(p.background_color.float_rgb)).astype(float)
        assert h.layers.style.active
        assert shot.shape == expected.shape
        assert np.abs(shot - expected).mean() < 2.0
    finally:
        p.close()

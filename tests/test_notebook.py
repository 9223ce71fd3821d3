"""Jupyter: a notebook that adds the focus + context rendering to a PyVista plotter and shows it
with the ``static`` backend, executed in a real kernel (nbclient, offscreen); its output image is
the styled rendering.

Not tested here: trame's ``server`` backend, which needs trame (not a dependency) and a browser
connected to its websocket to request frames. It renders through the same render window as the
``static`` backend's screenshot, which is what this test checks.
"""

from __future__ import annotations

import base64
import io

import numpy as np
import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

import imageio.v3 as iio  # noqa: E402

import fcvr_vtk as fc  # noqa: E402

SIZE = (128, 96)

CELLS = [
    "import pyvista as pv\nimport fcvr_vtk as fc\npv.OFF_SCREEN = True",
    f"""volume = fc.load(fc.sample_path("ct-abdomen"))
scene = fc.Scene.from_preset("ct-bone")
fc.apply_style(scene, "Canny")
p = pv.Plotter(window_size={SIZE})
handle = fc.add_focus_context(p, volume, scene)
p.show(jupyter_backend="static")""",
    "print(handle.layers.style.active, p.background_color.float_rgb)",
]


@pytest.mark.render
def test_static_backend_notebook_shows_the_styled_rendering(tmp_path):
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS])
    client = nbclient.NotebookClient(
        notebook, timeout=240, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    images = [
        out["data"]["image/png"]
        for out in notebook.cells[1].outputs
        if out.get("output_type") == "display_data" and "image/png" in out.get("data", {})
    ]
    assert len(images) == 1, notebook.cells[1].outputs
    shown = iio.imread(io.BytesIO(base64.b64decode(images[0])))[..., :3].astype(float)
    printed = notebook.cells[2].outputs[0]["text"].strip()
    assert printed.startswith("True"), printed
    background = tuple(float(v) for v in printed[printed.index("(") + 1 : printed.index(")")].split(","))

    scene = fc.Scene.from_preset("ct-bone")
    fc.apply_style(scene, "Canny")
    reference = fc.render_image(fc.load(fc.sample_path("ct-abdomen")), scene, SIZE, layers=False)
    expected = reference.image(background).astype(float)
    assert shown.shape == expected.shape
    assert np.abs(shown - expected).mean() < 2.0
    assert shown.std() > 10

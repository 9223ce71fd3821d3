"""The README's library example runs as written (off screen) and does what its comments say."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pyvista as pv
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.mark.render
def test_library_example_runs(tmp_path, monkeypatch):
    code = re.search(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S).group(1)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(pv, "OFF_SCREEN", True)
    namespace: dict = {}
    exec(compile(code, str(README), "exec"), namespace)  # noqa: S102 (our own README)
    assert (tmp_path / "bone.png").stat().st_size > 10_000
    handle = namespace["handle"]
    assert handle.scene.focus.iso == 400 and handle.layers.style.active
    assert handle.lines is not None and handle.lines.n_points > 100  # the style's silhouettes
    image = namespace["plotter"].screenshot(return_img=True)
    assert np.asarray(image).std() > 10
    namespace["plotter"].close()

"""``fcvr render --adaptive``: the adaptive image, its statistics and diagnostic views."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fcvr_vtk.cli import main

pytestmark = pytest.mark.render


def test_render_adaptive_writes_statistics_and_diagnostics(tmp_path, capsys) -> None:
    import matplotlib.image

    out, report = tmp_path / "out.png", tmp_path / "r.json"
    args = ["render", "--sample", "ct-abdomen", "--size", "96", "96", "--step", "1"]
    code = main(
        [*args, "--adaptive", "--dilation", "3", "--ratio", "4", "-o", str(out),
         "--report", str(report), "--diagnostics", str(tmp_path)]
    )
    assert code == 0
    data = json.loads(report.read_text())
    a = data["adaptive"]
    assert data["scene"]["adaptive"]["enabled"] and data["scene"]["adaptive"]["dilation"] == 3
    assert a["significant"] > 100
    assert a["detected_pct"] + a["corrected_pct"] + a["missed_pct"] == pytest.approx(100.0)
    assert a["missed_pct"] < 5.0 and 0 < a["important_pct"] < 100
    assert a["rmse_vs_uniform"] < 3.0
    rate = matplotlib.image.imread(tmp_path / "rate.png")
    assert rate.shape[:2] == (96, 96) and rate[..., 0].max() > 0.9 and rate[..., 2].max() > 0.9
    for name in ("importance", "classification"):
        assert (tmp_path / f"{name}.png").stat().st_size > 100
    assert np.asarray(matplotlib.image.imread(out)).std() > 0.01


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--dilation", "3"], "need --adaptive"),
        (["--adaptive", "--dilation", "4"], "adaptive.dilation must be 0 or an odd"),
        (["--adaptive", "--ratio", "1"], "adaptive.ratio must be >= 2"),
        (["--adaptive", "--diagnostics", "/no/such/dir"], "no such folder"),
    ],
)
def test_bad_adaptive_options_are_one_line_errors(tmp_path, capsys, extra, message) -> None:
    try:
        code = main(["render", "--sample", "ct-abdomen", *extra, "-o", str(tmp_path / "o.png")])
    except SystemExit as exc:  # a value out of the scene's range is a usage error
        code = exc.code
    err = capsys.readouterr().err
    assert code != 0 and message in err and "Traceback" not in err
    assert err.count("\n") == 1

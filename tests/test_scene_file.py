"""Scene files read defensively: whatever a file holds gives one line, quickly, and a non-zero
exit on the command line; nothing is loaded or rendered first."""

from __future__ import annotations

import json
import os
import time

import pytest

from fcvr_vtk.cli import main
from fcvr_vtk.errors import FcvrError, SceneError
from fcvr_vtk.scene import MAX_POINTS, Scene

GOOD = {"version": 1, "focus": {"iso": 250.0, "shading": "tone"}}


def _bad_files(tmp_path):
    text = json.dumps(GOOD)
    files = {
        "latin1": (json.dumps({"focus": {"shading": "tôné"}}, ensure_ascii=False).encode("latin-1"),
                   "not UTF-8 text: byte 0xf4 at offset 24 (save it as UTF-8)"),
        "utf16": (text.encode("utf-16"), "the text is UTF-16; save it as UTF-8"),
        "utf16-no-bom": (text.encode("utf-16-le"), "not UTF-8 text: it holds NUL bytes"),
        "binary": (bytes(range(256)) * 8, "not UTF-8 text: it holds NUL bytes"),
        "deep": (b"[" * 100_000 + b"]" * 100_000, "nested deeper than 64 levels"),
        "deep-900": (b'{"focus": ' + b"[" * 900 + b"]" * 900 + b"}", "nested deeper than 64 levels"),
        "big-int": (b'{"version": ' + b"9" * 5000 + b"}", "an integer of 5000 digits (at most 20)"),
        "huge": (b" " * (5 << 20), "larger than 4096 KiB"),
        "points": (json.dumps({"context": {"opacity_points": [[i, 0.1] for i in range(MAX_POINTS + 1)]}}).encode(),
                   f"context.opacity_points holds more than {MAX_POINTS} points"),
        "newline-key": (json.dumps({"focus": {"a\nb" * 200: 1}}).encode(), "unknown focus field(s) a b"),
    }
    for name, (data, _) in files.items():
        (tmp_path / f"{name}.json").write_bytes(data)
    return {name: message for name, (_, message) in files.items()}


def test_bad_scene_files_are_one_line_errors(tmp_path):
    for name, message in _bad_files(tmp_path).items():
        path = tmp_path / f"{name}.json"
        with pytest.raises(FcvrError) as info:
            Scene.from_file(path)
        text = str(info.value)
        assert text.startswith(f"{path}: ") and message in text, name
        assert "\n" not in text and len(text) < 400 + len(str(path)), name


def test_pipes_and_devices_are_refused_at_once(tmp_path):
    fifo = tmp_path / "scene.json"
    os.mkfifo(fifo)
    for path in (fifo, "/dev/zero", tmp_path):
        start = time.monotonic()
        with pytest.raises(FcvrError, match="not a regular file"):
            Scene.from_file(path)
        assert time.monotonic() - start < 5  # a bound on a hang, not a timing


def test_two_million_points_are_refused_quickly():
    points = [[float(i), 0.1] for i in range(2_000_000)]
    start = time.monotonic()
    with pytest.raises(SceneError, match=f"holds more than {MAX_POINTS} points"):
        Scene.from_dict({"context": {"opacity_points": points}})
    assert time.monotonic() - start < 5  # was over 90 s in fcvr render; a bound, not a timing
    assert len(Scene(context={"opacity_points": points[:MAX_POINTS]}).context.opacity_points) == MAX_POINTS


def test_a_good_scene_file_still_loads(tmp_path):
    path = tmp_path / "s.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps(GOOD).encode())  # a UTF-8 byte-order mark is fine
    scene = Scene.from_file(path)
    assert scene.focus.iso == 250.0 and scene.focus.shading == "tone"


@pytest.mark.parametrize("name", ["utf16", "deep", "big-int", "points"])
def test_fcvr_render_refuses_a_bad_scene_before_loading(tmp_path, capsys, monkeypatch, name):
    message = _bad_files(tmp_path)[name]
    monkeypatch.setattr("fcvr_vtk.cli.render_cmd.load_source", lambda *a: pytest.fail("loaded"))
    scene = tmp_path / f"{name}.json"
    code = main(["render", "--sample", "ct-abdomen", "--scene", str(scene), "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith(f"fcvr render: error: {scene}: ") and message in err
    assert err.count("\n") == 1 and not (tmp_path / "x.png").exists()


def test_fcvr_render_refuses_dev_zero(tmp_path, capsys):
    code = main(["render", "--sample", "ct-abdomen", "--scene", "/dev/zero", "-o", str(tmp_path / "x.png")])
    assert code == 2
    assert capsys.readouterr().err == "fcvr render: error: /dev/zero: not a regular file (a folder, device or pipe)\n"
